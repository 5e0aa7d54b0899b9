// dsaa-eo-eval end to end on the shared clips (every 30th frame): the CSV header verbatim, one
// row per technique and clip plus the airplane totals (ALL all/visible/thermal, ALL_ODD, ALL_EVEN),
// the totals summing the airplane clips, the region columns following the config's region mode.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {
std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream is(s);
  for (std::string f; std::getline(is, f, ',');) out.push_back(f);
  return out;
}
}  // namespace

namespace {
using Rows = std::map<std::string, std::map<std::string, std::vector<std::string>>>;  // technique -> clip/modality -> fields

Rows run(const std::string& extra, const std::string& name) {
  const std::string out = testing::TempDir() + "/" + name + ".csv";
  const std::string cmd = std::string(DSAA_BIN_DIR) + "/dsaa-eo-eval --data " + DSAA_SHARED_DATA +
                          "/real_aircraft --cue-sigma-px 15 --seed 3 --frame-step 30 --out " + out + " " + extra +
                          " 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "technique,clip,modality,target_cues,correct,missed,false_alarms,empty_cues,empty_false_alarms,"
            "mean_err_px,std_err_px,mean_time_us,cue_sigma_px,region_mode,mean_region_area_px,"
            "mean_empty_region_area_px");
  Rows rows;
  for (std::string line; std::getline(in, line);) {
    const auto f = split(line);
    EXPECT_EQ(f.size(), 16u) << line;
    if (f.size() == 16u) rows[f[0]][f[1] + "/" + f[2]] = f;
  }
  return rows;
}
int num(const std::vector<std::string>& f, int i) { return std::stoi(f[i]); }
}  // namespace

TEST(EoEval, RunsOnSharedClips) {
  const Rows rows = run("--technique all", "eo_eval_all");
  ASSERT_EQ(rows.size(), 5u);
  for (const auto& [tech, clips] : rows) {
    EXPECT_EQ(clips.size(), 30u) << tech;  // 25 clips + 5 totals
    int cues[3] = {0, 0, 0}, odd = 0, even = 0;  // all, visible, thermal
    for (const auto& [key, f] : clips) {
      EXPECT_EQ(num(f, 3), num(f, 4) + num(f, 5) + num(f, 6)) << tech << " " << key;
      EXPECT_EQ(f[12], "15");
      EXPECT_EQ(f[13], "covariance");  // the deployed config sizes the region from the sigma
      if (num(f, 3) > 0) { EXPECT_GT(std::stod(f[14]), 0) << key; }
      if (num(f, 7) > 0) { EXPECT_GT(std::stod(f[15]), 0) << key; }
      if (f[1].rfind("ALL", 0) == 0 || f[1].find("_AIRPLANE_") == std::string::npos) continue;
      cues[0] += num(f, 3);
      cues[f[2] == "thermal" ? 2 : 1] += num(f, 3);
    }
    EXPECT_EQ(num(clips.at("ALL/all"), 3), cues[0]) << tech;
    EXPECT_EQ(num(clips.at("ALL/visible"), 3), cues[1]) << tech;
    EXPECT_EQ(num(clips.at("ALL/thermal"), 3), cues[2]) << tech;
    odd = num(clips.at("ALL_ODD/all"), 3);
    even = num(clips.at("ALL_EVEN/all"), 3);
    EXPECT_EQ(odd + even, cues[0]) << tech;
    for (int col : {4, 5, 6, 7, 8})
      EXPECT_EQ(num(clips.at("ALL_ODD/all"), col) + num(clips.at("ALL_EVEN/all"), col), num(clips.at("ALL/all"), col))
          << tech << " column " << col;
    EXPECT_GT(odd, 50);
    EXPECT_GT(even, 50);
    EXPECT_GT(cues[0], 150);  // about 20 clips x 10 sampled frames
    EXPECT_GT(cues[2], 50);
  }
  // The deployed edge labeling finds most cued airplanes even on this sample, with few false alarms.
  const auto& all = rows.at("edge_labeling").at("ALL/all");
  EXPECT_GT(std::stod(all[4]) / std::stod(all[3]), 0.8);
  EXPECT_LT(std::stod(all[6]) / std::stod(all[3]), 0.03);
  EXPECT_LT(std::stod(all[8]) / std::stod(all[7]), 0.03);
  // Unknown options fail with a usage line, exit code 2.
  EXPECT_NE(std::system((std::string(DSAA_BIN_DIR) + "/dsaa-eo-eval --bogus 2>/dev/null").c_str()), 0);
}

TEST(EoEval, ThesisMethodSearchesTheThesisWindow) {
  // --config none: the library defaults (the thesis's method): the 150 x 100 window whatever the
  // sigma, so every region (away from the image edges) is 15000 px.
  const Rows rows = run("--technique edge_labeling --config none", "eo_eval_none");
  ASSERT_EQ(rows.size(), 1u);
  const auto& all = rows.at("edge_labeling").at("ALL/all");
  EXPECT_EQ(all[13], "thesis_window");
  EXPECT_LE(std::stod(all[14]), 15000);
  EXPECT_GT(std::stod(all[14]), 14000);
  EXPECT_DOUBLE_EQ(std::stod(all[15]), 15000);
  // A bad clip camera file fails with exit code 2.
  const std::string bad = testing::TempDir() + "/bad_clip_cameras.yaml";
  std::ofstream(bad) << "IR_AIRPLANE_065:\n  exclude_px:\n    - {x: 3, y: 4, width: -1, height: 5}\n";
  const std::string cmd = std::string(DSAA_BIN_DIR) + "/dsaa-eo-eval --data " + DSAA_SHARED_DATA +
                          "/real_aircraft --technique edge_labeling --frame-step 300 --clip-config " + bad +
                          " --out " + testing::TempDir() + "/bad.csv 2>/dev/null";
  EXPECT_NE(std::system(cmd.c_str()), 0);
}
