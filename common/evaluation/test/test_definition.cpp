// The evaluation definition's loader: deploy/config/evaluation.yaml gives the documented
// figures, every key is range-checked and named in its error, an unknown key is refused.
#include <gtest/gtest.h>

#include "dsaa/core/units.hpp"
#include "dsaa/evaluation/definition.hpp"

using namespace dsaa;
using evaluation::TrackState;

namespace {
std::string error_of(const std::string& yaml) {
  try {
    evaluation::load_evaluation_definition(config::Config::from_string(yaml).child("evaluation"));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(EvaluationDefinition, TheDeployFileIsTheDocumentedDefinition) {
  const auto d = evaluation::load_evaluation_definition_file(std::string(DSAA_DEPLOY_DIR) + "/config/evaluation.yaml");
  EXPECT_DOUBLE_EQ(d.radar_range_gate_m, 300);
  EXPECT_DOUBLE_EQ(d.radar_angle_gate_rad, core::deg_to_rad(6));
  EXPECT_DOUBLE_EQ(d.track_gate_m, 500);
  EXPECT_FALSE(d.score_coasting);
  EXPECT_DOUBLE_EQ(d.eo_aided_window_s, 1.0);
  EXPECT_DOUBLE_EQ(d.eo.tolerance_rad, core::deg_to_rad(0.5));
  EXPECT_DOUBLE_EQ(d.eo.cue_gate_rad, core::deg_to_rad(10));
  EXPECT_DOUBLE_EQ(d.eo_near_range_m, 3000);
  // The file and the struct's defaults agree (a test with no file scores the same way).
  const evaluation::EvaluationDefinition def;
  EXPECT_DOUBLE_EQ(def.radar_range_gate_m, d.radar_range_gate_m);
  EXPECT_NEAR(def.radar_angle_gate_rad, d.radar_angle_gate_rad, 1e-15);
  EXPECT_DOUBLE_EQ(def.track_gate_m, d.track_gate_m);
  EXPECT_EQ(def.score_coasting, d.score_coasting);
  EXPECT_NEAR(def.eo.tolerance_rad, d.eo.tolerance_rad, 1e-15);
}

TEST(EvaluationDefinition, FirmOnlyUnlessCoastingIsScored) {
  evaluation::EvaluationDefinition d;
  EXPECT_TRUE(d.scored(TrackState::Firm));
  EXPECT_FALSE(d.scored(TrackState::Coasting));
  EXPECT_FALSE(d.scored(TrackState::Tentative));
  EXPECT_FALSE(d.scored(TrackState::Deleted));
  d = evaluation::load_evaluation_definition(config::Config::from_string("evaluation: {score_coasting: true}").child("evaluation"));
  EXPECT_TRUE(d.scored(TrackState::Coasting));
  EXPECT_TRUE(d.scored(TrackState::Firm));
  EXPECT_FALSE(d.scored(TrackState::Tentative));
}

TEST(EvaluationDefinition, BadValuesAndUnknownKeysAreNamed) {
  EXPECT_NE(error_of("evaluation: {radar_range_gate_m: -1}").find("radar_range_gate_m"), std::string::npos);
  EXPECT_NE(error_of("evaluation: {radar_angle_gate_deg: 0}").find("radar_angle_gate_deg"), std::string::npos);
  EXPECT_NE(error_of("evaluation: {eo_tolerance_deg: 20}").find("eo_tolerance_deg"), std::string::npos);
  EXPECT_NE(error_of("evaluation: {eo_cue_gate_deg: .nan}").find("eo_cue_gate_deg"), std::string::npos);
  EXPECT_NE(error_of("evaluation: {track_gate_m: 0}").find("track_gate_m"), std::string::npos);
  EXPECT_NE(error_of("evaluation: {score_coasting: maybe}").find("score_coasting"), std::string::npos);
  EXPECT_NE(error_of("evaluation: {eo_tolerence_deg: 0.5}").find("eo_tolerence_deg"), std::string::npos);
  EXPECT_EQ(error_of("evaluation: {eo_tolerance_deg: 1.0, track_gate_m: 800}"), "");
}
