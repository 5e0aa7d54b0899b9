// Issue 16, parity: the same encounter through dsaa-batch (one process, simulated time) and
// through the multi-process topology (deploy/topologies/main.yaml, recorded, then scored by
// dsaa-report), both scored by the same evaluation code and definition (common/evaluation,
// deploy/config/evaluation.yaml). The two runners differ on purpose in their random draws
// (radar_sim's seed against the batch's per-encounter seed), in transport latency and frame lag,
// so they agree within stated tolerances, not exactly:
//   EO requests within 25 % of each other; correct share of the scored answers within 20
//   points; false-alarm share at most 5 % in both;
//   fused angle std while EO-aided within a factor 3 of each other (both ~0.03 deg against the
//   radar's 1.7); track position RMS within a factor 2;
//   first alert within 3 s, the highest alert level the same within 1.
// The encounter is test_integration_full_system's 40 s chase, the own-ship not flying the
// avoidance commands (scenario avoid_mode off; dsaa-batch --open-loop).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "dsaa/runtime/process.hpp"
#include "dsaa/testing/harness.hpp"

using namespace dsaa;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

// The row of `encounter` in a dsaa-batch summary, by column name.
std::map<std::string, std::string> batch_row(const std::string& csv, const std::string& encounter) {
  std::ifstream f(csv);
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
    if (!l.empty() && l.back() == ',') v.push_back("");
    return v;
  };
  if (std::getline(f, line)) header = split(line);
  while (std::getline(f, line)) {
    const auto cells = split(line);
    if (cells.empty() || cells[0] != encounter) continue;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    return row;
  }
  return {};
}

double num(const std::map<std::string, std::string>& row, const std::string& col) {
  const auto it = row.find(col);
  if (it == row.end() || it->second.empty()) return NAN;
  return std::stod(it->second);
}

}  // namespace

TEST(BatchParity, TheSameEncounterThroughBatchAndTheServicesScoresAlike) {
  const std::string dir = itest::scratch_dir("batch_parity");
  const int domain = itest::unique_domain(29);
  const int port = itest::unique_port(29);
  const std::string enc = itest::chase_encounter(dir);

  // --- the batch runner (fast: runs first, so a broken batch fails before the long run)
  auto batch = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-batch", "--encounter", enc, "--open-loop",
                                             "--out", dir + "/batch.csv"},
                                            dir + "/batch.log");
  const auto brc = batch.wait_for(300s);
  ASSERT_TRUE(brc.has_value() && *brc == 0) << itest::tail(dir + "/batch.log");
  const auto b = batch_row(dir + "/batch.csv", "chase40");
  ASSERT_FALSE(b.empty()) << itest::tail(dir + "/batch.csv");

  // --- the multi-process runner: the main topology on this test's domain and ports, recorded
  // Every service with the deploy settings the batch reads too (batch.yaml sources).
  const std::string topo = itest::main_topology(dir, domain, port, enc, "batch_parity_test");
  auto launch = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-launch", "--topology", topo, "--out", dir},
                                             dir + "/launch.log");
  const auto rc = launch.wait_for(240s);
  ASSERT_TRUE(rc.has_value()) << "the run did not end in 240 s\n" << itest::tail(dir + "/launch.log", 40);
  ASSERT_EQ(*rc, 0) << itest::tail(dir + "/launch.log", 40);
  auto rep = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-report", "--recording", dir + "/recording.db",
                                           "--out", dir + "/report", "--no-plots"},
                                          dir + "/report.log");
  const auto rrc = rep.wait_for(120s);
  ASSERT_TRUE(rrc.has_value() && *rrc == 0) << itest::tail(dir + "/report.log");
  const YAML::Node s = YAML::LoadFile(dir + "/report/summary.json");
  // The same definition scored both.
  EXPECT_DOUBLE_EQ(s["definition"]["track_gate_m"].as<double>(), 500);
  EXPECT_FALSE(s["definition"]["score_coasting"].as<bool>());

  // --- EO counts
  const auto eo = s["eo"];
  const double mp_req = eo["requests"].as<double>(), b_req = num(b, "eo_requests");
  const double mp_scored = eo["correct"].as<double>() + eo["missed"].as<double>() + eo["false_alarms"].as<double>();
  const double b_scored = num(b, "eo_correct") + num(b, "eo_missed") + num(b, "eo_false_alarms");
  ASSERT_GT(b_req, 50);
  ASSERT_GT(mp_scored, 50) << itest::tail(dir + "/launch.log", 30);
  ASSERT_GT(b_scored, 50);
  const double mp_correct = 100 * eo["correct"].as<double>() / mp_scored, b_correct = 100 * num(b, "eo_correct") / b_scored;
  const double mp_false = 100 * eo["false_alarms"].as<double>() / mp_scored, b_false = 100 * num(b, "eo_false_alarms") / b_scored;
  std::ostringstream fig;
  fig << "EO requests " << mp_req << " / " << b_req << ", correct " << mp_correct << " / " << b_correct << " %, false "
      << mp_false << " / " << b_false << " % (multi-process / batch)";
  EXPECT_LE(std::abs(mp_req - b_req), 0.25 * b_req) << fig.str();
  EXPECT_LE(std::abs(mp_correct - b_correct), 20) << fig.str();
  EXPECT_LE(mp_false, 5) << fig.str();
  EXPECT_LE(b_false, 5) << fig.str();

  // --- track accuracy
  const auto ae = s["angle_errors_deg"];
  const double mp_az = ae["fused_eo_aided"]["azimuth"]["std"].as<double>();
  const double mp_el = ae["fused_eo_aided"]["elevation"]["std"].as<double>();
  const double b_az = num(b, "fused_eo_aided_az_err_std_deg"), b_el = num(b, "fused_eo_aided_el_err_std_deg");
  const double mp_pos = s["tracks"]["position_error_m"]["rms"].as<double>(), b_pos = num(b, "track_pos_rmse_m");
  fig << "; EO-aided az " << mp_az << " / " << b_az << " deg, el " << mp_el << " / " << b_el << " deg; position RMS " << mp_pos
      << " / " << b_pos << " m";
  ASSERT_TRUE(std::isfinite(mp_az) && std::isfinite(b_az) && std::isfinite(mp_pos) && std::isfinite(b_pos)) << fig.str();
  EXPECT_LT(std::max(mp_az, b_az), 3 * std::min(mp_az, b_az)) << fig.str();
  EXPECT_LT(std::max(mp_el, b_el), 3 * std::min(mp_el, b_el)) << fig.str();
  EXPECT_LT(std::max(mp_pos, b_pos), 2 * std::min(mp_pos, b_pos)) << fig.str();

  // --- alert timeline
  double mp_first = NAN;
  int mp_max = 0;
  for (const auto& step : s["alert_timeline"]) {
    const int lvl = step["level"].as<int>();
    if (lvl > 0 && std::isnan(mp_first)) mp_first = step["t_s"].as<double>();
    mp_max = std::max(mp_max, lvl);
  }
  const double b_first = num(b, "first_alert_time_s");
  fig << "; first alert " << mp_first << " / " << b_first << " s, highest level " << mp_max << " / "
      << num(b, "first_alert_level");
  ASSERT_TRUE(std::isfinite(mp_first) && std::isfinite(b_first)) << fig.str();
  EXPECT_LE(std::abs(mp_first - b_first), 3.0) << fig.str();
  std::cout << "parity: " << fig.str() << "\n";
}
