// dsaa-batch as a program: header verbatim, one row per encounter plus ALL, the same CSV for
// the same seed whatever --jobs (wall-time column excepted), bad arguments refused.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {
const std::string kBin = std::string(DSAA_BIN_DIR) + "/dsaa-batch";

int run(const std::string& args) {
  const int rc = std::system((kBin + " " + args + " 2>/dev/null").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> v;
  for (std::string l; std::getline(f, l) && v.size() < 1000;) v.push_back(l);
  return v;
}

/// Field k (0-based) of a CSV row.
std::string field(const std::string& row, int k) {
  std::stringstream s(row);
  std::string x;
  for (int i = 0; std::getline(s, x, ','); ++i)
    if (i == k) return x;
  return std::string();
}

/// The line without its 12th field (eo_latency_p99_ms, a wall time).
std::string without_latency(const std::string& l) {
  std::stringstream s(l);
  std::string out, x;
  for (int i = 0; std::getline(s, x, ','); ++i)
    if (i != 11) out += x + ",";
  return out;
}
}  // namespace

TEST(BatchCli, RowsHeaderAndReproducibility) {
  const std::string a = ::testing::TempDir() + "/batch_a.csv", b = ::testing::TempDir() + "/batch_b.csv";
  ASSERT_EQ(run("--builtin crossing,head_on --seed 5 --jobs 1 --out " + a), 0);
  ASSERT_EQ(run("--builtin crossing,head_on --seed 5 --jobs 2 --out " + b), 0);
  const auto la = lines(a), lb = lines(b);
  ASSERT_EQ(la.size(), 4u);  // header, 2 encounters, ALL
  EXPECT_EQ(la[0],
            "encounter,duration_s,eo_requests,eo_correct,eo_missed,eo_false_alarms,first_eo_detection_range_m,"
            "radar_az_err_std_deg,radar_el_err_std_deg,fused_az_err_std_deg,fused_el_err_std_deg,eo_latency_p99_ms,"
            "min_true_sep_m,first_alert_time_s,first_alert_level,nmac,"
            "fused_eo_aided_az_err_std_deg,fused_eo_aided_el_err_std_deg,track_pos_rmse_m,track_vel_rmse_mps,track_nees_mean,"
            "eo_truth_in_view,eo_region_has_truth_pct,eo_horizon_clutter_on_truth_pct,eo_scored_3km,eo_correct_3km_pct,"
            "eo_false_3km_pct,eo_multi_frame,eo_aided_pairs,eo_aided_pos_rmse_m,eo_aided_vel_rmse_mps,"
            "radar_only_paired_pos_rmse_m,radar_only_paired_vel_rmse_mps,eo_aided_nees_mean,alert_dropouts");
  EXPECT_EQ(la[1].rfind("crossing,80.00,", 0), 0u) << la[1];
  EXPECT_EQ(la[2].rfind("head_on,70.00,", 0), 0u) << la[2];
  EXPECT_EQ(la[3].rfind("ALL,150.00,", 0), 0u) << la[3];
  ASSERT_EQ(lb.size(), 4u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(without_latency(la[i]), without_latency(lb[i])) << "line " << i;
}

// --open-loop --no-eo: the radar-only run of the same plots. Open loop the own-ship flies its
// script whatever the tracks say, so the radar columns equal those of the run with EO; no EO
// request is made.
TEST(BatchCli, NoEoIsTheRadarOnlyRunOfTheSamePlots) {
  const std::string a = ::testing::TempDir() + "/batch_eo.csv", b = ::testing::TempDir() + "/batch_noeo.csv";
  ASSERT_EQ(run("--builtin head_on --seed 3 --open-loop --out " + a), 0);
  ASSERT_EQ(run("--builtin head_on --seed 3 --open-loop --no-eo --out " + b), 0);
  const auto la = lines(a), lb = lines(b);
  ASSERT_EQ(la.size(), 3u);
  ASSERT_EQ(lb.size(), 3u);
  EXPECT_NE(field(la[1], 2), "0");  // EO requests with EO
  EXPECT_EQ(field(lb[1], 2), "0");  // none without
  EXPECT_EQ(field(la[1], 7), field(lb[1], 7));  // the same radar plots: az error
  EXPECT_EQ(field(la[1], 8), field(lb[1], 8));  // el error
  EXPECT_EQ(field(la[1], 12), field(lb[1], 12));  // open loop: the same truth separation
}

// --tracker reference: the textbook tracker of docs/fusion.md on the same plots, radar only (no
// EO request even without --no-eo). --encounters and --builtin together: the folder's
// encounters, then the built-in ones.
TEST(BatchCli, ReferenceTrackerAndMixedEncounterSources) {
  const std::string dir = ::testing::TempDir() + "/batch_mixed";
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir + " && ln -s " + std::string(DSAA_SHARED_DATA) +
                         "/encounters/nrc/NRC_Intercept1.daa " + dir + "/").c_str()),
            0);
  const std::string a = ::testing::TempDir() + "/batch_dsaa.csv", b = ::testing::TempDir() + "/batch_ref.csv";
  ASSERT_EQ(run("--encounters " + dir + " --builtin head_on --open-loop --no-eo --out " + a), 0);
  ASSERT_EQ(run("--encounters " + dir + " --builtin head_on --open-loop --tracker reference --out " + b), 0);
  const auto la = lines(a), lb = lines(b);
  ASSERT_EQ(la.size(), 4u);  // header, NRC_Intercept1, head_on, ALL
  ASSERT_EQ(lb.size(), 4u);
  EXPECT_EQ(la[1].rfind("NRC_Intercept1,", 0), 0u) << la[1];
  EXPECT_EQ(la[2].rfind("head_on,", 0), 0u) << la[2];
  for (std::size_t i = 1; i < 4; ++i) {
    EXPECT_EQ(field(lb[i], 2), "0") << lb[i];              // no EO request
    EXPECT_EQ(field(la[i], 7), field(lb[i], 7)) << lb[i];  // the same plots
    EXPECT_FALSE(field(lb[i], 18).empty()) << lb[i];       // firm-track position error
    EXPECT_NE(field(la[i], 18), field(lb[i], 18)) << lb[i];  // from another tracker
  }
}

TEST(BatchCli, BadArgumentsAreRefused) {
  const std::string o = ::testing::TempDir() + "/batch_bad.csv";
  EXPECT_EQ(run("--jobs 0 --out " + o), 2);
  EXPECT_EQ(run("--seed -1 --out " + o), 2);
  EXPECT_EQ(run("--encounters /nonexistent/folder --out " + o), 2);
  EXPECT_EQ(run("--builtin chasing"), 2);  // no --out
  EXPECT_EQ(run("--builtin no_such_encounter --out " + o), 1);
  EXPECT_EQ(run("--config /nonexistent/batch.yaml --out " + o), 1);
  EXPECT_EQ(run("--tracker kalman --out " + o), 2);
  EXPECT_EQ(run("--tracker --out " + o), 2);
}

TEST(BatchCli, EveryBadFileIsReportedAndTheGoodOnesRun) {
  // Two corrupt .daa files beside a good one: both named on stderr, the good encounter run and
  // written (its row and ALL), exit code 1.
  const std::string dir = ::testing::TempDir() + "/batch_badfiles";
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir + " && ln -s " + std::string(DSAA_SHARED_DATA) +
                         "/encounters/nrc/NRC_Intercept1.daa " + dir + "/").c_str()),
            0);
  std::ofstream(dir + "/A_garbage.daa") << "this is not a daa file\n";
  std::ofstream(dir + "/Z_truncated.daa") << "NAME, lat, lon, alt, vx, vy, vz, time\nunitless, [deg], [deg], [ft], [m/s], [m/s], [m/s], [s]\nX, 45.0, -75.0\n";
  const std::string o = ::testing::TempDir() + "/batch_badfiles.csv", err = ::testing::TempDir() + "/batch_badfiles.err";
  const int rc = std::system((kBin + " --encounters " + dir + " --open-loop --no-eo --out " + o + " 2>" + err).c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  const auto l = lines(o);
  ASSERT_EQ(l.size(), 3u);  // header, NRC_Intercept1, ALL
  EXPECT_EQ(l[1].rfind("NRC_Intercept1,", 0), 0u) << l[1];
  std::stringstream text;
  text << std::ifstream(err).rdbuf();
  EXPECT_NE(text.str().find("A_garbage.daa"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("Z_truncated.daa"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("2 problem(s)"), std::string::npos) << text.str();
}
