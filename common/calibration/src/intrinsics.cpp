#include "dsaa/calibration/intrinsics.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/version.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "dsaa/core/units.hpp"

namespace dsaa::calibration {

namespace fs = std::filesystem;

std::vector<cv::Point3f> Board::object_points() const {
  std::vector<cv::Point3f> p;
  p.reserve(static_cast<std::size_t>(cols) * rows);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      p.emplace_back(static_cast<float>(c * square_m), static_cast<float>(r * square_m), 0.f);
  return p;
}

Board parse_board(const std::string& s, double square_mm) {
  const auto x = s.find_first_of("xX");
  auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 4 ||
        !std::all_of(part.begin(), part.end(), [](unsigned char ch) { return std::isdigit(ch); }))
      throw std::invalid_argument("board '" + s + "': expected COLSxROWS inner corners, e.g. 9x6");
    return std::stoi(part);
  };
  if (x == std::string::npos)
    throw std::invalid_argument("board '" + s + "': expected COLSxROWS inner corners, e.g. 9x6");
  Board b{number(s.substr(0, x)), number(s.substr(x + 1)), square_mm * 1e-3};
  if (b.cols < 2 || b.rows < 2)
    throw std::invalid_argument("board '" + s + "': needs at least 2 x 2 inner corners");
  if (!std::isfinite(square_mm) || square_mm <= 0)
    throw std::invalid_argument("square size must be a finite number of mm > 0");
  return b;
}

std::vector<std::string> list_images(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::invalid_argument("'" + dir + "' is not a readable folder");
  static const std::vector<std::string> exts{".jpg", ".jpeg", ".png", ".tif", ".tiff", ".bmp"};
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (std::find(exts.begin(), exts.end(), ext) != exts.end()) files.push_back(e.path().string());
  }
  if (ec) throw std::invalid_argument("cannot list '" + dir + "': " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

DetectorChoice parse_detector(const std::string& name) {
  if (name == "auto") return DetectorChoice::Auto;
  if (name == "classic") return DetectorChoice::Classic;
  if (name == "sector") return DetectorChoice::Sector;
  throw std::invalid_argument("detector '" + name + "': expected auto, classic or sector");
}

ViewDetection detect_board(const cv::Mat& gray, const Board& board, DetectorChoice choice,
                           int subpix_window) {
  ViewDetection v;
  v.size = gray.size();
  const cv::Size pattern(board.cols, board.rows);
  std::vector<cv::Point2f> classic, sector;
  if (choice != DetectorChoice::Sector) {
    v.classic = cv::findChessboardCorners(gray, pattern, classic,
                                          cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    if (v.classic) {
      // Half-window: OpenCV's calibration sample uses 11 px; 0 keeps it below half the smallest
      // corner spacing so the window never reaches a neighbouring corner.
      double spacing = 1e9;
      for (int r = 0; r < board.rows; ++r)
        for (int c = 0; c < board.cols; ++c) {
          const cv::Point2f p = classic[r * board.cols + c];
          if (c + 1 < board.cols) spacing = std::min(spacing, cv::norm(p - classic[r * board.cols + c + 1]));
          if (r + 1 < board.rows) spacing = std::min(spacing, cv::norm(p - classic[(r + 1) * board.cols + c]));
        }
      const int win = subpix_window > 0 ? subpix_window : std::clamp(static_cast<int>(0.5 * spacing) - 1, 2, 11);
      cv::cornerSubPix(gray, classic, cv::Size(win, win), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-4));
    }
  }
  if (choice != DetectorChoice::Classic)
    v.sector = cv::findChessboardCornersSB(gray, pattern, sector,
                                           cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY);
  if (v.classic) {
    v.corners = classic;
    v.used = "classic";
  } else if (v.sector) {
    v.corners = sector;
    v.used = "sector";
  } else {
    v.message = "no " + std::to_string(board.cols) + "x" + std::to_string(board.rows) +
                " chessboard found by the " +
                (choice == DetectorChoice::Auto ? std::string("classic or sector-based detector")
                 : choice == DetectorChoice::Classic ? std::string("classic detector")
                                                     : std::string("sector-based detector"));
  }
  return v;
}

ViewDetection detect_board_file(const std::string& file, const Board& board, DetectorChoice choice,
                                int subpix_window) {
  cv::Mat img = cv::imread(file, cv::IMREAD_GRAYSCALE);
  if (img.empty()) {
    ViewDetection v;
    v.file = file;
    v.message = "cannot read the image";
    return v;
  }
  ViewDetection v = detect_board(img, board, choice, subpix_window);
  v.file = file;
  return v;
}

std::string ViewDetection::found_by() const {
  return classic && sector ? "classic+sector" : classic ? "classic" : sector ? "sector" : "none";
}

vision::CameraModel IntrinsicResult::model() const {
  return vision::CameraModel(width, height, k, d, core::Mat3::Identity());
}

namespace {

constexpr int kIntr = 10;  // fx fy cx cy skew k1 k2 p1 p2 k3

vision::CameraModel model_from(const double* p, cv::Size size) {
  return vision::CameraModel(size.width, size.height, vision::Intrinsics{p[0], p[1], p[2], p[3], p[4]},
                             vision::Distortion{p[5], p[6], p[7], p[8], p[9]}, core::Mat3::Identity());
}

// Residuals (projected - measured, u then v) of one view; false if a point is behind the camera.
bool view_residuals(const vision::CameraModel& cam, const double* pose,
                    const std::vector<cv::Point3f>& obj, const std::vector<cv::Point2f>& img,
                    double* out) {
  const Eigen::Vector3d rv(pose[0], pose[1], pose[2]);
  const double angle = rv.norm();
  const Eigen::Matrix3d r = angle > 0 ? Eigen::AngleAxisd(angle, rv / angle).toRotationMatrix()
                                      : Eigen::Matrix3d::Identity();
  const Eigen::Vector3d t(pose[3], pose[4], pose[5]);
  for (std::size_t i = 0; i < obj.size(); ++i) {
    const Eigen::Vector3d pc = r * Eigen::Vector3d(obj[i].x, obj[i].y, obj[i].z) + t;  // OpenCV frame
    const auto uv = cam.project_crf(core::Vec3(pc.z(), pc.x(), pc.y()));
    if (!uv) return false;
    out[2 * i] = uv->x() - img[i].x;
    out[2 * i + 1] = uv->y() - img[i].y;
  }
  return true;
}

struct Problem {
  const std::vector<std::vector<cv::Point2f>>& img;
  std::vector<cv::Point3f> obj;
  cv::Size size;
  bool fix_aspect, zero_skew;
  double aspect;  // fy / fx, held with fix_aspect

  std::size_t n_res() const { return 2 * obj.size() * img.size(); }
  void tie(std::vector<double>& p) const {
    if (fix_aspect) p[1] = p[0] * aspect;
    if (zero_skew) p[4] = 0;
  }
  bool free(int j) const { return !((j == 1 && fix_aspect) || (j == 4 && zero_skew)); }
  // All residuals; false if the parameters are not a valid camera or a point falls behind it.
  bool residuals(const std::vector<double>& p, Eigen::VectorXd& r) const {
    r.resize(static_cast<Eigen::Index>(n_res()));
    try {
      const vision::CameraModel cam = model_from(p.data(), size);
      for (std::size_t v = 0; v < img.size(); ++v)
        if (!view_residuals(cam, &p[kIntr + 6 * v], obj, img[v], r.data() + 2 * obj.size() * v))
          return false;
    } catch (const std::invalid_argument&) {
      return false;
    }
    return r.allFinite();
  }
  // Jacobian over the free parameters (central differences; a pose column touches its view only).
  Eigen::MatrixXd jacobian(std::vector<double> p, const std::vector<int>& cols) const {
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n_res()),
                                              static_cast<Eigen::Index>(cols.size()));
    const std::size_t n = obj.size();
    std::vector<double> a(2 * n), b(2 * n);
    Eigen::VectorXd ra, rb;
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const int k = cols[c];
      const double h = 1e-6 * std::max(1.0, std::abs(p[k]));
      const double keep = p[k];
      if (k < kIntr) {
        p[k] = keep + h;
        tie(p);
        residuals(p, ra);
        p[k] = keep - h;
        tie(p);
        residuals(p, rb);
        j.col(static_cast<Eigen::Index>(c)) = (ra - rb) / (2 * h);
      } else {
        const std::size_t v = static_cast<std::size_t>(k - kIntr) / 6;
        const vision::CameraModel cam = model_from(p.data(), size);
        p[k] = keep + h;
        view_residuals(cam, &p[kIntr + 6 * v], obj, img[v], a.data());
        p[k] = keep - h;
        view_residuals(cam, &p[kIntr + 6 * v], obj, img[v], b.data());
        for (std::size_t i = 0; i < 2 * n; ++i)
          j(static_cast<Eigen::Index>(2 * n * v + i), static_cast<Eigen::Index>(c)) = (a[i] - b[i]) / (2 * h);
      }
      p[k] = keep;
      tie(p);
    }
    return j;
  }
};

std::vector<double> per_view_rms(const Eigen::VectorXd& r, std::size_t views, std::size_t n) {
  std::vector<double> out(views);
  for (std::size_t v = 0; v < views; ++v)
    out[v] = std::sqrt(r.segment(static_cast<Eigen::Index>(2 * n * v), static_cast<Eigen::Index>(2 * n))
                           .squaredNorm() / static_cast<double>(n));
  return out;
}

}  // namespace

Refinement refine_intrinsics(const std::vector<std::vector<cv::Point2f>>& corners, const Board& board,
                             cv::Size size, const vision::Intrinsics& k0, const vision::Distortion& d0,
                             std::vector<cv::Vec3d> rvecs, std::vector<cv::Vec3d> tvecs,
                             bool fix_aspect, bool zero_skew) {
  if (corners.size() != rvecs.size() || corners.size() != tvecs.size() || corners.empty())
    throw std::invalid_argument("refine_intrinsics: one pose per view needed");
  Problem pr{corners, board.object_points(), size, fix_aspect, zero_skew, k0.fy / k0.fx};
  std::vector<double> p{k0.fx, k0.fy, k0.cx, k0.cy, k0.skew, d0.k1, d0.k2, d0.p1, d0.p2, d0.k3};
  // Poses appended as [rvec, tvec] per view.
  for (std::size_t v = 0; v < corners.size(); ++v) {
    for (int i = 0; i < 3; ++i) p.push_back(rvecs[v][i]);
    for (int i = 0; i < 3; ++i) p.push_back(tvecs[v][i]);
  }
  pr.tie(p);
  std::vector<int> cols;
  for (int j = 0; j < static_cast<int>(p.size()); ++j)
    if (j >= kIntr || pr.free(j)) cols.push_back(j);

  Eigen::VectorXd r;
  if (!pr.residuals(p, r)) throw std::invalid_argument("refine_intrinsics: the start is not a valid camera");
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  Refinement out;
  Eigen::MatrixXd j = pr.jacobian(p, cols);
  for (int it = 0; it < 200; ++it) {
    out.iterations = it + 1;
    const Eigen::MatrixXd a = j.transpose() * j;
    const Eigen::VectorXd g = j.transpose() * r;
    Eigen::MatrixXd damped = a;
    damped.diagonal() += lambda * a.diagonal();
    const Eigen::VectorXd step = damped.ldlt().solve(-g);
    std::vector<double> q = p;
    for (std::size_t c = 0; c < cols.size(); ++c) q[cols[c]] += step[static_cast<Eigen::Index>(c)];
    pr.tie(q);
    Eigen::VectorXd rq;
    if (step.allFinite() && pr.residuals(q, rq) && rq.squaredNorm() < cost) {
      const double gain = cost - rq.squaredNorm();
      p = q;
      r = rq;
      cost = r.squaredNorm();
      lambda = std::max(lambda / 10, 1e-12);
      j = pr.jacobian(p, cols);
      if (gain < 1e-14 * cost) break;
    } else {
      lambda *= 10;
      if (lambda > 1e12) break;
    }
  }
  // Standard errors: residual variance times the inverse normal matrix (as calibrateCamera).
  const double dof = static_cast<double>(r.size()) - static_cast<double>(cols.size());
  const double sigma2 = cost / std::max(1.0, dof);
  const Eigen::MatrixXd cov = sigma2 * (j.transpose() * j).inverse();
  double se[kIntr] = {0};
  for (std::size_t c = 0; c < cols.size(); ++c)
    if (cols[c] < kIntr) se[cols[c]] = std::sqrt(std::max(0.0, cov(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(c))));
  if (fix_aspect) se[1] = se[0] * pr.aspect;
  out.k = {p[0], p[1], p[2], p[3], p[4]};
  out.d = {p[5], p[6], p[7], p[8], p[9]};
  out.k_sigma = {se[0], se[1], se[2], se[3], se[4]};
  out.d_sigma = {se[5], se[6], se[7], se[8], se[9]};
  out.view_rms_px = per_view_rms(r, corners.size(), pr.obj.size());
  out.rms_px = std::sqrt(cost / static_cast<double>(r.size() / 2));
  return out;
}

namespace {

struct Pass {
  IntrinsicResult res;
  std::vector<double> view_rms;
};

Pass calibrate_once(const std::vector<const ViewDetection*>& views, const Board& board,
                    const IntrinsicOptions& opt) {
  const cv::Size size = views.front()->size;
  std::vector<std::vector<cv::Point3f>> obj(views.size(), board.object_points());
  std::vector<std::vector<cv::Point2f>> img;
  for (const auto* v : views) img.push_back(v->corners);
  cv::Mat camera = cv::Mat::eye(3, 3, CV_64F), dist = cv::Mat::zeros(5, 1, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat std_intr, std_extr, per_view;
  const int flags = opt.fix_aspect ? cv::CALIB_FIX_ASPECT_RATIO : 0;
  const double rms = cv::calibrateCamera(obj, img, size, camera, dist, rvecs, tvecs, std_intr,
                                         std_extr, per_view, flags);
  Pass out;
  IntrinsicResult& r = out.res;
  r.width = size.width;
  r.height = size.height;
  r.k = {camera.at<double>(0, 0), camera.at<double>(1, 1), camera.at<double>(0, 2),
         camera.at<double>(1, 2), 0.0};
  r.d = {dist.at<double>(0), dist.at<double>(1), dist.at<double>(2), dist.at<double>(3),
         dist.at<double>(4)};
  // OpenCV before 4.7 divides the residual sum of squares by (points - parameters) instead of
  // (residuals - parameters), which inflates every standard error by about sqrt(2)
  // (opencv/opencv#19803, fixed by #22992): rescaled here to the corrected formula.
  double scale = 1.0;
#if CV_VERSION_MAJOR < 4 || (CV_VERSION_MAJOR == 4 && CV_VERSION_MINOR < 7)
  {
    const double n = static_cast<double>(img.size() * board.object_points().size());
    const double k = (opt.fix_aspect ? 8.0 : 9.0) + 6.0 * static_cast<double>(img.size());
    scale = std::sqrt((n - k) / (2 * n - k));
  }
#endif
  auto sd = [&](int i) { return scale * std_intr.at<double>(i); };
  // With a fixed aspect OpenCV estimates fy alone (fx = aspect * fy): both share its error.
  const double sfx = opt.fix_aspect ? sd(1) * r.k.fx / r.k.fy : sd(0);
  r.k_sigma = {sfx, sd(1), sd(2), sd(3), 0.0};
  r.d_sigma = {sd(4), sd(5), sd(6), sd(7), sd(8)};
  r.rms_px = rms;
  r.solver = "opencv";
  for (std::size_t i = 0; i < rvecs.size(); ++i) {
    r.rvecs.push_back(cv::Vec3d(rvecs[i].ptr<double>()));
    r.tvecs.push_back(cv::Vec3d(tvecs[i].ptr<double>()));
  }
  for (int i = 0; i < per_view.rows; ++i) out.view_rms.push_back(per_view.at<double>(i));
  if (!opt.zero_skew) {
    const Refinement f = refine_intrinsics(img, board, size, r.k, r.d, r.rvecs, r.tvecs, opt.fix_aspect, false);
    r.k = f.k;
    r.d = f.d;
    r.k_sigma = f.k_sigma;
    r.d_sigma = f.d_sigma;
    r.rms_px = f.rms_px;
    r.solver = "opencv+lm";
    out.view_rms = f.view_rms_px;
  }
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

IntrinsicResult calibrate_intrinsics(const std::vector<ViewDetection>& all, const Board& board,
                                     const IntrinsicOptions& opt) {
  if (!(opt.outlier_factor > 1))
    throw std::invalid_argument("outlier factor must be > 1 (got " + std::to_string(opt.outlier_factor) + ")");
  std::vector<const ViewDetection*> views;
  for (const auto& v : all)
    if (v.usable()) views.push_back(&v);
  if (views.size() < 3)
    throw std::invalid_argument("only " + std::to_string(views.size()) +
                                " view(s) with a board: calibration needs at least 3");
  for (const auto* v : views)
    if (v->size != views.front()->size)
      throw std::invalid_argument("'" + v->file + "' is " + std::to_string(v->size.width) + "x" +
                                  std::to_string(v->size.height) + ", the first view " +
                                  std::to_string(views.front()->size.width) + "x" +
                                  std::to_string(views.front()->size.height) +
                                  ": all views must come from one camera mode");
  Pass first = calibrate_once(views, board, opt);
  const double limit = opt.outlier_factor * median(first.view_rms);
  std::vector<ViewStat> stats;
  std::vector<const ViewDetection*> kept;
  for (std::size_t i = 0; i < views.size(); ++i) {
    ViewStat s{views[i]->file, views[i]->used, views[i]->found_by(), first.view_rms[i],
               first.view_rms[i] > limit, true};
    if (s.outlier && opt.drop_outliers) s.used = false;
    if (s.used) kept.push_back(views[i]);
    stats.push_back(s);
  }
  if (kept.size() < 3)
    throw std::invalid_argument("dropping the outlier views leaves " + std::to_string(kept.size()) +
                                " view(s): calibration needs at least 3");
  if (kept.size() == views.size()) {
    first.res.views = stats;
    return first.res;
  }
  Pass second = calibrate_once(kept, board, opt);
  for (std::size_t i = 0, k = 0; i < stats.size(); ++i)
    if (stats[i].used) stats[i].rms_px = second.view_rms[k++];
  second.res.views = stats;
  return second.res;
}

std::string model_block_yaml(const vision::CameraModel& cam, bool with_alignment) {
  std::ostringstream o;
  o << std::setprecision(10);
  const auto& k = cam.intrinsics();
  const auto& d = cam.distortion();
  o << "model:\n"
    << "  width_px: " << cam.width() << "\n  height_px: " << cam.height() << "\n"
    << "  fx_px: " << k.fx << "\n  fy_px: " << k.fy << "\n"
    << "  cx_px: " << k.cx << "\n  cy_px: " << k.cy << "\n  skew: " << k.skew << "\n"
    << "  k1: " << d.k1 << "\n  k2: " << d.k2 << "\n  p1: " << d.p1 << "\n  p2: " << d.p2
    << "\n  k3: " << d.k3 << "\n";
  if (with_alignment) {
    const core::Vec3 e = core::m321_to_euler(cam.alignment());
    o << "  alignment: {yaw_deg: " << core::rad_to_deg(e[0]) << ", pitch_deg: " << core::rad_to_deg(e[1])
      << ", roll_deg: " << core::rad_to_deg(e[2]) << "}\n";
  }
  return o.str();
}

std::string intrinsics_yaml(const IntrinsicResult& r, const Board& board, const IntrinsicOptions& opt) {
  std::ostringstream o;
  o << std::setprecision(10);
  int used = 0, outliers = 0;
  for (const auto& v : r.views) {
    used += v.used;
    outliers += v.outlier;
  }
  o << "# dsaa-calibrate intrinsics: " << board.cols << "x" << board.rows << " inner corners, "
    << board.square_m * 1e3 << " mm squares; " << used << " of " << r.views.size()
    << " views used, " << outliers << " outlier(s); RMS " << std::setprecision(4) << r.rms_px
    << " px; " << (opt.fix_aspect ? "fixed aspect" : "free aspect") << ", "
    << (opt.zero_skew ? "zero skew" : "skew estimated") << "; solver " << r.solver << "\n"
    << std::setprecision(10);
  o << "# Paste the model block into the camera's config (deploy/config/camera_<id>.yaml,\n"
       "# camera.model) and add its alignment from dsaa-calibrate boresight.\n";
  o << model_block_yaml(r.model(), false);
  o << "standard_errors:   # 1 sigma; 0 = held fixed\n"
    << "  fx_px: " << r.k_sigma.fx << "\n  fy_px: " << r.k_sigma.fy << "\n"
    << "  cx_px: " << r.k_sigma.cx << "\n  cy_px: " << r.k_sigma.cy << "\n  skew: " << r.k_sigma.skew
    << "\n  k1: " << r.d_sigma.k1 << "\n  k2: " << r.d_sigma.k2 << "\n  p1: " << r.d_sigma.p1
    << "\n  p2: " << r.d_sigma.p2 << "\n  k3: " << r.d_sigma.k3 << "\n";
  o << "rms_px: " << r.rms_px << "\n";
  o << "views:\n";
  for (const auto& v : r.views)
    o << "  - {file: \"" << fs::path(v.file).filename().string() << "\", corners: " << v.detector << ", found_by: " << v.found_by
      << ", rms_px: " << std::setprecision(4) << v.rms_px << std::setprecision(10)
      << ", outlier: " << (v.outlier ? "true" : "false") << ", used: " << (v.used ? "true" : "false")
      << "}\n";
  return o.str();
}

}  // namespace dsaa::calibration
