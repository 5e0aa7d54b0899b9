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
            "min_true_sep_m,first_alert_time_s,first_alert_level,nmac");
  EXPECT_EQ(la[1].rfind("crossing,80.00,", 0), 0u) << la[1];
  EXPECT_EQ(la[2].rfind("head_on,70.00,", 0), 0u) << la[2];
  EXPECT_EQ(la[3].rfind("ALL,150.00,", 0), 0u) << la[3];
  ASSERT_EQ(lb.size(), 4u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(without_latency(la[i]), without_latency(lb[i])) << "line " << i;
}

TEST(BatchCli, BadArgumentsAreRefused) {
  const std::string o = ::testing::TempDir() + "/batch_bad.csv";
  EXPECT_EQ(run("--jobs 0 --out " + o), 2);
  EXPECT_EQ(run("--seed -1 --out " + o), 2);
  EXPECT_EQ(run("--encounters /nonexistent/folder --out " + o), 2);
  EXPECT_EQ(run("--builtin chasing"), 2);  // no --out
  EXPECT_EQ(run("--builtin no_such_encounter --out " + o), 1);
  EXPECT_EQ(run("--config /nonexistent/batch.yaml --out " + o), 1);
}
