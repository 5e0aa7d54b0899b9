// A simulated calibration end to end through dsaa-calibrate (thesis 3.2): `simulate` draws
// chessboard views through the panchromatic camera's lens model and surveys targets through a
// known alignment; `intrinsics` and `boresight` must recover both within their own predicted
// standard errors, and the recovered block must load through the camera config loader.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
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

}  // namespace

TEST(CalibrateTool, SimulatedSessionRecovered) {
  const fs::path dir = fs::path(testing::TempDir()) / "calibrate_sim";
  fs::remove_all(dir);
  const std::string pan = std::string(DSAA_DEPLOY_DIR) + "/config/camera_pan.yaml";
  const std::string d = dir.string();
  ASSERT_EQ(run("simulate --camera " + pan + " --out " + d + " --views 12 --targets 20 --distance-m 4 --seed 5",
                d + ".simulate.log"),
            0)
      << slurp(d + ".simulate.log");
  ASSERT_EQ(run("intrinsics --images " + d + " --board 9x6 --square-mm 25 --out " + d + "/intrinsics.yaml",
                d + ".intrinsics.log"),
            0)
      << slurp(d + ".intrinsics.log");
  ASSERT_EQ(run("boresight --observations " + d + "/observations.csv --camera " + d +
                    "/intrinsics.yaml --camera-id pan --out " + d + "/alignment.yaml",
                d + ".boresight.log"),
            0)
      << slurp(d + ".boresight.log");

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
