// The dsaa-daa executable: CSV header and one row per time step on an NRC file, the
// closed-loop mode, and one-line errors with non-zero exit codes on bad input.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace {

const std::string kTool = std::string(DSAA_BIN_DIR) + "/dsaa-daa";
const std::string kConf = std::string(DSAA_DEPLOY_DIR) + "/config/daidalus/DO_365B_no_SUM.conf";
const std::string kNrc = std::string(DSAA_SHARED_DATA) + "/encounters/nrc/NRC_Intercept3.daa";

int run(const std::string& args, const std::string& err_file) {
  const int st = std::system((kTool + " " + args + " 2>" + err_file).c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(DsaaDaa, AlertsCsvOverNrcFile) {
  const std::string out = ::testing::TempDir() + "/nrc3_alerts.csv";
  const std::string err = ::testing::TempDir() + "/nrc3_alerts.err";
  ASSERT_EQ(run("--conf " + kConf + " --out " + out + " " + kNrc, err), 0) << slurp(err);
  std::ifstream in(out);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line,
            "time_s,ownship,intruder,alerter,alert_level,time_to_violation_s,hsep_m,vsep_m,"
            "hclosure_mps,vclosure_mps,hmd_m,vmd_m,tcpa_s,dcpa_m,taumod_s");
  int rows = 0, warnings = 0;
  for (int i = 0; i < 100000 && std::getline(in, line); ++i) {
    ++rows;
    if (line.find(",DWC_Non_Coop,3,") != std::string::npos) ++warnings;
  }
  // NRC_Intercept3.daa has 2 aircraft at each of its time steps: (lines - 2) / 2 rows.
  std::ifstream daa(kNrc);
  int daa_lines = 0;
  for (int i = 0; i < 100000 && std::getline(daa, line); ++i) ++daa_lines;
  EXPECT_EQ(rows, (daa_lines - 2) / 2);
  EXPECT_GT(warnings, 0);
  EXPECT_NE(slurp(err).find("NMAC"), std::string::npos);
}

TEST(DsaaDaa, ClosedLoopMode) {
  const std::string out = ::testing::TempDir() + "/nrc3_trace.csv";
  const std::string err = ::testing::TempDir() + "/nrc3_trace.err";
  ASSERT_EQ(run("--conf " + kConf + " --closed-loop --avoid-config " + std::string(DSAA_DEPLOY_DIR) +
                    "/config/avoidance.yaml --out " + out + " " + kNrc,
                err),
            0)
      << slurp(err);
  const std::string e = slurp(err);
  EXPECT_NE(e.find("without avoidance"), std::string::npos);
  EXPECT_NE(e.find("with avoidance"), std::string::npos);
  EXPECT_EQ(slurp(out).rfind("time_s,own_n_m,own_e_m,own_d_m,intr1_n_m", 0), 0u);
}

TEST(DsaaDaa, BadInputGivesOneLineErrors) {
  const std::string err = ::testing::TempDir() + "/bad.err";
  EXPECT_EQ(run("--out /tmp/x.csv " + kNrc, err), 2);
  EXPECT_NE(slurp(err).find("--conf is required"), std::string::npos);
  EXPECT_EQ(run("--conf " + kConf + " --out /tmp/x.csv /nonexistent.daa", err), 1);
  EXPECT_NE(slurp(err).find("/nonexistent.daa: cannot open"), std::string::npos);
  EXPECT_EQ(run("--conf " + kConf + " --alerter Nope --out /tmp/x.csv " + kNrc, err), 1);
  EXPECT_NE(slurp(err).find("unknown alerter 'Nope'"), std::string::npos);
  const std::string bad = ::testing::TempDir() + "/bad.daa";
  std::ofstream(bad) << "NAME sx sy sz vx vy vz time\nA 0 0 0 1 0 0\n";
  EXPECT_EQ(run("--conf " + kConf + " --out /tmp/x.csv " + bad, err), 1);
  EXPECT_NE(slurp(err).find(bad + ":2: expected 8 fields, got 7"), std::string::npos);
}
