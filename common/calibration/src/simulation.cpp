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

}  // namespace

cv::Mat render_chessboard(const vision::CameraModel& cam, const Board& board, const BoardPose& pose,
                          const ChessboardLook& look, std::mt19937& rng) {
  const int w = cam.width(), h = cam.height();
  // Board-plane point of every pixel corner (u +- 0.5, v +- 0.5): the ray through the lens
  // model, in OpenCV's frame, meets the plane p = r * (x, y, 0) + t.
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
  std::vector<Eigen::Vector2d> corner(static_cast<std::size_t>(w + 1) * (h + 1));
  std::vector<char> ok(corner.size());
  for (int j = 0; j <= h; ++j)
    for (int i = 0; i <= w; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * (w + 1) + i;
      ok[k] = hit(i - 0.5, j - 0.5, corner[k]);
    }
  cv::Mat img(h, w, CV_8UC1);
  std::normal_distribution<double> noise(0.0, look.noise_sigma);
  const int ss = std::max(1, look.supersample);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const std::size_t k00 = static_cast<std::size_t>(j) * (w + 1) + i, k10 = k00 + 1,
                        k01 = k00 + (w + 1), k11 = k01 + 1;
      double level;
      if (!(ok[k00] && ok[k10] && ok[k01] && ok[k11])) {
        level = look.background;
      } else {
        const double l00 = board_level(board, look, corner[k00].x(), corner[k00].y());
        const bool flat = l00 == board_level(board, look, corner[k10].x(), corner[k10].y()) &&
                          l00 == board_level(board, look, corner[k01].x(), corner[k01].y()) &&
                          l00 == board_level(board, look, corner[k11].x(), corner[k11].y());
        if (flat) {
          level = l00;
        } else {  // an edge crosses the pixel: area average, corners bilinearly interpolated
          double sum = 0;
          for (int b = 0; b < ss; ++b)
            for (int a = 0; a < ss; ++a) {
              const double fu = (a + 0.5) / ss, fv = (b + 0.5) / ss;
              const Eigen::Vector2d p = (1 - fu) * (1 - fv) * corner[k00] + fu * (1 - fv) * corner[k10] +
                                        (1 - fu) * fv * corner[k01] + fu * fv * corner[k11];
              sum += board_level(board, look, p.x(), p.y());
            }
          level = sum / (ss * ss);
        }
      }
      img.at<unsigned char>(j, i) = cv::saturate_cast<unsigned char>(level + noise(rng));
    }
  return img;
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
                                            const ErrorModel& e, std::mt19937& rng) {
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
  }
  return out;
}

}  // namespace dsaa::calibration
