#include "dsaa/render/clip_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <stdexcept>

namespace dsaa::render {
namespace {

struct Acc {
  double n = 0, s = 0, s2 = 0;
  void add(double x) { n += 1, s += x, s2 += x * x; }
  LuminanceStats stats() const {
    LuminanceStats r;
    r.pixels = n;
    if (n > 0) {
      r.mean = s / n;
      r.stdev = std::sqrt(std::max(0.0, s2 / n - r.mean * r.mean));
    }
    return r;
  }
};

}  // namespace

FrameLuminance measure_frame(const cv::Mat& g, const cv::Rect2d& box) {
  if (g.empty() || g.type() != CV_8UC1) throw std::invalid_argument("measure_frame: expected a non-empty CV_8UC1 frame");
  if (!(box.width >= 0 && box.height >= 0) || box.x > g.cols || box.y > g.rows || box.x + box.width < 0 ||
      box.y + box.height < 0)
    throw std::invalid_argument("measure_frame: box lies outside the frame");
  const double grow = 0.5 * std::max(box.width, box.height);
  const cv::Rect excl = cv::Rect(cv::Rect2d(box.x - grow, box.y - grow, box.width + 2 * grow, box.height + 2 * grow)) &
                        cv::Rect(0, 0, g.cols, g.rows);
  // Gradient magnitude of the smoothed frame; the sky is the smooth region hanging from the top.
  cv::Mat sm, gx, gy, mag;
  cv::GaussianBlur(g, sm, cv::Size(5, 5), 1.2);
  cv::Sobel(sm, gx, CV_32F, 1, 0, 3);
  cv::Sobel(sm, gy, CV_32F, 0, 1, 3);
  cv::magnitude(gx, gy, mag);
  for (int v = excl.y; v < excl.y + excl.height; ++v)
    for (int u = excl.x; u < excl.x + excl.width; ++u) mag.at<float>(v, u) = 0.f;
  std::vector<float> top;
  const int top_rows = std::max(1, g.rows / 10);
  for (int v = 0; v < top_rows; ++v)
    for (int u = 0; u < g.cols; ++u) top.push_back(mag.at<float>(v, u));
  std::nth_element(top.begin(), top.begin() + top.size() / 2, top.end());
  const float thr_grad = std::max(6.0f, 4.0f * top[top.size() / 2]);
  constexpr int kBand = 6;
  std::vector<int> horizon(g.cols, g.rows);
  for (int u = 0; u < g.cols; ++u) {
    float band = 0;
    for (int v = 0; v < std::min(kBand, g.rows); ++v) band += mag.at<float>(v, u);
    for (int v = 0; v + kBand <= g.rows; ++v) {
      if (band / kBand > thr_grad) {
        int e = v;  // the boundary is the band's first row above the threshold
        while (e < v + kBand - 1 && mag.at<float>(e, u) <= thr_grad) ++e;
        horizon[u] = e;
        break;
      }
      band -= mag.at<float>(v, u);
      if (v + kBand < g.rows) band += mag.at<float>(v + kBand, u);
    }
  }
  // Median across 41 columns removes masts, poles and the aircraft's own edges.
  std::vector<int> smooth(g.cols);
  for (int u = 0; u < g.cols; ++u) {
    std::vector<int> w;
    for (int k = std::max(0, u - 20); k <= std::min(g.cols - 1, u + 20); ++k) w.push_back(horizon[k]);
    std::nth_element(w.begin(), w.begin() + w.size() / 2, w.end());
    smooth[u] = w[w.size() / 2];
  }
  constexpr int kGap = 4;  // rows left out on each side of the sky/ground boundary
  FrameLuminance out;
  Acc skyacc, gacc;
  for (int v = 0; v < g.rows; ++v)
    for (int u = 0; u < g.cols; ++u) {
      if (excl.contains({u, v})) continue;
      const int x = g.at<uint8_t>(v, u);
      if (v < smooth[u] - kGap) skyacc.add(x);
      else if (v >= smooth[u] + kGap) gacc.add(x);
    }
  out.sky = skyacc.stats();
  if (gacc.n >= 0.03 * g.total()) out.ground = gacc.stats();
  // Local sky: the ring between the box and the exclusion rectangle.
  const cv::Rect inner = cv::Rect(box) & cv::Rect(0, 0, g.cols, g.rows);
  Acc ring;
  for (int v = excl.y; v < excl.y + excl.height; ++v)
    for (int u = excl.x; u < excl.x + excl.width; ++u)
      if (!inner.contains({u, v})) ring.add(g.at<uint8_t>(v, u));
  const LuminanceStats rs = ring.stats();
  out.local_sky_mean = rs.pixels > 0 ? rs.mean : out.sky.mean;
  const double thr = 3.0 * std::max(2.0, rs.pixels > 0 ? rs.stdev : out.sky.stdev);
  Acc tacc;
  for (int v = inner.y; v < inner.y + inner.height; ++v)
    for (int u = inner.x; u < inner.x + inner.width; ++u) {
      const int x = g.at<uint8_t>(v, u);
      if (std::abs(x - out.local_sky_mean) > thr) tacc.add(x);
    }
  out.target = tacc.stats();
  return out;
}

std::vector<cv::Rect2d> read_boxes(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  std::string line;
  std::getline(f, line);  // header
  std::vector<cv::Rect2d> boxes;
  int lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::istringstream is(line);
    double frame, x, y, w, h, present;
    char c1, c2, c3, c4, c5;
    if (!(is >> frame >> c1 >> x >> c2 >> y >> c3 >> w >> c4 >> h >> c5 >> present) || !std::isfinite(x + y + w + h))
      throw std::runtime_error(path + ": line " + std::to_string(lineno) + ": expected frame,x,y,w,h,present");
    boxes.emplace_back(x, y, w, h);
  }
  return boxes;
}

ClipLuminance measure_clip(const std::string& dir, const std::string& clip, int stride) {
  if (stride < 1) throw std::invalid_argument("measure_clip: stride must be >= 1");
  const std::string video = dir + "/" + clip + ".mp4";
  const auto boxes = read_boxes(dir + "/" + clip + ".csv");
  cv::VideoCapture cap(video);
  if (!cap.isOpened()) throw std::runtime_error(video + ": cannot open video");
  ClipLuminance out;
  out.clip = clip;
  Acc sky_m, sky_s, g_m, g_s, t_m, contrast;
  cv::Mat frame, grey;
  for (size_t k = 0; k < boxes.size() && cap.read(frame); ++k) {
    if (k % static_cast<size_t>(stride) != 0) continue;
    if (frame.channels() == 3) cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY); else grey = frame;
    const FrameLuminance fl = measure_frame(grey, boxes[k]);
    ++out.frames_measured;
    sky_m.add(fl.sky.mean);
    sky_s.add(fl.sky.stdev);
    if (fl.ground.pixels > 0) {
      ++out.frames_with_ground;
      g_m.add(fl.ground.mean);
      g_s.add(fl.ground.stdev);
    }
    if (fl.target.pixels > 0) {
      t_m.add(fl.target.mean);
      contrast.add(fl.target.mean - fl.local_sky_mean);
    }
  }
  if (out.frames_measured == 0) throw std::runtime_error(video + ": no frame could be read");
  out.sky = {sky_m.stats().mean, sky_s.stats().mean, sky_m.n};
  out.ground = {g_m.stats().mean, g_s.stats().mean, g_m.n};
  out.target = {t_m.stats().mean, t_m.stats().stdev, t_m.n};
  out.target_contrast = contrast.stats().mean;
  return out;
}

}  // namespace dsaa::render
