// A simulated calibration end to end through dsaa-calibrate (thesis 3.2): `simulate` draws
// chessboard views and target images through the panchromatic camera's lens model, surveying the targets through a
// known alignment; `intrinsics`, `measure-targets` and `boresight` must recover both within their own predicted
// standard errors, and the recovered block must load through the camera config loader and,
// in eo_detection's config, give dsaa-batch the EO answers the true model gives.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>
#include <cmath>
#include <sstream>

#include "dsaa/camera/camera_settings.hpp"
#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/vision/camera_model.hpp"

namespace fs = std::filesystem;
using dsaa::config::Config;

namespace {

int run(const std::string& args, const std::string& log) {
  const std::string cmd = std::string(DSAA_BIN_DIR) + "/dsaa-calibrate " + args + " 2>" + log;
  return std::system(cmd.c_str());
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Reads a CSV with a header into rows of column -> field.
std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    if (header.empty()) {
      header = f;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < f.size() && i < header.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

// The measured target centroids against the simulation's true projections: RMS per axis, the
// larger of the two [px].
double centroid_rms(const std::string& d, std::size_t targets) {
  std::map<std::string, std::pair<double, double>> truth;
  for (const auto& r : read_csv(d + "/targets_truth.csv")) truth[r.at("image")] = {std::stod(r.at("u_px")), std::stod(r.at("v_px"))};
  const auto measured = read_csv(d + "/measured.csv");
  EXPECT_EQ(measured.size(), targets);
  EXPECT_EQ(truth.size(), targets);
  double su = 0, sv = 0;
  for (const auto& r : measured) {
    const auto t = truth.at(r.at("image"));
    su += std::pow(std::stod(r.at("u_px")) - t.first, 2);
    sv += std::pow(std::stod(r.at("v_px")) - t.second, 2);
  }
  return std::sqrt(std::max(su, sv) / std::max<std::size_t>(measured.size(), 1));
}

// Runs the chain of dsaa-calibrate simulate / intrinsics / measure-targets / boresight into `d`;
// the boresight's pixel sigma is the centroid error measured against the simulation's truth.
// Returns that error [px].
double calibrate_simulated(const std::string& d, const std::string& pan, const std::string& alignment) {
  double rms = -1;
  [&] {
    ASSERT_EQ(run("simulate --camera " + pan + " --out " + d + " --views 12 --targets 20 --distance-m 4 --seed 5 " +
                      alignment,
                  d + ".simulate.log"),
              0)
        << slurp(d + ".simulate.log");
    ASSERT_EQ(run("intrinsics --images " + d + " --board 9x6 --square-mm 25 --out " + d + "/intrinsics.yaml",
                  d + ".intrinsics.log"),
              0)
        << slurp(d + ".intrinsics.log");
    ASSERT_EQ(run("measure-targets --observations " + d + "/survey.csv --out " + d + "/observations.csv --report " +
                      d + "/measured.csv",
                  d + ".measure.log"),
              0)
        << slurp(d + ".measure.log");
    rms = centroid_rms(d, 20);
    std::ostringstream px;
    px << std::max(rms, 0.001);
    ASSERT_EQ(run("boresight --observations " + d + "/observations.csv --camera " + d +
                      "/intrinsics.yaml --camera-id pan --pixel-sigma-px " + px.str() + " --out " + d +
                      "/alignment.yaml",
                  d + ".boresight.log"),
              0)
        << slurp(d + ".boresight.log");
  }();
  return rms;
}

struct BatchEo {
  int correct = -1;
  double az_std_deg = 0, el_std_deg = 0;
};

// dsaa-batch on the built-in chasing encounter (the one whose cues the panchromatic camera
// answers) with the deployed config, eo_detection's pan model replaced by `pan_model` and the
// scene rendered with the deployed camera_pan.yaml (batch.scene_cameras).
BatchEo batch_with(const std::string& d, const std::string& name, const YAML::Node* pan_model) {
  const std::string deploy = std::string(DSAA_DEPLOY_DIR) + "/config/";
  YAML::Node batch = YAML::LoadFile(deploy + "batch.yaml");
  for (auto it = batch["sources"].begin(); it != batch["sources"].end(); ++it)
    it->second = deploy + it->second.as<std::string>();
  if (pan_model) {
    YAML::Node eo = YAML::LoadFile(deploy + "eo_detection.yaml");
    for (auto cam : eo["cameras"])
      if (cam["id"].as<std::string>() == "pan") cam["model"] = *pan_model;
    std::ofstream(d + "/eo_" + name + ".yaml") << eo;
    batch["sources"]["eo_detection"] = d + "/eo_" + name + ".yaml";
    batch["batch"]["scene_cameras"]["pan"] = deploy + "camera_pan.yaml";
  }
  std::ofstream(d + "/batch_" + name + ".yaml") << batch;
  const std::string log = d + "/batch_" + name + ".log";
  const std::string cmd = std::string(DSAA_BIN_DIR) + "/dsaa-batch --builtin chasing --config " + d + "/batch_" +
                          name + ".yaml --out " + d + "/batch_" + name + ".csv 2>" + log;
  BatchEo r;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << slurp(log);
  std::istringstream in(slurp(log));
  for (std::string line; std::getline(in, line);) {
    double az = 0, el = 0;
    int n = 0;
    // (%lf reads the "nan" of a run without a correct answer.)
    if (std::sscanf(line.c_str(), "ALL: EO error std az %lf el %lf deg over %d correct", &az, &el, &n) == 3) {
      r.correct = n;
      r.az_std_deg = az;
      r.el_std_deg = el;
    }
  }
  EXPECT_GE(r.correct, 0) << "no EO summary line in " << log;
  return r;
}

}  // namespace

TEST(CalibrateTool, SimulatedSessionRecovered) {
  const fs::path dir = fs::path(testing::TempDir()) / "calibrate_sim";
  fs::remove_all(dir);
  const std::string pan = std::string(DSAA_DEPLOY_DIR) + "/config/camera_pan.yaml";
  const std::string d = dir.string();
  // The targets drawn in their images and measured: the centroid error against the truth (a
  // 100 mm disc at 4 m, 36 px; docs/calibration.md).
  const double centroid = calibrate_simulated(d, pan, "");
  if (HasFatalFailure()) return;
  std::cout << "measured centroid error RMS " << centroid << " px\n";
  EXPECT_GT(centroid, 0);
  EXPECT_LT(centroid, 0.05);

  const auto truth_cfg = Config::load_file(d + "/truth.yaml");
  const auto truth = dsaa::vision::CameraModel::from_config(truth_cfg.child("camera").child("model"));
  const auto intr = Config::load_file(d + "/intrinsics.yaml");
  const auto se = intr.child("standard_errors");
  const auto m = intr.child("model");
  // Every chessboard view found; intrinsics within 4 of their own standard errors.
  EXPECT_EQ(intr.node()["views"].size(), 12u);
  EXPECT_LT(intr.get<double>("rms_px"), 0.15);
  for (const char* key : {"fx_px", "fy_px", "cx_px", "cy_px", "skew", "k1", "k2", "p1", "p2", "k3"}) {
    const double t = truth_cfg.child("camera").child("model").get<double>(key);
    const double e = m.get<double>(key), s = se.get<double>(key);
    EXPECT_GT(s, 0) << key;
    EXPECT_LT(std::abs(e - t), 4 * s) << key << ": " << e << " vs " << t << " (sigma " << s << ")";
  }
  EXPECT_NEAR(m.get<double>("fx_px"), truth.intrinsics().fx, 0.001 * truth.intrinsics().fx);

  // The alignment within 4 of its predicted sigma (the boresight's, the principal point's).
  const auto al = Config::load_file(d + "/alignment.yaml");
  const auto a = al.child("model").child("alignment");
  const auto as = al.child("alignment_sigma_deg");
  const auto ta = truth_cfg.child("camera").child("model").child("alignment");
  for (const char* key : {"yaw_deg", "pitch_deg", "roll_deg"}) {
    const double e = a.get<double>(key), t = ta.get<double>(key), s = as.get<double>(key);
    EXPECT_GT(s, 0) << key;
    EXPECT_LT(s, 0.1) << key;  // a useful calibration: well below the 0.1 deg the AHRS gives
    EXPECT_LT(std::abs(e - t), 4 * s) << key << ": " << e << " vs " << t << " (sigma " << s << ")";
  }
  const auto recovered = dsaa::vision::CameraModel::from_config(al.child("model"));
  const double pointing = std::acos(std::min(
      1.0, (recovered.alignment().transpose() * dsaa::core::Vec3::UnitX()).dot(truth.alignment().transpose() *
                                                                                dsaa::core::Vec3::UnitX())));
  EXPECT_LT(dsaa::core::rad_to_deg(pointing), 4 * as.get<double>("pointing_deg"));

  // The recovered model block in place of camera_pan.yaml's: the camera service's loader takes it.
  YAML::Node cfg = YAML::LoadFile(pan);
  cfg["camera"]["model"] = YAML::Load(slurp(d + "/alignment.yaml"))["model"];
  std::ofstream(d + "/camera_pan.yaml") << cfg;
  const auto loaded = Config::load_file(d + "/camera_pan.yaml");
  const auto settings = dsaa::camera::load_camera_settings(loaded.child("camera"));
  EXPECT_NEAR(settings.model.intrinsics().fx, m.get<double>("fx_px"), 1e-6);
  EXPECT_LT((settings.model.alignment() - recovered.alignment()).norm(), 1e-12);
}

TEST(CalibrateTool, CalibratedModelDrivesEoInTheBatch) {
  // The deployed panchromatic camera is the truth (alignment 0); its calibration, in
  // eo_detection's config, must answer the batch's cues as the true model does; the same
  // calibration turned 0.6 deg in yaw (beyond the 0.5 deg tolerance) must not.
  const fs::path dir = fs::path(testing::TempDir()) / "calibrate_batch";
  fs::remove_all(dir);
  const std::string d = dir.string();
  calibrate_simulated(d, std::string(DSAA_DEPLOY_DIR) + "/config/camera_pan.yaml",
                      "--yaw-deg 0 --pitch-deg 0 --roll-deg 0");
  if (HasFatalFailure()) return;
  const YAML::Node model = YAML::LoadFile(d + "/alignment.yaml")["model"];
  YAML::Node turned = YAML::Clone(model);
  turned["alignment"]["yaw_deg"] = turned["alignment"]["yaw_deg"].as<double>() + 0.6;
  const BatchEo base = batch_with(d, "base", nullptr);
  const BatchEo calibrated = batch_with(d, "calibrated", &model);
  const BatchEo misaligned = batch_with(d, "misaligned", &turned);
  ASSERT_GE(base.correct, 10);
  EXPECT_GE(calibrated.correct, base.correct - 2);
  EXPECT_LE(calibrated.az_std_deg, base.az_std_deg + 0.01);
  EXPECT_LE(calibrated.el_std_deg, base.el_std_deg + 0.01);
  EXPECT_LE(misaligned.correct, base.correct / 2);
}

TEST(CalibrateTool, RefusesBadInputWithAReason) {
  const fs::path dir = fs::path(testing::TempDir()) / "calibrate_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string d = dir.string();
  // No images: an error naming the folder.
  EXPECT_NE(run("intrinsics --images " + d + " --board 9x6 --square-mm 25 --out " + d + "/x.yaml", d + "/log"), 0);
  EXPECT_NE(slurp(d + "/log").find("no jpg/png/tif/bmp images"), std::string::npos) << slurp(d + "/log");
  EXPECT_NE(run("intrinsics --images " + d + " --board 9by6 --square-mm 25 --out " + d + "/x.yaml", d + "/log"), 0);
  EXPECT_NE(slurp(d + "/log").find("COLSxROWS"), std::string::npos) << slurp(d + "/log");
  // A NaN in the observations: the file, line and column named.
  std::ofstream(d + "/obs.csv") << "camera,target_x_m,target_y_m,target_z_m,camera_x_m,camera_y_m,camera_z_m,"
                                   "heading_deg,pitch_deg,roll_deg,declination_deg,u_px,v_px\n"
                                   "pan,1,2,3,4,5,6,7,8,9,10,nan,12\n";
  const std::string pan = std::string(DSAA_DEPLOY_DIR) + "/config/camera_pan.yaml";
  EXPECT_NE(run("boresight --observations " + d + "/obs.csv --camera " + pan + " --out " + d + "/a.yaml", d + "/log"), 0);
  EXPECT_NE(slurp(d + "/log").find("obs.csv:2: column 'u_px'"), std::string::npos) << slurp(d + "/log");
  // Target images without a target or with two: skipped naming the file; none left is an error.
  cv::Mat blank(960, 1280, CV_8UC1, cv::Scalar(110));
  cv::imwrite(d + "/blank.png", blank);
  cv::circle(blank, {300, 300}, 15, cv::Scalar(220), cv::FILLED);
  cv::circle(blank, {900, 600}, 15, cv::Scalar(220), cv::FILLED);
  cv::imwrite(d + "/two.png", blank);
  std::ofstream(d + "/survey.csv") << "camera,target_x_m,target_y_m,target_z_m,camera_x_m,camera_y_m,camera_z_m,"
                                      "heading_deg,pitch_deg,roll_deg,declination_deg,image\n"
                                      "pan,1,2,3,4,5,6,7,8,9,10,blank.png\n"
                                      "pan,1,2,3,4,5,6,7,8,9,10,two.png\n";
  EXPECT_NE(run("measure-targets --observations " + d + "/survey.csv --out " + d + "/o.csv", d + "/log"), 0);
  const std::string mlog = slurp(d + "/log");
  EXPECT_NE(mlog.find("blank.png: no target"), std::string::npos) << mlog;
  EXPECT_NE(mlog.find("two.png: 2 targets in one image"), std::string::npos) << mlog;
  EXPECT_NE(mlog.find("no target measured in any image"), std::string::npos) << mlog;
  // An unmeasured survey given to boresight: the reason says what to run.
  EXPECT_NE(run("boresight --observations " + d + "/survey.csv --camera " + pan + " --out " + d + "/a.yaml", d + "/log"), 0);
  EXPECT_NE(slurp(d + "/log").find("run dsaa-calibrate measure-targets first"), std::string::npos) << slurp(d + "/log");
  EXPECT_NE(run("frobnicate", d + "/log"), 0);
  EXPECT_NE(slurp(d + "/log").find("unknown command"), std::string::npos);
}

TEST(CalibrateTool, PredictPrintsTable37) {
  const std::string out = testing::TempDir() + "/predict.csv";
  ASSERT_EQ(std::system((std::string(DSAA_BIN_DIR) + "/dsaa-calibrate predict --fov-deg 24x18 --ifov-deg 0.074 "
                                                      "--targets 12 --distance-m 2,4 > " + out + " 2>/dev/null")
                            .c_str()),
            0);
  std::ifstream in(out);
  std::string header, row2, row4;
  std::getline(in, header);
  std::getline(in, row2);
  std::getline(in, row4);
  EXPECT_EQ(header.rfind("distance_m,fov_width_m,fov_height_m,ifov_length_m,", 0), 0u) << header;
  EXPECT_EQ(row2.rfind("2,0.8502,0.6335,0.00258,", 0), 0u) << row2;
  EXPECT_EQ(row4.rfind("4,1.7,1.267,0.00517,", 0), 0u) << row4;
}
