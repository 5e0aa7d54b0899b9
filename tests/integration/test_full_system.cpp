// Issue 8, "Done when": a short encounter through the full multi-process system (the main
// topology: scenario, navigation, radar_sim, radar, scene projector, four camera services,
// eo_detection, fusion, avoidance, gcs_gateway and the recorder, started by dsaa-launch), then
// dsaa-report on its recording: the report is produced, the EO chain answers, and the fused
// angles beat radar-only by the expected factor.
//
// The encounter is a 40 s chase (a VLA 350 m ahead, 15 m higher, slowly pulling away) with the
// own-ship not flying the avoidance commands (avoid_mode off), so the intruder stays in the
// cameras' field of view: EO at 5 Hz with ~0.04 deg noise against radar plots of 1.7 deg.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "dsaa/runtime/process.hpp"
#include "dsaa/testing/harness.hpp"

using namespace dsaa;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

TEST(FullSystem, ChaseThroughEveryServiceFusedBeatsRadar) {
  const std::string dir = itest::scratch_dir("full_system");
  const int domain = itest::unique_domain(23);
  const int port = itest::unique_port(23);
  const std::string enc = itest::chase_encounter(dir);
  // The main topology itself, every service on this test's domain, ports and patched config.
  const std::string topo = itest::main_topology(
      dir, domain, port, enc, "full_system_test",
      {{"avoidance", {{"avoidance.alerting_config", std::string(DSAA_DEPLOY_DIR) + "/config/daidalus/DO_365B_no_SUM.conf"}}}});
  auto launch = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-launch", "--topology", topo, "--out", dir},
                                             dir + "/launch.log");
  const auto rc = launch.wait_for(180s);
  ASSERT_TRUE(rc.has_value()) << "the run did not end in 180 s\n" << itest::tail(dir + "/launch.log", 40);
  ASSERT_EQ(*rc, 0) << itest::tail(dir + "/launch.log", 40);

  auto rep = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-report", "--recording", dir + "/recording.db",
                                           "--out", dir + "/report"},
                                          dir + "/report.log");
  const auto rrc = rep.wait_for(120s);
  ASSERT_TRUE(rrc.has_value() && *rrc == 0) << itest::tail(dir + "/report.log");
  ASSERT_TRUE(fs::exists(dir + "/report/index.html"));
  for (const char* png : {"azimuth.png", "elevation.png", "range.png", "latency_hist.png"})
    EXPECT_TRUE(fs::exists(dir + "/report/" + png)) << png;

  const YAML::Node s = YAML::LoadFile(dir + "/report/summary.json");
  const auto eo = s["eo"];
  // Requests at 5 Hz on the firm track for most of the 40 s, every one answered.
  EXPECT_GT(eo["requests"].as<double>(), 100) << itest::tail(dir + "/launch.log", 30);
  EXPECT_EQ(eo["unanswered"].as<double>(), 0);
  // Batch gets 583 of 585 on the same geometry; runs here give 184 of 184.
  EXPECT_GT(eo["correct_pct"].as<double>(), 60) << "missed " << eo["missed"].as<double>() << " false "
                                                 << eo["false_alarms"].as<double>();
  EXPECT_LT(eo["false_alarm_pct"].as<double>(), 10);
  const auto ae = s["angle_errors_deg"];
  ASSERT_GE(ae["radar"]["azimuth"]["n"].as<int>(), 20);
  // The fused accuracy once the cameras contribute: firm-track samples with an EO update in
  // the last second (before the first EO fix the track is radar-only, as it should be).
  ASSERT_GE(ae["fused_eo_aided"]["azimuth"]["n"].as<int>(), 150);
  EXPECT_GT(ae["fused"]["azimuth"]["n"].as<int>(), ae["fused_eo_aided"]["azimuth"]["n"].as<int>());
  const double radar_az = ae["radar"]["azimuth"]["std"].as<double>(), radar_el = ae["radar"]["elevation"]["std"].as<double>();
  const double fused_az = ae["fused_eo_aided"]["azimuth"]["rms"].as<double>();
  const double fused_el = ae["fused_eo_aided"]["elevation"]["rms"].as<double>();
  // Radar 1.7 deg (radar_sim.yaml); EO-aided tracks an order of magnitude better (thesis 6.2),
  // at least 5x (issue 5).
  EXPECT_GT(radar_az, 1.0);
  EXPECT_GT(radar_el, 1.0);
  EXPECT_LT(fused_az * 5, radar_az) << "fused " << fused_az << " radar " << radar_az;
  EXPECT_LT(fused_el * 5, radar_el) << "fused " << fused_el << " radar " << radar_el;
}
