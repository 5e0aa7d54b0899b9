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

// DAIDALUS's own files, as a new user would run them: each loads, its unused DAIDALUS keys are
// listed once on stderr; a key nobody knows fails with file:line.
TEST(DsaaDaa, RunsDaidalusConfFilesUnchanged) {
  const std::string out = ::testing::TempDir() + "/daidalus_alerts.csv";
  const std::string err = ::testing::TempDir() + "/daidalus_alerts.err";
  for (const char* f : {"DO_365B_no_SUM.conf", "DO_365B_SUM.conf", "CD3D.conf", "TCAS3D.conf",
                        "Buffered_DWC_SC_228_nom_a.conf"}) {
    const std::string conf = std::string(DSAA_SHARED_DATA) + "/daidalus/" + f;
    ASSERT_EQ(run("--conf " + conf + " --out " + out + " " + kNrc, err), 0) << f << ": " << slurp(err);
    const std::string e = slurp(err);
    const std::string note = "DAIDALUS keys accepted but not used by DSAA:";
    ASSERT_NE(e.find(note), std::string::npos) << e;
    EXPECT_EQ(e.find(note, e.find(note) + 1), std::string::npos) << "listed once";
    EXPECT_NE(e.find(" turn_rate"), std::string::npos);
  }
  const std::string bad = ::testing::TempDir() + "/unknown_key.conf";
  std::ofstream(bad) << slurp(std::string(DSAA_SHARED_DATA) + "/daidalus/CD3D.conf") << "lookahed_time = 3 [s]\n";
  EXPECT_EQ(run("--conf " + bad + " --out " + out + " " + kNrc, err), 1);
  EXPECT_NE(slurp(err).find(bad + ":"), std::string::npos);
  EXPECT_NE(slurp(err).find("unknown key 'lookahed_time'"), std::string::npos) << slurp(err);
}

// --builtin: the head-on of common/sim (4800 m, closing 80 m/s): corrective at the first step
// (DMOD entry in 51.6 s <= 55 s, M of N prefilled), warning from 26.8 s (docs/avoidance.md).
TEST(DsaaDaa, BuiltinEncounter) {
  const std::string out = ::testing::TempDir() + "/builtin_head_on.csv";
  const std::string err = ::testing::TempDir() + "/builtin_head_on.err";
  ASSERT_EQ(run("--conf " + kConf + " --out " + out + " --builtin head_on", err), 0) << slurp(err);
  EXPECT_NE(slurp(err).find("first alert L1 0.0 L2 0.0 L3 26.8 s"), std::string::npos) << slurp(err);
  EXPECT_EQ(run("--conf " + kConf + " --out " + out + " --builtin nope", err), 1);
  EXPECT_NE(slurp(err).find("unknown built-in encounter 'nope'"), std::string::npos);
  EXPECT_EQ(run("--conf " + kConf + " --out " + out + " --builtin head_on " + kNrc, err), 2);
}
