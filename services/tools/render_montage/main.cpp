// render_montage: renders one encounter as the DSAA cameras would see it (sunny, cloudy, horizon
// in the search window, sun in view, colour, thermal IR) and writes a captioned montage PNG,
// docs/images/render_montage.png. Usage:
//   render_montage [--out PATH] [--environment ENV.yaml]
// ENV.yaml is an environment block (see dsaa::render::environment_from_config) used as the
// base of every tile.
#include <cstdio>
#include <cstring>
#include <exception>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/render/renderer.hpp"

namespace {

using dsaa::core::deg_to_rad;
using dsaa::core::Vec3;
namespace r = dsaa::render;
namespace v = dsaa::vision;

constexpr int kTileW = 480, kTileH = 360, kCaptionH = 26;

cv::Mat to_bgr8(const cv::Mat& img, r::Modality m) {
  cv::Mat out;
  if (m == r::Modality::kThermal) {
    // 14-bit counts shown with a fixed linear stretch of +-12 K around air temperature.
    cv::Mat f;
    img.convertTo(f, CV_32F);
    f = (f - (8000.0 - 12 * 40.0)) * (255.0 / (24 * 40.0));
    f.convertTo(out, CV_8U);
    cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
  } else if (m == r::Modality::kColor) {
    cv::cvtColor(img, out, cv::COLOR_BayerBG2BGR);  // OpenCV's name for an RGGB mosaic
  } else {
    cv::cvtColor(img, out, cv::COLOR_GRAY2BGR);
  }
  return out;
}

cv::Mat tile(const r::Renderer& rr, const r::Scene& s, const std::string& caption, bool search_window = false) {
  const r::RenderResult res = rr.render(s, 7);
  cv::Mat bgr = to_bgr8(res.image, rr.sensor().modality);
  cv::Mat small;
  cv::resize(bgr, small, cv::Size(kTileW, kTileH), 0, 0, cv::INTER_AREA);
  const double k = static_cast<double>(kTileW) / bgr.cols;
  const bool ir = rr.sensor().modality == r::Modality::kThermal;
  for (size_t i = 0; i < res.truth.size(); ++i) {
    const auto& t = res.truth[i];
    if (!t.visible) continue;
    if (i == 0) {
      // A window around the first intruder (the 150 x 100 px search window of thesis 6.1.1 when
      // `search_window`), magnified in the top-right corner.
      const cv::Size ws = ir ? cv::Size(30, 20) : search_window ? cv::Size(150, 100) : cv::Size(75, 50);
      const cv::Rect win = cv::Rect(static_cast<int>(t.projected_px.x()) - ws.width / 2,
                                    static_cast<int>(t.projected_px.y()) - ws.height / 2, ws.width, ws.height) &
                           cv::Rect(0, 0, bgr.cols, bgr.rows);
      cv::rectangle(small, cv::Rect(cv::Point(win.x * k, win.y * k), cv::Size(win.width * k, win.height * k)),
                    cv::Scalar(0, 200, 255), 1);
      cv::Mat inset;
      const double zoom = 180.0 / ws.width;
      cv::resize(bgr(win), inset, cv::Size(), zoom, zoom, cv::INTER_NEAREST);
      const cv::Rect dst(kTileW - inset.cols - 4, 4, inset.cols, inset.rows);
      inset.copyTo(small(dst));
      cv::rectangle(small, dst, cv::Scalar(0, 200, 255), 1);
    } else {
      const cv::Point c(static_cast<int>(t.centroid_px.x() * k), static_cast<int>(t.centroid_px.y() * k));
      cv::circle(small, c, 12, cv::Scalar(0, 200, 255), 1, cv::LINE_AA);
    }
  }
  cv::Mat out(kTileH + kCaptionH, kTileW, CV_8UC3, cv::Scalar(30, 30, 30));
  small.copyTo(out(cv::Rect(0, 0, kTileW, kTileH)));
  cv::putText(out, caption, cv::Point(6, kTileH + 18), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(235, 235, 235), 1,
              cv::LINE_AA);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_path = "docs/images/render_montage.png", env_path;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out_path = argv[++i];
    else if (!std::strcmp(argv[i], "--environment") && i + 1 < argc) env_path = argv[++i];
    else {
      std::fprintf(stderr, "usage: render_montage [--out PATH] [--environment ENV.yaml]\n");
      return 2;
    }
  }
  try {
    r::Environment base;
    if (!env_path.empty()) base = r::environment_from_config(dsaa::config::Config::load_file(env_path));
    base.sun.azimuth_ned_rad = deg_to_rad(140);
    base.sun.elevation_rad = deg_to_rad(35);

    const v::CameraModel pan = v::CameraModel::panchromatic_default();
    r::SensorModel pan_s;
    r::SensorModel col_s;
    col_s.modality = r::Modality::kColor;
    r::SensorModel ir_s;
    ir_s.modality = r::Modality::kThermal;
    ir_s.blur_sigma_px = 0.6;
    const r::Renderer pan_r(pan, pan_s), col_r(pan, col_s);
    const r::Renderer ir_r(v::CameraModel::from_fov(320, 240, deg_to_rad(24), deg_to_rad(18)), ir_s);

    // Encounter: own ship 1000 m above ground heading north at 1.5 deg pitch; a TECNAM P92 800 m
    // ahead, a little right and above, converging; a B737-800 5 km out, crossing.
    r::Scene s;
    s.pose.height_agl_m = 1000;
    s.pose.pitch_rad = deg_to_rad(1.5);
    r::Intruder p92;
    p92.id = 1;
    p92.type = r::AircraftType::kTecnamP92;
    p92.position_ned_m = Vec3(800, 80, -30);
    p92.velocity_ned_mps = Vec3(-30, -40, 0);
    r::Intruder b737;
    b737.id = 2;
    b737.type = r::AircraftType::kB737_800;
    b737.position_ned_m = Vec3(5000, -900, -350);
    b737.velocity_ned_mps = Vec3(20, 150, 0);
    s.intruders = {p92, b737};
    s.environment = base;

    std::vector<cv::Mat> tiles;
    tiles.push_back(tile(pan_r, s, "pan Mono8, clear: P92 at 0.8 km (inset), B737 at 5 km (circle)"));

    r::Scene cloudy = s;
    cloudy.environment.cloud_cover = 0.55;
    cloudy.environment.seed = 11;
    tiles.push_back(tile(pan_r, cloudy, "pan, 55 % cloud cover"));

    r::Scene hz = s;
    hz.pose.pitch_rad = deg_to_rad(-2.0);
    hz.pose.roll_rad = deg_to_rad(12);
    hz.intruders[0].position_ned_m = Vec3(1500, 100, 26);  // line of sight on the 1.0 deg dip
    tiles.push_back(tile(pan_r, hz, "pan, roll 12 deg: horizon in the 150x100 search window", true));

    r::Scene sun = s;
    sun.environment.sun.azimuth_ned_rad = deg_to_rad(8);
    sun.environment.sun.elevation_rad = deg_to_rad(4);
    tiles.push_back(tile(pan_r, sun, "pan, sun 9 deg off boresight (glare, saturation)"));

    tiles.push_back(tile(col_r, cloudy, "colour Bayer RG8 (demosaiced), cloudy"));

    tiles.push_back(tile(ir_r, s, "IR Mono16 14-bit 320x240 (+-12 K): hot engine, cold sky"));

    cv::Mat row1, row2, all;
    cv::hconcat(std::vector<cv::Mat>{tiles[0], tiles[1], tiles[2]}, row1);
    cv::hconcat(std::vector<cv::Mat>{tiles[3], tiles[4], tiles[5]}, row2);
    cv::vconcat(row1, row2, all);
    if (!cv::imwrite(out_path, all, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
      std::fprintf(stderr, "render_montage: cannot write %s\n", out_path.c_str());
      return 1;
    }
    std::printf("wrote %s (%d x %d)\n", out_path.c_str(), all.cols, all.rows);
    for (const auto& t : pan_r.render(s, 7).truth)
      std::printf("intruder %d: range %.0f m, centroid (%.2f, %.2f) px, projected (%.2f, %.2f) px, bbox %dx%d, C_R %.3f, visible %d\n",
                  t.id, t.range_m, t.centroid_px.x(), t.centroid_px.y(), t.projected_px.x(), t.projected_px.y(),
                  t.bbox.width, t.bbox.height, t.contrast_transmittance, t.visible);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_montage: %s\n", e.what());
    return 1;
  }
  return 0;
}
