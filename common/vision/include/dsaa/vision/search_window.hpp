// Search window around a radar cue, thesis 6.1.1: a constant size in pixels (150 x 100) beyond
// 350 m, constant linear size below (pixels proportional to 1/range), clipped to the image.
#pragma once

#include <Eigen/Dense>
#include <string>

namespace dsaa::vision {

struct Window {
  int x = 0, y = 0, width = 0, height = 0;  // [px] left column, top row, size
  bool empty() const { return width <= 0 || height <= 0; }
  bool contains(const Eigen::Vector2d& uv) const {
    return uv.x() >= x - 0.5 && uv.x() <= x + width - 0.5 && uv.y() >= y - 0.5 &&
           uv.y() <= y + height - 0.5;
  }
};

struct WindowParams {
  int width_px = 150;             // [px] beyond near_range_m
  int height_px = 100;            // [px]
  double near_range_m = 350.0;    // [m] below it the window keeps its linear size
};

/// Unclipped size for a range (NaN or <= 0 range: the far size), never larger than max_w x max_h.
Eigen::Vector2i window_size(const WindowParams& p, double range_m, int max_w, int max_h);

/// Window centred on the cue pixel, clipped to a width x height image. Empty when the cue's
/// window lies wholly outside the image or the cue is not finite.
Window search_window(const WindowParams& p, const Eigen::Vector2d& cue_uv, double range_m,
                     int image_width, int image_height);

}  // namespace dsaa::vision
