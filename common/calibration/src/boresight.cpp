#include "dsaa/calibration/boresight.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <istream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "dsaa/calibration/intrinsics.hpp"
#include "dsaa/core/units.hpp"

namespace dsaa::calibration {

namespace {

// Largest |v0 x v_i| over the unit vectors: 0 when every vector is parallel (or antiparallel) to
// the first, so none pins the rotation about that axis.
double max_cross(const std::vector<core::Vec3>& v) {
  double m = 0;
  for (const auto& x : v) m = std::max(m, v.front().cross(x).norm());
  return m;
}

constexpr double kParallelSin = 1e-6;  // below ~0.2 arcsec two lines of sight count as parallel

}  // namespace

void alignment_covariance(const std::vector<VectorPair>& pairs, Alignment& a) {
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  for (const auto& p : pairs) {
    const core::Vec3 b = p.crf.normalized();
    info += (Eigen::Matrix3d::Identity() - b * b.transpose()) / (p.sigma_rad * p.sigma_rad);
  }
  a.covariance = info.inverse();
  map_covariance(a);
}

void add_principal_point_uncertainty(Alignment& a, const vision::CameraModel& camera, double sigma_cx_px,
                                     double sigma_cy_px) {
  // A principal point off by (dcx, dcy) turns every CRF ray alike: about the CRF Z axis by
  // dcx / fx and about its Y axis by dcy / fy. The q-method absorbs it into the alignment.
  const auto& k = camera.intrinsics();
  a.covariance(2, 2) += (sigma_cx_px / k.fx) * (sigma_cx_px / k.fx);
  a.covariance(1, 1) += (sigma_cy_px / k.fy) * (sigma_cy_px / k.fy);
  map_covariance(a);
}

void map_covariance(Alignment& a) {
  // (yaw, pitch, roll) of exp(-[d x]) A, differentiated numerically in the CRF rotation d.
  constexpr double h = 1e-6;
  Eigen::Matrix3d j;
  for (int k = 0; k < 3; ++k) {
    const core::Mat3 plus = Eigen::AngleAxisd(-h, core::Vec3::Unit(k)).toRotationMatrix() * a.brf_to_crf;
    const core::Mat3 minus = Eigen::AngleAxisd(h, core::Vec3::Unit(k)).toRotationMatrix() * a.brf_to_crf;
    const core::Vec3 ep = core::m321_to_euler(plus), em = core::m321_to_euler(minus);
    for (int r = 0; r < 3; ++r) j(r, k) = core::angle_diff(ep[r], em[r]) / (2 * h);
  }
  a.euler_covariance = j * a.covariance * j.transpose();
  a.pointing_sigma_rad = std::sqrt(std::max(0.0, a.covariance(1, 1) + a.covariance(2, 2)));
}

Alignment davenport_q_method(const std::vector<VectorPair>& pairs) {
  std::vector<core::Vec3> b, r;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    const std::string which = "observation " + std::to_string(i + 1) + ": ";
    if (!p.crf.allFinite() || !p.brf.allFinite())
      throw std::invalid_argument(which + "a line of sight is not finite (NaN or infinity)");
    if (p.crf.norm() < 1e-12 || p.brf.norm() < 1e-12)
      throw std::invalid_argument(which + "a line of sight is the zero vector");
    if (!std::isfinite(p.sigma_rad) || p.sigma_rad <= 0)
      throw std::invalid_argument(which + "its sigma must be finite and > 0");
    b.push_back(p.crf.normalized());
    r.push_back(p.brf.normalized());
  }
  if (pairs.size() < 2)
    throw std::invalid_argument("Wahba's problem needs at least 2 non-parallel lines of sight (got " +
                                std::to_string(pairs.size()) + ")");
  if (max_cross(b) < kParallelSin || max_cross(r) < kParallelSin)
    throw std::invalid_argument("Wahba's problem needs at least 2 non-parallel lines of sight: all " +
                                std::to_string(pairs.size()) + " are parallel in the " +
                                (max_cross(b) < kParallelSin ? "CRF" : "BRF") +
                                ", which leaves the rotation about them free");
  // Davenport's K matrix (Shuster's convention, scalar last): B = sum w b r^T.
  Eigen::Matrix3d bm = Eigen::Matrix3d::Zero();
  core::Vec3 z = core::Vec3::Zero();
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double w = 1.0 / (pairs[i].sigma_rad * pairs[i].sigma_rad);
    bm += w * b[i] * r[i].transpose();
    z += w * b[i].cross(r[i]);
  }
  const double tr = bm.trace();
  Eigen::Matrix4d k;
  k.topLeftCorner<3, 3>() = bm + bm.transpose() - tr * Eigen::Matrix3d::Identity();
  k.topRightCorner<3, 1>() = z;
  k.bottomLeftCorner<1, 3>() = z.transpose();
  k(3, 3) = tr;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(k);
  const Eigen::Vector4d q = es.eigenvectors().col(3);  // largest eigenvalue last
  const core::Vec3 qv = q.head<3>();
  const double q4 = q(3);
  Alignment a;
  a.brf_to_crf = (q4 * q4 - qv.squaredNorm()) * Eigen::Matrix3d::Identity() +
                 2 * qv * qv.transpose() - 2 * q4 * core::skew(qv);
  a.q = Eigen::Quaterniond(a.brf_to_crf).normalized();
  const core::Vec3 e = core::m321_to_euler(a.brf_to_crf);
  a.yaw_rad = e[0];
  a.pitch_rad = e[1];
  a.roll_rad = e[2];
  double ss = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const core::Vec3 pred = a.brf_to_crf * r[i];
    const double ang = std::atan2(pred.cross(b[i]).norm(), pred.dot(b[i]));
    a.residual_rad.push_back(ang);
    ss += ang * ang;
    a.chi2 += (b[i] - pred).squaredNorm() / (pairs[i].sigma_rad * pairs[i].sigma_rad);
  }
  a.residual_rms_rad = std::sqrt(ss / static_cast<double>(b.size()));
  a.dof = 2 * static_cast<int>(b.size()) - 3;
  alignment_covariance(pairs, a);
  return a;
}

const std::vector<std::string>& observation_columns() {
  static const std::vector<std::string> c{"camera",     "target_x_m", "target_y_m",  "target_z_m",
                                          "camera_x_m", "camera_y_m", "camera_z_m",  "heading_deg",
                                          "pitch_deg",  "roll_deg",   "declination_deg", "u_px",
                                          "v_px"};
  return c;
}

namespace {
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  std::istringstream is(line);
  while (std::getline(is, cur, ',')) {
    const auto a = cur.find_first_not_of(" \t\r");
    const auto z = cur.find_last_not_of(" \t\r");
    f.push_back(a == std::string::npos ? "" : cur.substr(a, z - a + 1));
  }
  if (!line.empty() && line.back() == ',') f.push_back("");
  return f;
}
}  // namespace

std::vector<Observation> read_observations(std::istream& in, const std::string& name) {
  const auto& cols = observation_columns();
  std::map<std::string, std::size_t> index;
  std::vector<Observation> out;
  std::string line;
  int n = 0;
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument(name + ":" + std::to_string(n) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++n;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto f = split_csv(line);
    if (index.empty()) {
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (f[i] != "image" && std::find(cols.begin(), cols.end(), f[i]) == cols.end())
          fail("unknown column '" + f[i] + "' in the header (docs/calibration.md lists the columns)");
        if (!index.emplace(f[i], i).second) fail("column '" + f[i] + "' appears twice in the header");
      }
      // With an image per row (dsaa-calibrate simulate's survey.csv) the pixel is measured later.
      for (const auto& c : cols)
        if (!index.count(c) && !(index.count("image") && (c == "u_px" || c == "v_px")))
          fail("the header lacks column '" + c + "'");
      if (index.count("u_px") != index.count("v_px")) fail("the header has only one of u_px, v_px");
      continue;
    }
    if (f.size() != index.size())
      fail("has " + std::to_string(f.size()) + " fields, the header " + std::to_string(index.size()));
    auto num = [&](const std::string& c) {
      const std::string& s = f[index.at(c)];
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size()) fail("column '" + c + "': '" + s + "' is not a number");
      if (!std::isfinite(v)) fail("column '" + c + "': " + s + " is not finite");
      return v;
    };
    Observation o;
    o.line = n;
    o.camera = f[index.at("camera")];
    if (o.camera.empty()) fail("column 'camera' is empty");
    o.target_ecef = {num("target_x_m"), num("target_y_m"), num("target_z_m")};
    o.camera_ecef = {num("camera_x_m"), num("camera_y_m"), num("camera_z_m")};
    o.heading_mag_rad = core::deg_to_rad(num("heading_deg"));
    o.pitch_rad = core::deg_to_rad(num("pitch_deg"));
    o.roll_rad = core::deg_to_rad(num("roll_deg"));
    o.declination_rad = core::deg_to_rad(num("declination_deg"));
    if (index.count("image")) {
      o.image = f[index.at("image")];
      if (o.image.empty()) fail("column 'image' is empty");
    }
    if (index.count("u_px")) {
      o.u_px = num("u_px");
      o.v_px = num("v_px");
    }
    if (std::abs(o.pitch_rad) > core::kPi / 2) fail("column 'pitch_deg' must lie in [-90, 90]");
    out.push_back(o);
  }
  if (index.empty()) throw std::invalid_argument(name + ": no header line");
  return out;
}

void write_observations(std::ostream& out, const std::vector<Observation>& obs) {
  const auto& cols = observation_columns();
  const bool images = std::any_of(obs.begin(), obs.end(), [](const Observation& o) { return !o.image.empty(); });
  const bool pixels = !images || std::all_of(obs.begin(), obs.end(), [](const Observation& o) {
    return std::isfinite(o.u_px) && std::isfinite(o.v_px);
  });
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (pixels || (cols[i] != "u_px" && cols[i] != "v_px")) out << (i ? "," : "") << cols[i];
  out << (images ? ",image" : "") << "\n" << std::setprecision(17);  // round-trips a double (ECEF to 1e-9 m)
  for (const auto& o : obs) {
    out << o.camera << "," << o.target_ecef.x() << "," << o.target_ecef.y() << "," << o.target_ecef.z()
        << "," << o.camera_ecef.x() << "," << o.camera_ecef.y() << "," << o.camera_ecef.z() << ","
        << core::rad_to_deg(o.heading_mag_rad) << "," << core::rad_to_deg(o.pitch_rad) << ","
        << core::rad_to_deg(o.roll_rad) << "," << core::rad_to_deg(o.declination_rad);
    if (pixels) out << "," << o.u_px << "," << o.v_px;
    if (images) out << "," << o.image;
    out << "\n";
  }
}

double ErrorModel::sigma_rad(double d, double ifov) const {
  const double gps = gps_sigma_m + gps_ppm * 1e-6 * d;
  const double pix = pixel_sigma_px * ifov;
  return std::sqrt(pix * pix + 2 * (gps / d) * (gps / d) + ahrs_sigma_rad * ahrs_sigma_rad);
}

double ifov_rad(const vision::CameraModel& camera) {
  const auto& k = camera.intrinsics();
  return 1.0 / std::sqrt(k.fx * k.fy);
}

VectorPair line_of_sight(const Observation& o, const vision::CameraModel& camera, const ErrorModel& e) {
  const std::string where = "observation on line " + std::to_string(o.line) + ": ";
  const core::Vec3 d_ecef = o.target_ecef - o.camera_ecef;
  const double dist = d_ecef.norm();
  if (!(dist >= 0.1))
    throw std::invalid_argument(where + "the target is " + std::to_string(dist) +
                                " m from the camera (at least 0.1 m needed)");
  if (!std::isfinite(o.u_px) || !std::isfinite(o.v_px))
    throw std::invalid_argument(where + "no pixel (image " + o.image +
                                " not measured: run dsaa-calibrate measure-targets first)");
  if (!camera.in_image({o.u_px, o.v_px}))
    throw std::invalid_argument(where + "pixel (" + std::to_string(o.u_px) + ", " + std::to_string(o.v_px) +
                                ") lies outside the " + std::to_string(camera.width()) + "x" +
                                std::to_string(camera.height()) + " image");
  const core::Geodetic g = core::ecef_to_geodetic(o.camera_ecef);
  const core::Vec3 ned = core::ecef_to_ned_rotation(g.lat_rad, g.lon_rad) * d_ecef;
  const double heading = core::true_heading_from_magnetic(o.heading_mag_rad, o.declination_rad);
  VectorPair p;
  p.brf = (core::m321(heading, o.pitch_rad, o.roll_rad) * ned).normalized();
  p.crf = camera.pixel_to_crf_ray({o.u_px, o.v_px});
  p.sigma_rad = e.sigma_rad(dist, ifov_rad(camera));
  return p;
}

std::vector<core::Vec3> target_grid(double fov_h, double fov_v, int targets, int* cols_out, int* rows_out) {
  if (targets < 2) throw std::invalid_argument("at least 2 targets needed (got " + std::to_string(targets) + ")");
  const double aspect = std::tan(fov_h / 2) / std::tan(fov_v / 2);
  int cols = targets, rows = 1;
  for (int r = 1; r <= targets; ++r) {
    if (targets % r) continue;
    const int c = targets / r;
    if (std::abs(std::log(double(c) / r / aspect)) < std::abs(std::log(double(cols) / rows / aspect))) {
      cols = c;
      rows = r;
    }
  }
  std::vector<core::Vec3> v;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double x = std::tan(fov_h / 2) * (2.0 * (c + 0.5) / cols - 1);
      const double y = std::tan(fov_v / 2) * (2.0 * (r + 0.5) / rows - 1);
      v.push_back(core::Vec3(1, x, y).normalized());
    }
  if (cols_out) *cols_out = cols;
  if (rows_out) *rows_out = rows;
  return v;
}

AccuracyPrediction predict_accuracy(double fov_h, double fov_v, double ifov, double distance_m, int targets,
                                    const ErrorModel& e) {
  if (!(fov_h > 0 && fov_h < core::kPi && fov_v > 0 && fov_v < core::kPi))
    throw std::invalid_argument("field of view must lie in (0, 180) deg");
  if (!(ifov > 0) || !std::isfinite(ifov)) throw std::invalid_argument("IFOV must be > 0");
  if (!(distance_m > 0) || !std::isfinite(distance_m)) throw std::invalid_argument("distance must be > 0");
  AccuracyPrediction p;
  p.distance_m = distance_m;
  p.fov_width_m = 2 * distance_m * std::tan(fov_h / 2);
  p.fov_height_m = 2 * distance_m * std::tan(fov_v / 2);
  p.ifov_length_m = distance_m * ifov;
  p.gps_sigma_m = e.gps_sigma_m + e.gps_ppm * 1e-6 * distance_m;
  p.targets = targets;
  p.los_sigma_rad = e.sigma_rad(distance_m, ifov);
  std::vector<VectorPair> pairs;
  for (const auto& b : target_grid(fov_h, fov_v, targets, &p.grid_cols, &p.grid_rows))
    pairs.push_back({b, b, e.sigma_rad(distance_m / b.x(), ifov)});  // on a plane at distance_m
  Alignment a;
  alignment_covariance(pairs, a);
  p.yaw_sigma_rad = std::sqrt(a.euler_covariance(0, 0));
  p.pitch_sigma_rad = std::sqrt(a.euler_covariance(1, 1));
  p.roll_sigma_rad = std::sqrt(a.euler_covariance(2, 2));
  p.pointing_sigma_rad = a.pointing_sigma_rad;
  return p;
}

std::string alignment_yaml(const vision::CameraModel& intrinsics, const Alignment& a, int n,
                           const std::string& id) {
  const vision::CameraModel cam(intrinsics.width(), intrinsics.height(), intrinsics.intrinsics(),
                                intrinsics.distortion(), a.brf_to_crf);
  auto deg = [](double rad) { return core::rad_to_deg(rad); };
  std::ostringstream o;
  o << std::setprecision(6);
  o << "# dsaa-calibrate boresight: camera " << id << ", " << n << " observations, Davenport q-method;"
    << " residual RMS " << deg(a.residual_rms_rad) << " deg, chi2 " << a.chi2 << " (dof " << a.dof << ")\n"
    << "# 1 sigma: yaw " << deg(std::sqrt(a.euler_covariance(0, 0))) << " deg, pitch "
    << deg(std::sqrt(a.euler_covariance(1, 1))) << " deg, roll " << deg(std::sqrt(a.euler_covariance(2, 2)))
    << " deg, boresight pointing " << deg(a.pointing_sigma_rad) << " deg\n"
    << "# Paste the model block (or its alignment line) into the camera's config (camera.model).\n";
  o << model_block_yaml(cam, true);
  o << "alignment_sigma_deg: {yaw_deg: " << deg(std::sqrt(a.euler_covariance(0, 0)))
    << ", pitch_deg: " << deg(std::sqrt(a.euler_covariance(1, 1)))
    << ", roll_deg: " << deg(std::sqrt(a.euler_covariance(2, 2))) << ", pointing_deg: " << deg(a.pointing_sigma_rad)
    << "}\n";
  o << "quaternion_brf_to_crf: {w: " << std::setprecision(12) << a.q.w() << ", x: " << a.q.x() << ", y: " << a.q.y()
    << ", z: " << a.q.z() << "}\n";
  return o.str();
}

}  // namespace dsaa::calibration
