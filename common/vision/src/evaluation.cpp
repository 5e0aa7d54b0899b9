#include "dsaa/vision/evaluation.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dsaa::vision {

Outcome score(const Detection& d, const std::optional<Box>& box, double grow_px) {
  const bool detected = d.status == DetectionStatus::Detected;
  if (!box) return detected ? Outcome::FalseAlarm : Outcome::CorrectRejection;
  if (!detected) return Outcome::Missed;
  return box->contains(d.centroid_px, grow_px) ? Outcome::Correct : Outcome::FalseAlarm;
}

std::optional<Eigen::Vector2d> empty_sky_cue(const Box& box, int image_w, int image_h, int window_w,
                                             int window_h, double clearance_px, std::mt19937_64& rng,
                                             int max_tries) {
  const double hw = 0.5 * window_w, hh = 0.5 * window_h;
  if (image_w < window_w || image_h < window_h) return std::nullopt;
  std::uniform_real_distribution<double> ux(hw, image_w - hw), uy(hh, image_h - hh);
  for (int i = 0; i < max_tries; ++i) {
    const Eigen::Vector2d c(ux(rng), uy(rng));
    const bool clear_x = c.x() + hw < box.x - clearance_px || c.x() - hw > box.x + box.w + clearance_px;
    const bool clear_y = c.y() + hh < box.y - clearance_px || c.y() - hh > box.y + box.h + clearance_px;
    if (clear_x || clear_y) return c;
  }
  return std::nullopt;
}

Cue evaluation_cue(const DetectorParams& p, const CameraModel& camera, const Eigen::Vector2d& uv, double sigma_px) {
  Cue c;
  c.uv = uv;
  const Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * (sigma_px * sigma_px);
  c.region = search_region(p.region, p.window, uv, cov, c.range_m, camera.intrinsics().fx, camera.width(), camera.height());
  if (p.region.mode == RegionMode::Covariance) c.cov_px = cov;
  return c;
}

std::optional<Cue> empty_evaluation_cue(const DetectorParams& p, const CameraModel& camera, const Box& box,
                                        double sigma_px, double clearance_px, std::mt19937_64& rng, int max_tries) {
  const int w = camera.width(), h = camera.height();
  // The nominal size: the region of a cue far from every image edge (an image large enough).
  constexpr int kBig = 1 << 20;
  const Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * (sigma_px * sigma_px);
  const Window nominal = search_region(p.region, p.window, Eigen::Vector2d(kBig / 2, kBig / 2), cov, std::nan(""),
                                       camera.intrinsics().fx, kBig, kBig);
  if (nominal.empty()) return std::nullopt;
  // The window's centre stays half its size inside the image (the thesis window's law); a
  // region larger than the image along an axis is drawn over the whole axis.
  auto axis = [](int size, int image) {
    const double half = 0.5 * size;
    return size < image ? std::uniform_real_distribution<double>(half, image - half)
                        : std::uniform_real_distribution<double>(0.0, image - 1.0);
  };
  auto ux = axis(nominal.width, w), uy = axis(nominal.height, h);
  // When the whole region cannot be placed clear of the box (a large region in a small image),
  // the cue pixel is drawn anywhere in the image and its region clipped to it, as the system
  // clips a region at the image edge.
  std::uniform_real_distribution<double> ax(0.0, w - 1.0), ay(0.0, h - 1.0);
  for (int i = 0; i < 2 * max_tries; ++i) {
    const Eigen::Vector2d uv = i < max_tries ? Eigen::Vector2d(ux(rng), uy(rng)) : Eigen::Vector2d(ax(rng), ay(rng));
    Cue c = evaluation_cue(p, camera, uv, sigma_px);
    const Window& r = c.region;
    if (r.empty()) continue;
    // The region's pixels cover [x - 0.5, x + width - 0.5]; the box spans [x, x + w].
    const bool clear_x = r.x + r.width - 0.5 < box.x - clearance_px || r.x - 0.5 > box.x + box.w + clearance_px;
    const bool clear_y = r.y + r.height - 0.5 < box.y - clearance_px || r.y - 0.5 > box.y + box.h + clearance_px;
    if (clear_x || clear_y) return c;
  }
  return std::nullopt;
}

void Tally::add(const Tally& o) {
  target_cues += o.target_cues;
  correct += o.correct;
  missed += o.missed;
  false_alarms += o.false_alarms;
  empty_cues += o.empty_cues;
  empty_false_alarms += o.empty_false_alarms;
  err_sum += o.err_sum;
  err_sq_sum += o.err_sq_sum;
  time_sum_us += o.time_sum_us;
  timed += o.timed;
  region_area_sum_px += o.region_area_sum_px;
  empty_region_area_sum_px += o.empty_region_area_sum_px;
}

double Tally::mean_err() const { return correct ? err_sum / correct : std::nan(""); }

double Tally::std_err() const {
  if (correct < 2) return std::nan("");
  const double m = mean_err();
  return std::sqrt(std::max(0.0, (err_sq_sum - correct * m * m) / (correct - 1)));
}

std::vector<std::optional<Box>> read_box_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  std::getline(in, line);
  if (line.rfind("frame,x,y,w,h,present", 0) != 0) throw std::runtime_error(path + ": line 1: unexpected header '" + line + "'");
  std::vector<std::optional<Box>> out;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line == "\r") continue;
    std::istringstream is(line);
    std::string f[6];
    for (auto& s : f) std::getline(is, s, ',');
    try {
      const int frame = std::stoi(f[0]);
      if (frame != static_cast<int>(out.size())) throw std::runtime_error("frame index out of order");
      const Box b{std::stod(f[1]), std::stod(f[2]), std::stod(f[3]), std::stod(f[4])};
      const int present = std::stoi(f[5]);
      if (!std::isfinite(b.x) || !std::isfinite(b.y) || !(b.w >= 0) || !(b.h >= 0))
        throw std::runtime_error("box values must be finite, size >= 0");
      out.push_back(present ? std::optional<Box>(b) : std::nullopt);
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": line " + std::to_string(n) + ": " + e.what() + " ('" + line + "')");
    }
  }
  return out;
}

}  // namespace dsaa::vision
