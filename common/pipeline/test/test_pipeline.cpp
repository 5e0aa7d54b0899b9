// The single-process chain on a short built-in encounter: firm tracks, EO answers, fused angles
// several times better than radar-only, the summary CSV format, and seeded reproducibility.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "dsaa/core/clock.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/pipeline/pipeline.hpp"
#include "dsaa/sim/encounter.hpp"

using namespace dsaa;

namespace {
const std::string kConfig = std::string(DSAA_DEPLOY_DIR) + "/config/batch.yaml";

sim::Encounter short_chasing() {
  sim::Encounter e = sim::builtin_encounter("chasing");
  e.duration_s = 30;  // the intruder 350 m ahead: firm after 3 scans, EO from then on
  return e;
}

std::vector<std::string> fields(const std::string& row) {
  std::vector<std::string> f;
  std::stringstream s(row);
  std::string x;
  while (std::getline(s, x, ',')) f.push_back(x);
  if (!row.empty() && row.back() == ',') f.push_back("");
  return f;
}

/// The row without the wall-time column (eo_latency_p99_ms, index 11).
std::string without_latency(const std::string& row) {
  auto f = fields(row);
  f.erase(f.begin() + 11);
  std::string o;
  for (const auto& x : f) o += x + ",";
  return o;
}

struct Runs : ::testing::Test {
  static void SetUpTestSuite() {
    cfg_ = new pipeline::PipelineConfig(pipeline::load_pipeline_config(kConfig));
    // Open loop (the chasing intruder 350 m ahead alerts at once and the escape turn takes it
    // out of the cameras), clear sky, span filter off: the intruder seen from behind at 350 m
    // is rejected as too small by the deploy span filter (docs/batch.md, findings).
    cfg_->closed_loop = false;
    cfg_->environment.cloud_cover = 0;
    for (auto& c : cfg_->eo.cameras) c.detector.span_filter = false;
    core::MonotonicClock wall;
    a_ = new pipeline::EncounterResult(pipeline::run_encounter(short_chasing(), *cfg_, 11, wall));
    b_ = new pipeline::EncounterResult(pipeline::run_encounter(short_chasing(), *cfg_, 11, wall));
    c_ = new pipeline::EncounterResult(pipeline::run_encounter(short_chasing(), *cfg_, 12, wall));
  }
  static void TearDownTestSuite() {
    delete cfg_;
    delete a_;
    delete b_;
    delete c_;
  }
  static pipeline::PipelineConfig* cfg_;
  static pipeline::EncounterResult *a_, *b_, *c_;
};
pipeline::PipelineConfig* Runs::cfg_ = nullptr;
pipeline::EncounterResult* Runs::a_ = nullptr;
pipeline::EncounterResult* Runs::b_ = nullptr;
pipeline::EncounterResult* Runs::c_ = nullptr;
}  // namespace

TEST(PipelineConfig, ReadsTheServicesConfigs) {
  const auto c = pipeline::load_pipeline_config(kConfig);
  ASSERT_EQ(c.eo.cameras.size(), 4u);  // deploy/config/eo_detection.yaml: pan, color, ir_left, ir_right
  ASSERT_EQ(c.sensors.size(), 4u);
  EXPECT_EQ(c.eo.cameras[0].id, "pan");
  EXPECT_TRUE(c.eo.cameras[2].thermal());
  EXPECT_EQ(c.sensors[2].modality, render::Modality::kThermal);
  EXPECT_NEAR(c.radar.azimuth_sigma_rad, core::deg_to_rad(1.7), 1e-12);  // radar_sim.yaml
  EXPECT_DOUBLE_EQ(c.tracker.eo_request_rate_hz, 5.0);                     // fusion.yaml
  EXPECT_DOUBLE_EQ(c.report_rate_hz, 10.0);
}

TEST(PipelineConfig, SceneCamerasRenderTheTrueModel) {
  // A batch config naming the scene's true camera (docs/batch.md, batch.scene_cameras).
  const std::string deploy = std::string(DSAA_DEPLOY_DIR) + "/config/";
  auto write = [&](const std::string& name, const std::string& scene) {
    const std::string path = testing::TempDir() + "/" + name;
    std::ofstream(path) << "batch:\n  seed: 1\n  scene_cameras: " << scene << "\nsources:\n"
                        << "  navigation: " << deploy << "navigation.yaml\n  radar_sim: " << deploy
                        << "radar_sim.yaml\n  fusion: " << deploy << "fusion.yaml\n  eo_detection: " << deploy
                        << "eo_detection.yaml\n  avoidance: " << deploy << "avoidance.yaml\n  scene_projector: "
                        << deploy << "scene_projector.yaml\n  evaluation: " << deploy << "evaluation.yaml\n";
    return path;
  };
  EXPECT_TRUE(pipeline::load_pipeline_config(kConfig).scene_models.empty());
  const auto c = pipeline::load_pipeline_config(write("scene_ok.yaml", "{pan: " + deploy + "camera_pan.yaml}"));
  ASSERT_EQ(c.scene_models.count("pan"), 1u);
  EXPECT_DOUBLE_EQ(c.scene_models.at("pan").intrinsics().fx, 1434.115);  // camera_pan.yaml's camera.model
  auto reason = [&](const std::string& name, const std::string& scene) {
    try {
      pipeline::load_pipeline_config(write(name, scene));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(reason("scene_id.yaml", "{nose: " + deploy + "camera_pan.yaml}").find("is not a camera of eo_detection"),
            std::string::npos);
  EXPECT_NE(reason("scene_size.yaml", "{pan: " + deploy + "camera_ir_left.yaml}").find("320x240 image differs"),
            std::string::npos);
}

TEST(PipelineConfig, TheEvaluationDefinitionIsDsaaReportsFile) {
  // batch.yaml's sources.evaluation: the definition dsaa-report reads by default.
  const auto c = pipeline::load_pipeline_config(kConfig);
  const auto d = evaluation::load_evaluation_definition_file(std::string(DSAA_DEPLOY_DIR) + "/config/evaluation.yaml");
  EXPECT_DOUBLE_EQ(c.evaluation.radar_range_gate_m, d.radar_range_gate_m);
  EXPECT_DOUBLE_EQ(c.evaluation.radar_angle_gate_rad, d.radar_angle_gate_rad);
  EXPECT_DOUBLE_EQ(c.evaluation.track_gate_m, d.track_gate_m);
  EXPECT_EQ(c.evaluation.score_coasting, d.score_coasting);
  EXPECT_DOUBLE_EQ(c.evaluation.eo.tolerance_rad, d.eo.tolerance_rad);
  // A scoring key left in the batch block is refused, naming where it went.
  const std::string path = testing::TempDir() + "/moved_key.yaml";
  std::ofstream(path) << "batch:\n  eo_tolerance_deg: 0.5\nsources: {}\n";
  try {
    pipeline::load_pipeline_config(path);
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("batch.eo_tolerance_deg"), std::string::npos) << w;
    EXPECT_NE(w.find("evaluation.eo_tolerance_deg"), std::string::npos) << w;
  }
}

TEST(PipelineConfig, MissingFileNamesIt) {
  try {
    pipeline::load_pipeline_config("/nonexistent/batch.yaml");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/batch.yaml"), std::string::npos) << e.what();
  }
}

TEST_F(Runs, FirmTrackAndEoAnswers) {
  const auto& r = *a_;
  EXPECT_DOUBLE_EQ(r.duration_s, 30.0);
  EXPECT_GE(r.radar_scans, 29u);  // 1 s scans over 30 s
  EXPECT_GE(r.firm_tracks, 1u);
  // Firm from about the third scan on, cued every report cycle the rate allows: > 50 requests.
  EXPECT_GT(r.eo_requests, 50u);
  EXPECT_GE(r.eo_correct, 10u) << "missed " << r.eo_missed << ", false " << r.eo_false_alarms;
  // Correct answers pass the track gate; the EO acquisition rule (docs/fusion.md) may hold an
  // answer that is never corroborated, so allow a few.
  EXPECT_GE(r.eo_fused * 10, r.eo_correct * 9) << "fused " << r.eo_fused << " correct " << r.eo_correct;
  ASSERT_TRUE(r.first_eo_detection_range_m.has_value());
  EXPECT_GT(*r.first_eo_detection_range_m, 250.0);  // the intruder starts 350 m ahead
  EXPECT_LT(*r.first_eo_detection_range_m, 450.0);
  EXPECT_EQ(r.eo_latency_s.size(), r.eo_requests);
}

TEST_F(Runs, FusedAnglesSeveralTimesBetterThanRadar) {
  const auto& r = *a_;
  ASSERT_GE(r.radar_az_err.size(), 20u);
  ASSERT_GE(r.fused_az_err.size(), 100u);
  const double radar_az = pipeline::std_deg(r.radar_az_err), radar_el = pipeline::std_deg(r.radar_el_err);
  const double fused_az = pipeline::std_deg(r.fused_az_err), fused_el = pipeline::std_deg(r.fused_el_err);
  // Radar: 1.7 deg sigma (radar_sim.yaml) -> sample std of ~30 plots within 1.1..2.4 deg.
  EXPECT_GT(radar_az, 1.1);
  EXPECT_LT(radar_az, 2.4);
  EXPECT_GT(radar_el, 1.1);
  EXPECT_LT(radar_el, 2.4);
  EXPECT_LT(fused_az * 4, radar_az) << "fused " << fused_az << " radar " << radar_az;
  EXPECT_LT(fused_el * 4, radar_el) << "fused " << fused_el << " radar " << radar_el;
}

TEST_F(Runs, EoAidedStateAgainstTheRadarOnlyShadowAtTheSameInstants) {
  // The shadow tracker runs on the same plots without the cameras: the EO-aided samples pair
  // with it. In the chase (350 m ahead) the radar's 1.7 deg are 10 m across the line of sight
  // against 0.1 m for the cameras; the range error (radar only) is common to both.
  const auto& r = *a_;
  ASSERT_GE(r.eo_aided_pairs, 50u);
  const double n = static_cast<double>(r.eo_aided_pairs);
  const double fused_pos = std::sqrt(r.eo_aided_pos_sq_sum_m2 / n), radar_pos = std::sqrt(r.radar_only_pos_sq_sum_m2 / n);
  EXPECT_LT(1.3 * fused_pos, radar_pos) << "EO-aided " << fused_pos << " m, radar-only " << radar_pos << " m";
  EXPECT_GT(r.eo_aided_nees_samples, 0u);
  const auto row = fields(pipeline::csv_row(r));
  ASSERT_EQ(row.size(), 35u);
  EXPECT_EQ(row[28], std::to_string(r.eo_aided_pairs));
}

TEST_F(Runs, SeparationIsTheTruthGeometry) {
  // Chasing: 15 m north, 350 m east, 15 m up, closing at 3 m/s -> about 260 m after 30 s at
  // the latest, and never below 100 m in 30 s; no NMAC (500 ft / 100 ft).
  EXPECT_GT(a_->min_true_sep_m, 200.0);
  EXPECT_LT(a_->min_true_sep_m, 352.0);
  EXPECT_FALSE(a_->nmac);
}

TEST_F(Runs, SameSeedSameRowOtherSeedOtherRow) {
  EXPECT_EQ(without_latency(pipeline::csv_row(*a_)), without_latency(pipeline::csv_row(*b_)));
  EXPECT_EQ(a_->radar_az_err, b_->radar_az_err);
  EXPECT_EQ(a_->fused_az_err, b_->fused_az_err);
  EXPECT_NE(a_->radar_az_err, c_->radar_az_err);
}

TEST_F(Runs, CsvHeaderAndRows) {
  EXPECT_EQ(pipeline::csv_header(),
            "encounter,duration_s,eo_requests,eo_correct,eo_missed,eo_false_alarms,first_eo_detection_range_m,"
            "radar_az_err_std_deg,radar_el_err_std_deg,fused_az_err_std_deg,fused_el_err_std_deg,eo_latency_p99_ms,"
            "min_true_sep_m,first_alert_time_s,first_alert_level,nmac,"
            "fused_eo_aided_az_err_std_deg,fused_eo_aided_el_err_std_deg,track_pos_rmse_m,track_vel_rmse_mps,track_nees_mean,"
            "eo_truth_in_view,eo_region_has_truth_pct,eo_horizon_clutter_on_truth_pct,eo_scored_3km,eo_correct_3km_pct,"
            "eo_false_3km_pct,eo_multi_frame,eo_aided_pairs,eo_aided_pos_rmse_m,eo_aided_vel_rmse_mps,"
            "radar_only_paired_pos_rmse_m,radar_only_paired_vel_rmse_mps,eo_aided_nees_mean,alert_dropouts");
  const auto row = fields(pipeline::csv_row(*a_));
  ASSERT_EQ(row.size(), 35u);
  EXPECT_EQ(row[0], "chasing");
  EXPECT_EQ(row[1], "30.00");
  EXPECT_EQ(std::stoul(row[2]), a_->eo_requests);
  const auto all = pipeline::combine({*a_, *c_});
  const auto arow = fields(pipeline::csv_row(all, true));
  ASSERT_EQ(arow.size(), 35u);
  EXPECT_EQ(arow[0], "ALL");
  EXPECT_EQ(arow[1], "60.00");
  EXPECT_EQ(std::stoul(arow[2]), a_->eo_requests + c_->eo_requests);
  EXPECT_EQ(arow[13], "");   // no first-alert time in ALL
  EXPECT_EQ(arow[15], "0");  // encounters with an NMAC
  EXPECT_EQ(row[34], std::to_string(a_->alert_dropouts));  // appended last (issue 15)
  EXPECT_EQ(arow[34], std::to_string(a_->alert_dropouts + c_->alert_dropouts));
  EXPECT_EQ(all.radar_az_err.size(), a_->radar_az_err.size() + c_->radar_az_err.size());
  // Track accuracy: pooled sums, so the ALL RMS lies between the two encounters'.
  EXPECT_GT(a_->track_samples, 100u);
  EXPECT_EQ(all.track_samples, a_->track_samples + c_->track_samples);
  const double ra = std::stod(row[18]), rall = std::stod(arow[18]);
  const double rc = std::stod(fields(pipeline::csv_row(*c_))[18]);
  EXPECT_GE(rall, std::min(ra, rc) - 0.01);
  EXPECT_LE(rall, std::max(ra, rc) + 0.01);
  EXPECT_GT(std::stod(row[20]), 0.0);  // mean NEES
}

// Two real NRC intercepts that are NMACs in the record (a beam encounter from the left at
// -90 deg and a crossing at -50 deg), closed loop with the deploy configs: a firm radar track,
// the first alert at least the thesis's 19 s (table 1.1) before the recorded closest approach,
// no NMAC, and fused angles within 1.5x of the plots (radar-only tracks through escape turns;
// the whipping attitude below gave 2-10x where a track formed). Until session 4 both formed no track at
// all: the Bell 205's simulated roll whipped +-45 deg between samples (docs/batch.md), so each
// scan saw the intruder tens of degrees off the last.
TEST(RecordedEncounters, NrcBeamAndCrossingAreTrackedAndAlertedInTime) {
  const auto cfg = pipeline::load_pipeline_config(kConfig);
  for (const char* name : {"NRC_Intercept5", "NRC_Intercept9"}) {
    SCOPED_TRACE(name);
    const sim::Encounter e =
        sim::load_encounter(std::string(DSAA_SHARED_DATA) + "/encounters/nrc/" + name + ".daa");
    // Recorded closest approach (no avoidance): the truth trajectories sampled at 10 Hz.
    double cpa_t = 0, cpa_d = 1e12;
    for (double t = 0; t <= e.duration_s; t += 0.1) {
      const double d = (e.intruders.at(0).trajectory->at(t).position_ned_m - e.ownship.trajectory->at(t).position_ned_m).norm();
      if (d < cpa_d) cpa_d = d, cpa_t = t;
    }
    ASSERT_LT(cpa_d, 152.0) << "the record is not the near-collision the test is about";
    core::MonotonicClock wall;
    const auto r = pipeline::run_encounter(e, cfg, 1, wall);
    EXPECT_GE(r.firm_tracks, 1u);
    ASSERT_TRUE(r.first_alert_time_s.has_value()) << "never alerted";
    EXPECT_GE(r.first_alert_level, 1);
    EXPECT_LE(*r.first_alert_time_s, cpa_t - 19.0) << "recorded CPA at " << cpa_t << " s";
    EXPECT_FALSE(r.nmac) << "closest " << r.min_true_sep_m << " m";
    EXPECT_GT(r.min_true_sep_m, cpa_d);
    ASSERT_GE(r.fused_az_err.size(), 100u);
    EXPECT_LT(pipeline::std_deg(r.fused_az_err), 1.5 * pipeline::std_deg(r.radar_az_err));
    EXPECT_LT(pipeline::std_deg(r.fused_el_err), 1.5 * pipeline::std_deg(r.radar_el_err));
  }
}

// Issue 13 section 5: radar only, open loop, the DSAA tracker against the textbook reference
// tracker (Stone Soup's standard constant-velocity tracker, tracking::ReferenceTracker) on the
// same plots of a recorded beam encounter: better angles, position and velocity, and a
// covariance nearer its NEES (the whole NRC set: docs/fusion.md, "Against a textbook tracker").
TEST(RecordedEncounters, RadarOnlyTrackBeatsTheTextbookTracker) {
  auto cfg = pipeline::load_pipeline_config(kConfig);
  cfg.closed_loop = false;
  cfg.eo_enabled = false;
  const sim::Encounter e = sim::load_encounter(std::string(DSAA_SHARED_DATA) + "/encounters/nrc/NRC_Intercept5.daa");
  core::MonotonicClock wall;
  const auto ours = pipeline::run_encounter(e, cfg, pipeline::encounter_seed(1, e.name), wall);
  cfg.reference_tracker = true;
  cfg.eo_enabled = true;  // the reference makes no cue anyway
  const auto ref = pipeline::run_encounter(e, cfg, pipeline::encounter_seed(1, e.name), wall);
  EXPECT_EQ(ref.eo_requests, 0u);
  EXPECT_EQ(ours.radar_az_err, ref.radar_az_err);  // the same plots
  ASSERT_GE(ours.track_samples, 500u);
  ASSERT_GE(ref.track_samples, 500u);
  auto rms = [](double sum, std::size_t n) { return std::sqrt(sum / double(n)); };
  std::printf("NRC_Intercept5 radar only: DSAA az %.2f el %.2f deg, %.1f m, %.2f m/s, NEES %.2f; "
              "reference az %.2f el %.2f deg, %.1f m, %.2f m/s, NEES %.2f\n",
              pipeline::std_deg(ours.fused_az_err), pipeline::std_deg(ours.fused_el_err),
              rms(ours.track_pos_sq_sum_m2, ours.track_samples), rms(ours.track_vel_sq_sum_m2ps2, ours.track_samples),
              ours.nees_sum / double(ours.nees_samples), pipeline::std_deg(ref.fused_az_err),
              pipeline::std_deg(ref.fused_el_err), rms(ref.track_pos_sq_sum_m2, ref.track_samples),
              rms(ref.track_vel_sq_sum_m2ps2, ref.track_samples), ref.nees_sum / double(ref.nees_samples));
  EXPECT_LT(pipeline::std_deg(ours.fused_az_err), pipeline::std_deg(ref.fused_az_err));
  EXPECT_LT(pipeline::std_deg(ours.fused_el_err), pipeline::std_deg(ref.fused_el_err));
  EXPECT_LT(rms(ours.track_pos_sq_sum_m2, ours.track_samples), rms(ref.track_pos_sq_sum_m2, ref.track_samples));
  EXPECT_LT(rms(ours.track_vel_sq_sum_m2ps2, ours.track_samples), rms(ref.track_vel_sq_sum_m2ps2, ref.track_samples));
  EXPECT_LT(std::abs(ours.nees_sum / double(ours.nees_samples) - 6.0), std::abs(ref.nees_sum / double(ref.nees_samples) - 6.0));
}
