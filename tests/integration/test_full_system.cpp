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
  const std::string enc = dir + "/chase40.yaml";
  std::ofstream(enc) << "encounter:\n"
                        "  name: chase40\n  duration_s: 40\n"
                        "  origin: {lat_deg: 41.03, lon_deg: 13.94, alt_m: 0}\n  ground_alt_m: 0\n"
                        "  sun: {azimuth_deg: 200, elevation_deg: 40}\n"
                        "  ownship:\n    name: FLARE\n    type: vla\n"
                        "    initial: {north_m: 0, east_m: 0, alt_m: 1000, speed_mps: 40, heading_deg: 90, climb_rate_mps: 0}\n"
                        "  intruders:\n    - name: VLA\n      type: vla\n"
                        "      initial: {north_m: 15, east_m: 350, alt_m: 1015, speed_mps: 43, heading_deg: 90}\n";
  std::map<std::string, std::string> cfg;
  cfg["scenario"] = itest::patched_config("scenario", dir, {{"scenario.encounter", enc}, {"scenario.avoid_mode", "off"},
                                                            {"scenario.start_delay_s", "4.0"}});
  cfg["radar_sim"] = itest::patched_config("radar_sim", dir, {{"radar_sim.listen_port", std::to_string(port)}});
  cfg["radar"] = itest::patched_config("radar", dir, {{"radar.port", std::to_string(port)}});
  cfg["gcs_gateway"] = itest::patched_config("gcs_gateway", dir, {{"gcs_gateway.link.bind_port", std::to_string(port + 1)},
                                                                  {"gcs_gateway.link.gcs_port", std::to_string(port + 2)},
                                                                  {"gcs_gateway.web.port", std::to_string(port + 3)},
                                                                  // no GCS here: the unsigned link, asked for explicitly
                                                                  {"gcs_gateway.link.signing_passphrase_file", "\"\""},
                                                                  {"gcs_gateway.link.require_signing", "false"}});
  cfg["recorder"] = itest::patched_config("recorder", dir, {{"recorder.path", dir + "/recording.db"}});
  cfg["avoidance"] = itest::patched_config(
      "avoidance", dir, {{"avoidance.alerting_config", std::string(DSAA_DEPLOY_DIR) + "/config/daidalus/DO_365B_no_SUM.conf"}});
  for (const char* n : {"navigation", "fusion", "eo_detection", "camera_pan", "camera_color", "camera_ir_left",
                        "camera_ir_right", "scene_projector"})
    cfg[n] = itest::patched_config(n, dir);
  // The main topology itself (deploy/topologies/main.yaml: services, order, priorities), each
  // service pointed at its patched config (the scene projector finds the cameras' configs next
  // to its own) and the whole run on this test's DDS domain.
  const std::string topo = dir + "/topology.yaml";
  {
    YAML::Node root = YAML::LoadFile(std::string(DSAA_DEPLOY_DIR) + "/topologies/main.yaml");
    YAML::Node t = root["topology"];
    t["name"] = "full_system_test";
    t["domain_id"] = domain;
    for (auto svc : t["services"]) {
      const std::string c = fs::path(svc["config"].as<std::string>()).stem().string();
      ASSERT_TRUE(cfg.count(c)) << "main.yaml names a config this test does not patch: " << c;
      svc["config"] = cfg[c];
      // The main job's `--set` overrides (its flight-test encounter, avoidance advisory) give
      // way to this test's patched configs (its own chase encounter, the own-ship not obeying).
      svc.remove("args");
    }
    std::ofstream(topo) << root;
  }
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
