// dsaa-calibrate: camera intrinsics from chessboard views, boresight alignment from surveyed
// targets, the alignment's predicted accuracy, and a simulated session (docs/calibration.md).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "dsaa/calibration/boresight.hpp"
#include "dsaa/calibration/intrinsics.hpp"
#include "dsaa/calibration/simulation.hpp"
#include "dsaa/calibration/targets.hpp"
#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"

namespace cal = dsaa::calibration;
namespace core = dsaa::core;
namespace fs = std::filesystem;

namespace {

const char* kUsage =
    "usage:\n"
    "  dsaa-calibrate intrinsics --images DIR --board COLSxROWS --square-mm S --out FILE.yaml\n"
    "                 [--fix-aspect] [--zero-skew] [--drop-outliers] [--outlier-factor F]\n"
    "                 [--detector auto|classic|sector] [--subpix-window 11|auto]\n"
    "  dsaa-calibrate boresight --observations FILE.csv --camera FILE.yaml --out FILE.yaml\n"
    "                 [--camera-id ID] [--gps-mm 3] [--gps-ppm 1] [--pixel-sigma-px 1] [--ahrs-sigma-deg 0]\n"
    "  dsaa-calibrate predict (--camera FILE.yaml | --fov-deg HxV --ifov-deg I) [--targets N]\n"
    "                 [--distance-m 2,4,5,10,20] [--gps-mm 3] [--gps-ppm 1] [--pixel-sigma-px 1]\n"
    "  dsaa-calibrate simulate --camera FILE.yaml --out DIR [--views 12] [--board 9x6] [--square-mm 25]\n"
    "                 [--targets 20] [--distance-m 4] [--yaw-deg 1.5] [--pitch-deg -0.8] [--roll-deg 0.6]\n"
    "                 [--target-mm 100] [--camera-id ID] [--seed 1] [--gps-mm 3] [--gps-ppm 1]\n"
    "  dsaa-calibrate measure-targets --observations SURVEY.csv --out OBS.csv [--report REPORT.csv]\n"
    "--camera reads a `model:` block at the top or under `camera:` (deploy/config/camera_*.yaml).\n";

struct BadUsage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Options {
 public:
  Options(int argc, char** argv, const std::set<std::string>& values, const std::set<std::string>& flags) {
    for (int i = 2; i < argc; ++i) {
      const std::string k = argv[i];
      if (flags.count(k)) {
        flags_.insert(k);
      } else if (values.count(k)) {
        if (i + 1 >= argc) throw BadUsage(k + " needs a value");
        v_[k] = argv[++i];
      } else {
        throw BadUsage("unknown option " + k);
      }
    }
  }
  bool flag(const std::string& k) const { return flags_.count(k) > 0; }
  bool has(const std::string& k) const { return v_.count(k) > 0; }
  std::string str(const std::string& k) const {
    if (!has(k)) throw BadUsage(k + " is required");
    return v_.at(k);
  }
  std::string str(const std::string& k, const std::string& fallback) const { return has(k) ? v_.at(k) : fallback; }
  double num(const std::string& k, double fallback) const {
    if (!has(k)) return fallback;
    return to_num(k, v_.at(k));
  }
  double num(const std::string& k) const { return to_num(k, str(k)); }
  static double to_num(const std::string& k, const std::string& s) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
      throw BadUsage(k + ": '" + s + "' is not a finite number");
    return v;
  }

 private:
  std::map<std::string, std::string> v_;
  std::set<std::string> flags_;
};

dsaa::vision::CameraModel load_camera(const std::string& file) {
  const auto c = dsaa::config::Config::load_file(file);
  if (c.has("model")) return dsaa::vision::CameraModel::from_config(c.child("model"));
  return dsaa::vision::CameraModel::from_config(c.child("camera").child("model"));
}

std::string camera_id_of(const std::string& file) {
  const auto c = dsaa::config::Config::load_file(file);
  if (auto cam = c.optional_child("camera")) return cam->get<std::string>("id", "camera");
  return "camera";
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

cal::ErrorModel error_model(const Options& o) {
  cal::ErrorModel e;
  e.gps_sigma_m = o.num("--gps-mm", 3.0) * 1e-3;
  e.gps_ppm = o.num("--gps-ppm", 1.0);
  e.pixel_sigma_px = o.num("--pixel-sigma-px", 1.0);
  e.ahrs_sigma_rad = core::deg_to_rad(o.num("--ahrs-sigma-deg", 0.0));
  if (e.gps_sigma_m < 0 || e.gps_ppm < 0 || e.pixel_sigma_px < 0 || e.ahrs_sigma_rad < 0)
    throw BadUsage("error sigmas must be >= 0");
  return e;
}

int intrinsics(int argc, char** argv) {
  const Options o(argc, argv, {"--images", "--board", "--square-mm", "--out", "--outlier-factor", "--detector",
                                "--subpix-window"},
                  {"--fix-aspect", "--zero-skew", "--drop-outliers"});
  const cal::Board board = cal::parse_board(o.str("--board"), o.num("--square-mm"));
  cal::IntrinsicOptions opt;
  opt.fix_aspect = o.flag("--fix-aspect");
  opt.zero_skew = o.flag("--zero-skew");
  opt.drop_outliers = o.flag("--drop-outliers");
  opt.outlier_factor = o.num("--outlier-factor", opt.outlier_factor);
  const auto choice = cal::parse_detector(o.str("--detector", "auto"));
  const std::string out = o.str("--out");
  const std::string win = o.str("--subpix-window", "11");
  const double win_px = win == "auto" ? 0 : Options::to_num("--subpix-window", win);
  if (win_px < 0 || win_px > 50 || win_px != std::floor(win_px))
    throw BadUsage("--subpix-window must be auto or a whole number of pixels in 1..50");
  const auto files = cal::list_images(o.str("--images"));
  if (files.empty()) throw std::invalid_argument("no jpg/png/tif/bmp images in " + o.str("--images"));
  std::vector<cal::ViewDetection> views;
  int classic = 0, sector = 0;
  for (const auto& f : files) {
    views.push_back(cal::detect_board_file(f, board, choice, static_cast<int>(win_px)));
    const auto& v = views.back();
    classic += v.classic;
    sector += v.sector;
    const std::string name = fs::path(f).filename().string();
    if (v.usable())
      std::cerr << name << ": board found by " << v.found_by() << " (corners from " << v.used << ")\n";
    else
      std::cerr << name << ": skipped: " << v.message << "\n";
  }
  std::cerr << "classic detector: " << classic << " of " << files.size() << " views, sector-based: " << sector
            << "\n";
  const cal::IntrinsicResult r = cal::calibrate_intrinsics(views, board, opt);
  std::cerr << std::fixed << std::setprecision(3);
  for (const auto& v : r.views)
    std::cerr << fs::path(v.file).filename().string() << ": RMS " << v.rms_px << " px"
              << (v.outlier ? (v.used ? "  OUTLIER" : "  OUTLIER, dropped") : "") << "\n";
  std::cerr << "fx " << r.k.fx << " +- " << r.k_sigma.fx << ", fy " << r.k.fy << " +- " << r.k_sigma.fy
            << ", cx " << r.k.cx << " +- " << r.k_sigma.cx << ", cy " << r.k.cy << " +- " << r.k_sigma.cy
            << std::setprecision(6) << ", skew " << r.k.skew << " +- " << r.k_sigma.skew << "\n"
            << "k1 " << r.d.k1 << " +- " << r.d_sigma.k1 << ", k2 " << r.d.k2 << " +- " << r.d_sigma.k2 << ", p1 "
            << r.d.p1 << " +- " << r.d_sigma.p1 << ", p2 " << r.d.p2 << " +- " << r.d_sigma.p2 << ", k3 " << r.d.k3
            << " +- " << r.d_sigma.k3 << "\n"
            << std::setprecision(4) << "RMS " << r.rms_px << " px (" << r.solver << ")\n";
  write_file(out, cal::intrinsics_yaml(r, board, opt));
  return 0;
}

int boresight(int argc, char** argv) {
  const Options o(argc, argv,
                  {"--observations", "--camera", "--out", "--camera-id", "--gps-mm", "--gps-ppm",
                   "--pixel-sigma-px", "--ahrs-sigma-deg"},
                  {});
  const std::string camera_file = o.str("--camera");
  const auto camera = load_camera(camera_file);
  const std::string id = o.str("--camera-id", camera_id_of(camera_file));
  const cal::ErrorModel e = error_model(o);
  const std::string path = o.str("--observations");
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read " + path);
  const auto obs = cal::read_observations(in, path);
  std::vector<cal::VectorPair> pairs;
  for (const auto& ob : obs)
    if (ob.camera == id) pairs.push_back(cal::line_of_sight(ob, camera, e));
  if (pairs.empty()) throw std::invalid_argument(path + ": no observation of camera '" + id + "'");
  cal::Alignment a = cal::davenport_q_method(pairs);
  // The intrinsics' own principal-point errors, when the file has them (dsaa-calibrate intrinsics).
  const auto cfg = dsaa::config::Config::load_file(camera_file);
  if (auto se = cfg.optional_child("standard_errors")) {
    const double sx = se->get_range("cx_px", 0, 1e4), sy = se->get_range("cy_px", 0, 1e4);
    cal::add_principal_point_uncertainty(a, camera, sx, sy);
    std::cerr << "principal point 1 sigma (" << sx << ", " << sy << ") px included in the alignment's errors\n";
  }
  auto deg = [](double r) { return core::rad_to_deg(r); };
  std::cerr << std::setprecision(5) << "camera " << id << ": " << pairs.size() << " observations\n"
            << "yaw " << deg(a.yaw_rad) << " +- " << deg(std::sqrt(a.euler_covariance(0, 0))) << " deg, pitch "
            << deg(a.pitch_rad) << " +- " << deg(std::sqrt(a.euler_covariance(1, 1))) << " deg, roll "
            << deg(a.roll_rad) << " +- " << deg(std::sqrt(a.euler_covariance(2, 2))) << " deg\n"
            << "pointing 1 sigma " << deg(a.pointing_sigma_rad) << " deg, residual RMS "
            << deg(a.residual_rms_rad) << " deg, chi2 " << a.chi2 << " for " << a.dof << " dof\n";
  write_file(o.str("--out"), cal::alignment_yaml(camera, a, static_cast<int>(pairs.size()), id));
  return 0;
}

int predict(int argc, char** argv) {
  const Options o(argc, argv,
                  {"--camera", "--fov-deg", "--ifov-deg", "--targets", "--distance-m", "--gps-mm", "--gps-ppm",
                   "--pixel-sigma-px"},
                  {});
  double fov_h, fov_v, ifov;
  if (o.has("--camera")) {
    const auto cam = load_camera(o.str("--camera"));
    fov_h = cam.fov_horizontal_rad();
    fov_v = cam.fov_vertical_rad();
    ifov = cal::ifov_rad(cam);
  } else {
    const std::string f = o.str("--fov-deg");
    const auto x = f.find_first_of("xX");
    if (x == std::string::npos) throw BadUsage("--fov-deg: expected HxV, e.g. 24x18");
    fov_h = core::deg_to_rad(Options::to_num("--fov-deg", f.substr(0, x)));
    fov_v = core::deg_to_rad(Options::to_num("--fov-deg", f.substr(x + 1)));
    ifov = core::deg_to_rad(o.num("--ifov-deg"));
  }
  if (o.has("--ifov-deg")) ifov = core::deg_to_rad(o.num("--ifov-deg"));
  const double n = o.num("--targets", 12);
  if (n != std::floor(n)) throw BadUsage("--targets must be an integer");
  const cal::ErrorModel e = error_model(o);
  std::vector<double> distances;
  std::stringstream ds(o.str("--distance-m", "2,4,5,10,20"));
  for (std::string d; std::getline(ds, d, ',');) distances.push_back(Options::to_num("--distance-m", d));
  std::cout << "distance_m,fov_width_m,fov_height_m,ifov_length_m,gps_sigma_m,targets,grid,los_sigma_deg,"
               "yaw_sigma_deg,pitch_sigma_deg,roll_sigma_deg,pointing_sigma_deg\n";
  for (double d : distances) {
    const auto p = cal::predict_accuracy(fov_h, fov_v, ifov, d, static_cast<int>(n), e);
    std::cout << std::setprecision(4) << d << "," << p.fov_width_m << "," << p.fov_height_m << ","
              << std::setprecision(3) << p.ifov_length_m << "," << p.gps_sigma_m << "," << p.targets << ","
              << p.grid_cols << "x" << p.grid_rows << "," << std::setprecision(4) << core::rad_to_deg(p.los_sigma_rad)
              << "," << core::rad_to_deg(p.yaw_sigma_rad) << "," << core::rad_to_deg(p.pitch_sigma_rad) << ","
              << core::rad_to_deg(p.roll_sigma_rad) << "," << core::rad_to_deg(p.pointing_sigma_rad) << "\n";
  }
  // Where the GPS error equals one IFOV (thesis 3.2.3).
  std::cerr << "GPS error equals one IFOV at " << std::setprecision(3)
            << e.gps_sigma_m / (ifov - e.gps_ppm * 1e-6) << " m\n";
  return 0;
}

int simulate(int argc, char** argv) {
  const Options o(argc, argv,
                  {"--camera", "--out", "--views", "--board", "--square-mm", "--targets", "--distance-m", "--yaw-deg",
                   "--pitch-deg", "--roll-deg", "--camera-id", "--seed", "--gps-mm", "--gps-ppm", "--ahrs-sigma-deg",
                   "--target-mm"},
                  {});
  const std::string camera_file = o.str("--camera");
  const auto base = load_camera(camera_file);
  const std::string id = o.str("--camera-id", camera_id_of(camera_file));
  const auto truth = dsaa::vision::CameraModel(
      base.width(), base.height(), base.intrinsics(), base.distortion(),
      core::camera_alignment(core::deg_to_rad(o.num("--yaw-deg", 1.5)), core::deg_to_rad(o.num("--pitch-deg", -0.8)),
                             core::deg_to_rad(o.num("--roll-deg", 0.6))));
  const cal::Board board = cal::parse_board(o.str("--board", "9x6"), o.num("--square-mm", 25));
  const double views = o.num("--views", 12), targets = o.num("--targets", 20);
  if (views != std::floor(views) || views < 1 || targets != std::floor(targets))
    throw BadUsage("--views and --targets must be whole numbers");
  const std::string dir = o.str("--out");
  fs::create_directories(dir);
  std::mt19937 rng(static_cast<unsigned>(o.num("--seed", 1)));
  const cal::ChessboardLook look;
  const auto poses = cal::chessboard_poses(truth, board, static_cast<int>(views), look.margin_squares, rng);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    std::ostringstream name;
    name << dir << "/view_" << std::setw(2) << std::setfill('0') << i + 1 << ".png";
    if (!cv::imwrite(name.str(), cal::render_chessboard(truth, board, poses[i], look, rng)))
      throw std::runtime_error("cannot write " + name.str());
  }
  // A calibration site near Naples (the thesis's), aircraft level, heading 30 deg true,
  // declination 3 deg east; targets at the distance thesis table 3.7 recommends (4 m).
  const core::Geodetic site{core::deg_to_rad(40.89), core::deg_to_rad(14.29), 30.0};
  // The pixel is not simulated: each target is drawn in its own image, measured by measure-targets.
  cal::ErrorModel e = error_model(o);
  e.pixel_sigma_px = 0;
  std::vector<core::Vec3> truth_crf;
  auto obs = cal::simulate_boresight(truth, id, site, core::deg_to_rad(30), core::deg_to_rad(1.2),
                                     core::deg_to_rad(-0.7), core::deg_to_rad(3.0), o.num("--distance-m", 4.0),
                                     static_cast<int>(targets), e, rng, &truth_crf);
  cal::TargetLook target;
  target.diameter_m = o.num("--target-mm", 100) * 1e-3;
  target.plate_m = 2 * target.diameter_m;
  if (!(target.diameter_m > 0)) throw BadUsage("--target-mm must be > 0");
  fs::create_directories(dir + "/targets");
  std::ostringstream truth_px;
  truth_px << "image,u_px,v_px\n" << std::setprecision(10);
  for (std::size_t i = 0; i < obs.size(); ++i) {
    std::ostringstream name;
    name << "targets/target_" << std::setw(2) << std::setfill('0') << i + 1 << ".png";
    if (!cv::imwrite(dir + "/" + name.str(), cal::render_target(truth, truth_crf[i], target, rng)))
      throw std::runtime_error("cannot write " + dir + "/" + name.str());
    truth_px << name.str() << "," << obs[i].u_px << "," << obs[i].v_px << "\n";
    obs[i].image = name.str();
    obs[i].u_px = obs[i].v_px = NAN;
  }
  write_file(dir + "/targets_truth.csv", truth_px.str());
  std::ofstream csv(dir + "/survey.csv");
  cal::write_observations(csv, obs);
  if (!csv) throw std::runtime_error("cannot write " + dir + "/survey.csv");
  write_file(dir + "/truth.yaml", "# dsaa-calibrate simulate: the camera the views and targets were made with\n"
                                  "camera:\n  id: " + id + "\n" +
                                      [&] {
                                        std::string m = cal::model_block_yaml(truth, true), out;
                                        std::istringstream is(m);
                                        for (std::string l; std::getline(is, l);) out += "  " + l + "\n";
                                        return out;
                                      }());
  std::cerr << poses.size() << " chessboard views and " << obs.size() << " target images in " << dir << "\n";
  return 0;
}

int measure_targets(int argc, char** argv) {
  const Options o(argc, argv, {"--observations", "--out", "--report"}, {});
  const std::string path = o.str("--observations");
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read " + path);
  auto obs = cal::read_observations(in, path);
  const fs::path base = fs::path(path).parent_path();
  std::vector<cal::Observation> measured;
  std::ostringstream report;
  report << "image,u_px,v_px,sigma_px,snr,area_px,diameter_px,roundness,background,noise_sigma\n";
  for (auto& ob : obs) {
    if (ob.image.empty())
      throw std::invalid_argument(path + ":" + std::to_string(ob.line) + ": no image named (column 'image')");
    const fs::path file = fs::path(ob.image).is_absolute() ? fs::path(ob.image) : base / ob.image;
    try {
      const cal::TargetMeasurement m = cal::measure_target_file(file.string());
      ob.u_px = m.u_px;
      ob.v_px = m.v_px;
      measured.push_back(ob);
      std::cerr << std::fixed << std::setprecision(3) << ob.image << ": target at (" << m.u_px << ", " << m.v_px
                << ") px, sigma " << std::setprecision(4) << m.sigma_px << " px, SNR " << std::setprecision(1)
                << m.snr << ", diameter " << m.diameter_px << " px, roundness " << std::setprecision(3)
                << m.roundness << "\n";
      report << std::setprecision(6) << ob.image << "," << m.u_px << "," << m.v_px << "," << m.sigma_px << ","
             << m.snr << "," << m.area_px << "," << m.diameter_px << "," << m.roundness << "," << m.background
             << "," << m.noise_sigma << "\n";
    } catch (const std::invalid_argument& e) {
      std::cerr << "skipped: " << e.what() << "\n";
    }
  }
  std::cerr << measured.size() << " of " << obs.size() << " target images measured\n";
  if (measured.empty()) throw std::invalid_argument(path + ": no target measured in any image");
  std::ostringstream csv;
  cal::write_observations(csv, measured);
  write_file(o.str("--out"), csv.str());
  if (o.has("--report")) write_file(o.str("--report"), report.str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  try {
    if (cmd == "intrinsics") return intrinsics(argc, argv);
    if (cmd == "boresight") return boresight(argc, argv);
    if (cmd == "predict") return predict(argc, argv);
    if (cmd == "simulate") return simulate(argc, argv);
    if (cmd == "measure-targets") return measure_targets(argc, argv);
    if (cmd == "--help" || cmd == "-h") {
      std::cout << kUsage;
      return 0;
    }
    std::cerr << "dsaa-calibrate: " << (cmd.empty() ? "no command" : "unknown command '" + cmd + "'") << "\n" << kUsage;
    return 2;
  } catch (const BadUsage& e) {
    std::cerr << "dsaa-calibrate " << cmd << ": " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dsaa-calibrate " << cmd << ": " << e.what() << "\n";
    return 1;
  }
}
