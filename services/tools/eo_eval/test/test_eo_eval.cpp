// dsaa-eo-eval end to end on the shared clips (every 30th frame): the CSV header verbatim, one
// row per technique and clip plus ALL, and ALL summing the airplane clips only.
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

TEST(EoEval, RunsOnSharedClips) {
  const std::string out = testing::TempDir() + "/eo_eval_test.csv";
  const std::string cmd = std::string(DSAA_BIN_DIR) + "/dsaa-eo-eval --data " + DSAA_SHARED_DATA +
                          "/real_aircraft --technique all --cue-sigma-px 15 --seed 3 --frame-step 30 --out " + out +
                          " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "technique,clip,modality,target_cues,correct,missed,false_alarms,empty_cues,empty_false_alarms,"
            "mean_err_px,std_err_px,mean_time_us");
  std::map<std::string, std::map<std::string, std::vector<std::string>>> rows;  // technique -> clip -> fields
  for (std::string line; std::getline(in, line);) {
    const auto f = split(line);
    ASSERT_EQ(f.size(), 12u) << line;
    rows[f[0]][f[1]] = f;
  }
  ASSERT_EQ(rows.size(), 5u);
  for (const auto& [tech, clips] : rows) {
    EXPECT_EQ(clips.size(), 26u) << tech;  // 25 clips + ALL
    int sum_cues = 0;
    for (const auto& [clip, f] : clips) {
      const int cues = std::stoi(f[3]);
      EXPECT_EQ(cues, std::stoi(f[4]) + std::stoi(f[5]) + std::stoi(f[6])) << tech << " " << clip;
      if (clip != "ALL" && clip.find("_AIRPLANE_") != std::string::npos) sum_cues += cues;
    }
    EXPECT_EQ(std::stoi(clips.at("ALL")[3]), sum_cues) << tech;
    EXPECT_GT(sum_cues, 150);  // about 20 clips x 10 sampled frames
  }
  // The tuned edge labeling finds most cued airplanes even on this sample.
  const auto& all = rows["edge_labeling"]["ALL"];
  EXPECT_GT(std::stod(all[4]) / std::stod(all[3]), 0.6);
  // Unknown options fail with a usage line, exit code 2.
  EXPECT_NE(std::system((std::string(DSAA_BIN_DIR) + "/dsaa-eo-eval --bogus 2>/dev/null").c_str()), 0);
}
