#include "dsaa/calibration/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dsaa/core/units.hpp"

namespace dsaa::calibration {

namespace {

// Grey level of the board at board-plane point (x, y) [m], or the background off the board.
double board_level(const Board& b, const ChessboardLook& look, double x, double y) {
  const double s = b.square_m;
  const double ix = std::floor(x / s), iy = std::floor(y / s);  // square index; corners at 0..cols-1
  const int m = look.margin_squares;
  if (ix < -1 - m || ix > b.cols - 1 + m || iy < -1 - m || iy > b.rows - 1 + m) return look.background;
  if (ix < -1 || ix > b.cols - 1 || iy < -1 || iy > b.rows - 1) return look.white;
  return (static_cast<long>(ix + iy) & 1) ? look.white : look.black;
}

// The image of a plane seen through the camera's lens model: `hit(u, v, xy)` gives the plane
// point of the ray through pixel position (u, v), `level(xy)` the grey level there. Inside `roi`
// (pixels) every pixel corner is traced back; a pixel whose four corners see the same level takes
// it, one an edge crosses is area-averaged over ss x ss samples (corners bilinearly
// interpolated); a pixel outside roi or with a corner off the plane is `background`. Gaussian
// noise on every pixel, drawn in row-major order.
template <class Hit, class Level>
cv::Mat render_plane(const vision::CameraModel& cam, const cv::Rect& roi_in, Hit hit, Level level, double background,
                     int supersample, double noise_sigma, std::mt19937& rng) {
  const int w = cam.width(), h = cam.height();
  const cv::Rect roi = roi_in & cv::Rect(0, 0, w, h);
  const int rw = roi.width + 1;
  std::vector<Eigen::Vector2d> corner(static_cast<std::size_t>(rw) * (roi.height + 1));
  std::vector<char> ok(corner.size());
  for (int j = 0; j <= roi.height; ++j)
    for (int i = 0; i < rw; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * rw + i;
      ok[k] = hit(roi.x + i - 0.5, roi.y + j - 0.5, corner[k]);
    }
  cv::Mat img(h, w, CV_8UC1);
  std::normal_distribution<double> noise(0.0, noise_sigma);
  const int ss = std::max(1, supersample);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      double lev = background;
      if (roi.contains(cv::Point(i, j))) {
        const std::size_t k00 = static_cast<std::size_t>(j - roi.y) * rw + (i - roi.x), k10 = k00 + 1,
                          k01 = k00 + rw, k11 = k01 + 1;
        if (ok[k00] && ok[k10] && ok[k01] && ok[k11]) {
          const double l00 = level(corner[k00]);
          if (l00 == level(corner[k10]) && l00 == level(corner[k01]) && l00 == level(corner[k11])) {
            lev = l00;
          } else {
            double sum = 0;
            for (int b = 0; b < ss; ++b)
              for (int a = 0; a < ss; ++a) {
                const double fu = (a + 0.5) / ss, fv = (b + 0.5) / ss;
                sum += level(Eigen::Vector2d((1 - fu) * (1 - fv) * corner[k00] + fu * (1 - fv) * corner[k10] +
                                             (1 - fu) * fv * corner[k01] + fu * fv * corner[k11]));
              }
            lev = sum / (ss * ss);
          }
        }
      }
      img.at<unsigned char>(j, i) = cv::saturate_cast<unsigned char>(lev + noise(rng));
    }
  return img;
}

}  // namespace

cv::Mat render_chessboard(const vision::CameraModel& cam, const Board& board, const BoardPose& pose,
                          const ChessboardLook& look, std::mt19937& rng) {
  // Board-plane point of a pixel position: the ray through the lens model, in OpenCV's frame,
  // meets the plane p = r * (x, y, 0) + t.
  const Eigen::Vector3d n = pose.r.col(2);
  const double nt = n.dot(pose.t);
  auto hit = [&](double u, double v, Eigen::Vector2d& xy) {
    const core::Vec3 ray = cam.pixel_to_crf_ray({u, v});
    const Eigen::Vector3d d(ray.y(), ray.z(), ray.x());
    const double den = n.dot(d);
    if (std::abs(den) < 1e-12 || nt / den <= 0) return false;
    const Eigen::Vector3d p = pose.r.transpose() * (nt / den * d - pose.t);
    xy = p.head<2>();
    return true;
  };
  auto level = [&](const Eigen::Vector2d& xy) { return board_level(board, look, xy.x(), xy.y()); };
  return render_plane(cam, cv::Rect(0, 0, cam.width(), cam.height()), hit, level, look.background, look.supersample,
                      look.noise_sigma, rng);
}

cv::Mat render_target(const vision::CameraModel& cam, const core::Vec3& centre_crf, const TargetLook& look,
                      std::mt19937& rng) {
  const double dist = centre_crf.norm();
  if (!(dist > 0) || !(look.diameter_m > 0) || !(look.plate_m >= look.diameter_m))
    throw std::invalid_argument("render_target: the target needs a distance > 0 and a plate at least its diameter");
  // The plate faces the camera: its normal is the line of sight to the centre; in-plane axes e1
  // (horizontal) and e2.
  const core::Vec3 n = centre_crf / dist;
  const core::Vec3 up = std::abs(n.z()) < 0.9 ? core::Vec3::UnitZ() : core::Vec3::UnitY();
  const core::Vec3 e1 = n.cross(up).normalized(), e2 = n.cross(e1);
  auto hit = [&](double u, double v, Eigen::Vector2d& xy) {
    const core::Vec3 ray = cam.pixel_to_crf_ray({u, v});
    const double den = ray.dot(n);
    if (den < 1e-9) return false;
    const core::Vec3 q = dist / den * ray - centre_crf;
    xy = {q.dot(e1), q.dot(e2)};
    return true;
  };
  const double r = 0.5 * look.diameter_m, half = 0.5 * look.plate_m;
  auto level = [&](const Eigen::Vector2d& xy) {
    if (xy.squaredNorm() <= r * r) return look.disc;
    if (std::abs(xy.x()) <= half && std::abs(xy.y()) <= half) return look.plate;
    return look.background;
  };
  // The pixels the plate covers: its outline projected, 3 px of margin.
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (int k = 0; k < 64; ++k) {
    const double a = 2 * core::kPi * k / 64, s = half * std::sqrt(2.0);
    const auto uv = cam.project_crf(centre_crf + s * (std::cos(a) * e1 + std::sin(a) * e2));
    if (!uv) throw std::invalid_argument("render_target: the plate reaches behind the camera");
    u0 = std::min(u0, uv->x());
    u1 = std::max(u1, uv->x());
    v0 = std::min(v0, uv->y());
    v1 = std::max(v1, uv->y());
  }
  const cv::Rect roi(static_cast<int>(std::floor(u0)) - 3, static_cast<int>(std::floor(v0)) - 3,
                     static_cast<int>(std::ceil(u1 - u0)) + 7, static_cast<int>(std::ceil(v1 - v0)) + 7);
  return render_plane(cam, roi, hit, level, look.background, look.supersample, look.noise_sigma, rng);
}

std::vector<BoardPose> chessboard_poses(const vision::CameraModel& cam, const Board& board, int views,
                                        int margin, std::mt19937& rng) {
  if (views < 1) throw std::invalid_argument("chessboard_poses: at least one view");
  const auto& k = cam.intrinsics();
  const double s = board.square_m;
  // The board's outline (margin included) and its centre, on the board plane.
  const double x0 = -(1 + margin) * s, x1 = (board.cols + margin) * s;
  const double y0 = -(1 + margin) * s, y1 = (board.rows + margin) * s;
  const Eigen::Vector3d centre(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0);
  std::uniform_real_distribution<double> tilt(-core::deg_to_rad(40), core::deg_to_rad(40));
  std::uniform_real_distribution<double> spin(-core::deg_to_rad(25), core::deg_to_rad(25));
  std::uniform_real_distribution<double> fill(0.45, 0.75), offset(-1, 1);
  std::vector<BoardPose> poses;
  for (int tries = 0; static_cast<int>(poses.size()) < views; ++tries) {
    if (tries > 1000 * views) throw std::invalid_argument("chessboard_poses: the board does not fit the image");
    BoardPose p;
    p.r = (Eigen::AngleAxisd(spin(rng), Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitX()))
              .toRotationMatrix();
    const double dist = (x1 - x0) * k.fx / (fill(rng) * cam.width());
    const Eigen::Vector3d aim(offset(rng) * 0.35 * cam.width() / k.fx, offset(rng) * 0.35 * cam.height() / k.fy, 1);
    p.t = dist * aim - p.r * centre;
    bool inside = true;
    for (double x : {x0, x1})
      for (double y : {y0, y1}) {
        const Eigen::Vector3d c = p.r * Eigen::Vector3d(x, y, 0) + p.t;
        const auto uv = cam.project_crf(core::Vec3(c.z(), c.x(), c.y()));
        inside = inside && uv && cam.in_image(*uv, 8) &&
                 cam.pixel_to_crf_ray(*uv).dot(core::Vec3(c.z(), c.x(), c.y()).normalized()) > std::cos(1e-6);
      }
    if (inside) poses.push_back(p);
  }
  return poses;
}

std::vector<Observation> simulate_boresight(const vision::CameraModel& cam, const std::string& id,
                                            const core::Geodetic& site, double heading, double pitch,
                                            double roll, double declination, double distance_m, int targets,
                                            const ErrorModel& e, std::mt19937& rng,
                                            std::vector<core::Vec3>* truth_crf) {
  if (truth_crf) truth_crf->clear();
  const core::Vec3 cam_ecef = core::geodetic_to_ecef(site);
  const core::Mat3 r_en = core::ecef_to_ned_rotation(site.lat_rad, site.lon_rad);
  const core::Mat3 r_nb = core::m321(heading, pitch, roll);  // NED -> BRF
  std::normal_distribution<double> unit(0.0, 1.0);
  auto gps = [&](const core::Vec3& p, double d) {
    const double s = e.gps_sigma_m + e.gps_ppm * 1e-6 * d;
    return core::Vec3(p.x() + s * unit(rng), p.y() + s * unit(rng), p.z() + s * unit(rng));
  };
  std::vector<Observation> out;
  for (const core::Vec3& b : target_grid(0.8 * cam.fov_horizontal_rad(), 0.8 * cam.fov_vertical_rad(), targets)) {
    const core::Vec3 p_crf = distance_m / b.x() * b;
    const auto uv = cam.project_crf(p_crf);
    if (!uv || !cam.in_image(*uv)) continue;
    const core::Vec3 p_ned = r_nb.transpose() * (cam.alignment().transpose() * p_crf);
    Observation o;
    o.camera = id;
    o.target_ecef = gps(cam_ecef + r_en.transpose() * p_ned, p_crf.norm());
    o.camera_ecef = gps(cam_ecef, p_crf.norm());
    o.heading_mag_rad = core::wrap_pi(heading - declination + e.ahrs_sigma_rad * unit(rng));
    o.pitch_rad = pitch + e.ahrs_sigma_rad * unit(rng);
    o.roll_rad = roll + e.ahrs_sigma_rad * unit(rng);
    o.declination_rad = declination;
    o.u_px = uv->x() + e.pixel_sigma_px * unit(rng);
    o.v_px = uv->y() + e.pixel_sigma_px * unit(rng);
    o.line = static_cast<int>(out.size()) + 2;
    out.push_back(o);
    if (truth_crf) truth_crf->push_back(p_crf);
  }
  return out;
}

}  // namespace dsaa::calibration
