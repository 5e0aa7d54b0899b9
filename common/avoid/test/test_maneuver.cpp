#include "dsaa/avoid/maneuver.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/avoid/avoidance.hpp"
#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"

using namespace dsaa;
using namespace dsaa::avoid;
using autopilot::AircraftKinematics;

namespace {

AircraftKinematics own_north(double speed = 50) {
  AircraftKinematics k;
  k.position_ned_m = Vec3(0, 0, -1000);
  k.velocity_ned_mps = Vec3(speed, 0, 0);
  k.speed_mps = speed;
  return k;
}

Detector non_coop() { return default_daidalus_config().detector("DWC_Non_Coop_det_2"); }

}  // namespace

TEST(Maneuver, NoThreatHolds) {
  ManeuverPlanner p({}, {}, non_coop());
  const auto m = p.plan(own_north(), {{1, Vec3(0, 5000, -1000), Vec3(50, 0, 0)}});  // parallel
  EXPECT_FALSE(m.needed);
  EXPECT_TRUE(m.found);
  EXPECT_EQ(m.description, "hold");
  EXPECT_NEAR(m.reference.track_rad, 0.0, 1e-12);
}

TEST(Maneuver, HeadOnSmallestTrackChange) {
  ManeuverConfig cfg;
  cfg.use_flight_path = cfg.use_speed = false;
  ManeuverPlanner p({}, cfg, non_coop());
  const std::vector<IntruderState> in = {{7, Vec3(6000, 0, -1000), Vec3(-50, 0, 0)}};
  const auto m = p.plan(own_north(), in);
  ASSERT_TRUE(m.needed);
  ASSERT_TRUE(m.found);
  EXPECT_TRUE(m.prediction.clear);
  EXPECT_GT(m.prediction.min_hsep_m, 670.56 - 1.0);
  const double dtrack = core::angle_diff(m.reference.track_rad, 0.0);
  EXPECT_GT(dtrack, 0.0);  // right turn preferred at equal magnitude
  // Smallest: the same-magnitude left turn may be clear too, but one step less is not.
  const double smaller = dtrack - cfg.track_step_rad;
  EXPECT_FALSE(p.evaluate(own_north(), {50, 0, smaller}, in).clear);
  EXPECT_FALSE(p.evaluate(own_north(), {50, 0, -smaller}, in).clear);
  EXPECT_EQ(m.prediction.worst_id, 7u);
}

TEST(Maneuver, VerticalOnlyWithinClimbLimits) {
  ManeuverConfig cfg;
  cfg.use_track = cfg.use_speed = false;
  cfg.combine = false;
  autopilot::AutopilotLimits lim;  // 7.5 m/s climb/descent at 50 m/s: |gamma| <= 8.63 deg
  ManeuverPlanner p(lim, cfg, non_coop());
  const auto m = p.plan(own_north(), {{1, Vec3(8000, 0, -1000), Vec3(-50, 0, 0)}});
  ASSERT_TRUE(m.found) << m.description;
  EXPECT_NE(m.reference.flight_path_rad, 0.0);
  EXPECT_LE(std::abs(m.reference.flight_path_rad), std::asin(7.5 / 50) + 1e-9);
  // Vertical separation at least ZTHR (450 ft) at the closest point.
  EXPECT_GE(m.prediction.min_vsep_m, 137.16 - 1.0);
}

TEST(Maneuver, SeparationMarginWidensTheEscape) {
  ManeuverConfig cfg;
  cfg.use_flight_path = cfg.use_speed = false;
  const std::vector<IntruderState> in = {{7, Vec3(6000, 0, -1000), Vec3(-50, 0, 0)}};
  const auto plain = ManeuverPlanner({}, cfg, non_coop()).plan(own_north(), in);
  cfg.separation_margin = 1.5;
  ManeuverPlanner wide({}, cfg, non_coop());
  EXPECT_NEAR(wide.separation().table().dthr_m, 1.5 * non_coop().table().dthr_m, 1e-9);
  EXPECT_NEAR(wide.separation().table().zthr_m, 1.5 * non_coop().table().zthr_m, 1e-9);
  const auto m = wide.plan(own_north(), in);
  ASSERT_TRUE(plain.found && m.found);
  EXPECT_GT(std::abs(core::angle_diff(m.reference.track_rad, 0.0)),
            std::abs(core::angle_diff(plain.reference.track_rad, 0.0)));
  EXPECT_GT(m.prediction.min_hsep_m, 1.5 * 670.56 - 1.0);
  cfg.separation_margin = 0.9;
  EXPECT_THROW(ManeuverPlanner({}, cfg, non_coop()), std::invalid_argument);
}

TEST(Maneuver, ReplanKeepsTheSenseBeingFlown) {
  ManeuverConfig cfg;
  cfg.use_flight_path = cfg.use_speed = false;
  cfg.reversal_penalty = 2.0;
  ManeuverPlanner p({}, cfg, non_coop());
  // Intruder head-on, offset 150 m to the right: turning left is the cheaper escape.
  const std::vector<IntruderState> in = {{3, Vec3(6000, 150, -1000), Vec3(-50, 0, 0)}};
  const auto fresh = p.plan(own_north(), in);
  ASSERT_TRUE(fresh.found);
  EXPECT_LT(core::angle_diff(fresh.reference.track_rad, 0.0), 0.0);
  EXPECT_EQ(fresh.sense.track, -1);
  // Already escaping to the right of the nominal path: the replan keeps turning right.
  const PlanContext ctx{{50, 0, 0}, {+1, 0}};
  const auto kept = p.plan(own_north(), in, &ctx);
  ASSERT_TRUE(kept.found);
  EXPECT_GT(core::angle_diff(kept.reference.track_rad, 0.0), 0.0);
  EXPECT_EQ(kept.sense.track, +1);
  EXPECT_GT(kept.cost, fresh.cost);
}

TEST(Maneuver, KeepInViewPrefersAnEscapeThatKeepsTheThreatInTheCameras) {
  ManeuverConfig cfg;
  cfg.use_speed = false;
  cfg.combine = false;
  const std::vector<IntruderState> in = {{5, Vec3(5000, 0, -1000), Vec3(-50, 0, 0)}};
  const auto blind = ManeuverPlanner({}, cfg, non_coop()).plan(own_north(), in);
  cfg.view_cost_per_s = 0.2;
  ManeuverPlanner p({}, cfg, non_coop());
  const auto seen = p.plan(own_north(), in);
  ASSERT_TRUE(blind.found && seen.found);
  // Without the view term the cheapest escape is a turn that puts the threat outside +-24 deg
  // for most of the approach; with it, a vertical escape that keeps it in view wins.
  EXPECT_NE(std::abs(core::angle_diff(blind.reference.track_rad, 0.0)), 0.0);
  const auto blind_p = p.evaluate(own_north(), blind.reference, in);
  EXPECT_GT(blind_p.out_of_view_s, 10.0);
  EXPECT_LT(seen.prediction.out_of_view_s, blind_p.out_of_view_s);
  EXPECT_NEAR(core::angle_diff(seen.reference.track_rad, 0.0), 0.0, 1e-9);
  EXPECT_NE(seen.reference.flight_path_rad, 0.0);
  EXPECT_TRUE(seen.prediction.clear);
  EXPECT_NEAR(seen.cost, std::abs(seen.reference.flight_path_rad) / cfg.flight_path_scale_rad +
                             cfg.view_cost_per_s * seen.prediction.out_of_view_s, 1e-9);
}

TEST(Maneuver, ImpossibleGivesBestEffort) {
  ManeuverPlanner p({}, {}, non_coop());
  // Co-located formation 100 m ahead, same velocity: no reference leaves the volume at once.
  const auto m = p.plan(own_north(), {{1, Vec3(100, 0, -1000), Vec3(50, 0, 0)}});
  EXPECT_TRUE(m.needed);
  EXPECT_FALSE(m.found);
  EXPECT_NE(m.description.find("best effort"), std::string::npos);
}

TEST(Maneuver, ConfigFromYaml) {
  const auto c = config::Config::from_string(
      "trigger_level: 3\nrelease_clear_s: 5\nmaneuver:\n  horizon_s: 60\n  track_step_deg: 10\n"
      "  use_speed: false\n  separation_margin: 1.25\n  reversal_penalty: 2\n"
      "  keep_in_view: {half_width_deg: 20, half_height_deg: 15, cost_per_s: 0.1}\n",
      "av.yaml");
  const AvoidanceConfig a = load_avoidance_config(c);
  EXPECT_DOUBLE_EQ(a.maneuver.separation_margin, 1.25);
  EXPECT_DOUBLE_EQ(a.maneuver.reversal_penalty, 2);
  EXPECT_NEAR(a.maneuver.view_half_width_rad, core::deg_to_rad(20), 1e-12);
  EXPECT_NEAR(a.maneuver.view_half_height_rad, core::deg_to_rad(15), 1e-12);
  EXPECT_DOUBLE_EQ(a.maneuver.view_cost_per_s, 0.1);
  EXPECT_THROW(load_avoidance_config(config::Config::from_string("maneuver: {keep_in_view: {half_width_deg: 95}}\n", "a.yaml")),
               config::ConfigError);
  EXPECT_EQ(a.trigger_level, 3);
  EXPECT_DOUBLE_EQ(a.release_clear_s, 5);
  EXPECT_DOUBLE_EQ(a.maneuver.horizon_s, 60);
  EXPECT_NEAR(a.maneuver.track_step_rad, core::deg_to_rad(10), 1e-12);
  EXPECT_FALSE(a.maneuver.use_speed);
  EXPECT_THROW(load_avoidance_config(config::Config::from_string("trigger_level: 4\n", "a.yaml")),
               config::ConfigError);
  EXPECT_THROW(load_avoidance_config(config::Config::from_string("maneuver: {horizon: 3}\n", "a.yaml")),
               config::ConfigError);
}

TEST(AvoidanceLogic, TriggersHoldsAndReportsChange) {
  AvoidanceConfig cfg;
  cfg.lost_threat_hold_s = 0;  // a vanished track is forgotten at once (the memory: below)
  AvoidanceLogic logic(default_daidalus_config(), {}, cfg);
  const auto own = own_north();
  const autopilot::ReferenceSignals nominal{50, 0, 0};
  // Far away: no alert, nothing commanded; the reference is the nominal.
  auto d = logic.update(0.0, own, Mat6::Zero(), {{1, Vec3(20000, 0, -1000), Vec3(-50, 0, 0), Mat6::Zero(), ""}}, nominal);
  EXPECT_EQ(d.max_alert_level, 0);
  EXPECT_FALSE(d.active);
  // Head-on at 5 km (violation in 43 s): corrective at once -- DAIDALUS's M of N (2 of 2)
  // starts with M copies of the first value (MofN.java).
  const Intruder threat{2, Vec3(5000, 0, -1000), Vec3(-50, 0, 0), Mat6::Zero(), ""};
  d = logic.update(1.5, own, Mat6::Zero(), {threat}, nominal);
  EXPECT_GE(d.max_alert_level, 2);
  EXPECT_EQ(d.cause_id, 2u);
  EXPECT_TRUE(d.active);
  EXPECT_TRUE(d.changed);
  EXPECT_TRUE(d.maneuver.found);
  EXPECT_GT(std::abs(core::angle_diff(d.reference.track_rad, 0.0)), 0.0);
  ASSERT_EQ(d.threats.size(), 1u);
  EXPECT_GT(d.threats[0].assessment.tcpa_s, 0.0);
  // Same situation again shortly after: command unchanged.
  const auto d2 = logic.update(1.6, own, Mat6::Zero(), {threat}, nominal);
  EXPECT_TRUE(d2.active);
  EXPECT_FALSE(d2.changed);
  // Intruder gone: nominal clear -> released after release_clear_s (3 s).
  auto d3 = logic.update(2.0, own, Mat6::Zero(), {}, nominal);
  EXPECT_TRUE(d3.active);
  d3 = logic.update(5.5, own, Mat6::Zero(), {}, nominal);
  EXPECT_FALSE(d3.active);
  EXPECT_TRUE(d3.changed);
  EXPECT_NEAR(d3.reference.track_rad, 0.0, 1e-12);
}

namespace {
// Head-on at 5 km, closing at 100 m/s: corrective on the second update (t = 1.5 s).
AvoidanceLogic escaping_head_on(const AvoidanceConfig& cfg, const autopilot::ReferenceSignals& nominal) {
  AvoidanceLogic logic(default_daidalus_config(), {}, cfg);
  const Intruder threat{2, Vec3(5000, 0, -1000), Vec3(-50, 0, 0), Mat6::Identity() * 25.0, ""};
  logic.update(1.0, own_north(), Mat6::Zero(), {threat}, nominal);
  const auto d = logic.update(1.5, own_north(), Mat6::Zero(), {threat}, nominal);
  EXPECT_TRUE(d.active);
  return logic;
}
}  // namespace

// The radar loses the threat's track during the escape (out of its field of regard, or missed
// scans): the threat is dead-reckoned from its last state, still alerts, and the escape is held
// rather than released back towards it; after lost_threat_hold_s it is forgotten.
TEST(AvoidanceLogic, ALostThreatIsDeadReckonedAndTheEscapeHeld) {
  const autopilot::ReferenceSignals nominal{50, 0, 0};
  AvoidanceConfig cfg;  // lost_threat_hold_s 20
  AvoidanceLogic logic = escaping_head_on(cfg, nominal);
  for (double t = 2.0; t <= 21.0; t += 0.5) {
    const auto d = logic.update(t, own_north(), Mat6::Zero(), {}, nominal);
    ASSERT_TRUE(d.active) << "released at t " << t << ": " << d.reason;
    ASSERT_EQ(d.threats.size(), 1u);
    EXPECT_TRUE(d.threats[0].remembered);
    EXPECT_EQ(d.threats[0].id, 2u);
    EXPECT_NEAR(d.threats[0].remembered_age_s, t - 1.5, 1e-9);
    EXPECT_GE(d.max_alert_level, 2) << "t " << t;
    EXPECT_NE(d.reason.find("[track lost"), std::string::npos) << d.reason;
    // Dead-reckoned: 5000 m - 50 m/s of its own motion per second (the own-ship is held at the
    // origin in this test).
    EXPECT_NEAR(d.threats[0].assessment.hsep_m, 5000 - 50 * (t - 1.5), 1e-6);
  }
  // Held longer than 20 s: forgotten, the nominal path is clear, released after 3 s.
  auto d = logic.update(21.6, own_north(), Mat6::Zero(), {}, nominal);
  EXPECT_TRUE(d.threats.empty());
  d = logic.update(25.0, own_north(), Mat6::Zero(), {}, nominal);
  EXPECT_FALSE(d.active) << d.reason;
  EXPECT_NEAR(d.reference.track_rad, 0.0, 1e-12);
}

// A new track where the lost one is predicted is the same aircraft found again: the memory
// gives way (one threat, the new id). A remembered threat whose range opens has passed.
TEST(AvoidanceLogic, ALostThreatGivesWayToANewTrackAndEndsWhenPassed) {
  const autopilot::ReferenceSignals nominal{50, 0, 0};
  AvoidanceConfig cfg;
  AvoidanceLogic logic = escaping_head_on(cfg, nominal);
  auto d = logic.update(3.0, own_north(), Mat6::Zero(), {}, nominal);
  ASSERT_EQ(d.threats.size(), 1u);
  EXPECT_TRUE(d.threats[0].remembered);
  const Intruder again{7, Vec3(4900, 40, -1000), Vec3(-50, 0, 0), Mat6::Identity() * 25.0, ""};
  d = logic.update(4.0, own_north(), Mat6::Zero(), {again}, nominal);
  ASSERT_EQ(d.threats.size(), 1u);
  EXPECT_EQ(d.threats[0].id, 7u);
  EXPECT_FALSE(d.threats[0].remembered);
  EXPECT_TRUE(d.active);

  // Passed: lost 200 m ahead and 300 m to the side, closing; once its predicted range opens
  // it is forgotten.
  AvoidanceLogic passing(default_daidalus_config(), {}, cfg);
  const Intruder close{3, Vec3(200, 300, -1000), Vec3(-50, 0, 0), Mat6::Identity() * 25.0, ""};
  passing.update(0.0, own_north(), Mat6::Zero(), {close}, nominal);
  d = passing.update(0.5, own_north(), Mat6::Zero(), {close}, nominal);
  ASSERT_GE(d.max_alert_level, 1);
  d = passing.update(1.0, own_north(), Mat6::Zero(), {}, nominal);
  ASSERT_EQ(d.threats.size(), 1u);  // 150 m ahead, still closing
  EXPECT_TRUE(d.threats[0].remembered);
  // Abeam, 300 m aside, opening -- but still inside the well-clear volume (DMOD 670.56 m): a
  // loss of well clear, which DAIDALUS keeps alerting on (issue 15), so it is kept.
  d = passing.update(5.0, own_north(), Mat6::Zero(), {}, nominal);
  ASSERT_EQ(d.threats.size(), 1u);
  EXPECT_GE(d.max_alert_level, 1);
  // 650 m behind (716 m away), opening, outside the volume: passed, forgotten (before the
  // 20 s hold).
  d = passing.update(17.0, own_north(), Mat6::Zero(), {}, nominal);
  EXPECT_TRUE(d.threats.empty());
}

TEST(AvoidanceLogic, LostThreatHoldFromYaml) {
  EXPECT_DOUBLE_EQ(load_avoidance_config(config::Config::from_string("lost_threat_hold_s: 12\n", "a.yaml")).lost_threat_hold_s, 12.0);
  EXPECT_DOUBLE_EQ(load_avoidance_config(config::Config::from_string("{}\n", "a.yaml")).lost_threat_hold_s, 20.0);
  EXPECT_THROW(load_avoidance_config(config::Config::from_string("lost_threat_hold_s: -1\n", "a.yaml")),
               config::ConfigError);
}

// The escape itself clears the alert (the flown velocity no longer conflicts) while the track
// is still there; then the track is lost. The threat stays remembered while the escape is
// flown, so the nominal path back is still checked against it and the escape is held. (The
// multi-process NRC_Intercept11 run: alert 0 at 121 s under the escape, track deleted at 122 s,
// released at 125 s towards the intruder.)
TEST(AvoidanceLogic, AThreatClearedByTheEscapeIsRememberedUntilTheNominalPathIsClear) {
  const autopilot::ReferenceSignals nominal{50, 0, 0};
  AvoidanceConfig cfg;
  AvoidanceLogic logic = escaping_head_on(cfg, nominal);
  AircraftKinematics east = own_north();
  east.velocity_ned_mps = Vec3(0, 50, 0);  // flying the escape, 90 deg right
  east.track_rad = core::kPi / 2;
  const Intruder threat{2, Vec3(5000, 0, -1000), Vec3(-50, 0, 0), Mat6::Identity() * 25.0, ""};
  Decision d;
  double t = 2.0;
  for (; t < 30 && (d = logic.update(t, east, Mat6::Zero(), {threat}, nominal)).max_alert_level > 0; t += 0.5) {
  }
  ASSERT_EQ(d.max_alert_level, 0) << "the escape did not clear the alert";
  ASSERT_TRUE(d.active);
  for (double t2 = t + 0.5; t2 < t + 15; t2 += 0.5) {
    d = logic.update(t2, east, Mat6::Zero(), {}, nominal);
    ASSERT_TRUE(d.active) << "released at " << t2 << " towards a lost threat: " << d.reason;
    ASSERT_EQ(d.threats.size(), 1u);
    EXPECT_TRUE(d.threats[0].remembered);
  }
}

// The terrain floor: an intruder 20 m above makes the descent the cheaper escape; 200 m above the
// ground with a 150 m floor, the descent that clears ZTHR (137 m) would fly through the floor, so
// it must climb, and a steep descent is not clear even with no intruder left.
TEST(Maneuver, TerrainFloorTurnsTheDescentIntoAClimb) {
  ManeuverConfig cfg;
  cfg.use_track = cfg.use_speed = false;
  cfg.combine = false;
  ManeuverPlanner p({}, cfg, non_coop());
  const std::vector<IntruderState> in = {{1, Vec3(8000, 0, -1020), Vec3(-50, 0, 0)}};
  const auto unknown = p.plan(own_north(), in);  // height above the ground unknown: no floor
  ASSERT_TRUE(unknown.found) << unknown.description;
  EXPECT_LT(unknown.reference.flight_path_rad, 0.0) << unknown.description;
  EXPECT_TRUE(std::isnan(unknown.prediction.min_height_agl_m));

  const auto low = p.plan(own_north(), in, nullptr, 200.0);
  ASSERT_TRUE(low.found) << low.description;
  EXPECT_GT(low.reference.flight_path_rad, 0.0) << low.description;
  EXPECT_GE(low.prediction.min_height_agl_m, 150.0);
  EXPECT_EQ(low.prediction.below_floor_s, 0.0);

  const auto dive = p.evaluate(own_north(), {50, -5 * core::kDegToRad, 0}, {}, 200.0);
  EXPECT_FALSE(dive.clear);
  EXPECT_GT(dive.below_floor_s, 60.0);  // 4.4 m/s down: the floor in ~12 s of 90 + 30
  EXPECT_LT(dive.min_height_agl_m, 0.0);
  EXPECT_TRUE(p.evaluate(own_north(), {50, -5 * core::kDegToRad, 0}, {}).clear);  // unknown: no floor
  // Already under the floor (a take-off, say): level flight is clear, a descent is not.
  EXPECT_TRUE(p.evaluate(own_north(), {50, 0, 0}, {}, 100.0).clear);
  EXPECT_FALSE(p.evaluate(own_north(), {50, -1 * core::kDegToRad, 0}, {}, 100.0).clear);
}

TEST(Maneuver, TerrainFloorKey) {
  const auto c = config::Config::from_string("m: {min_height_agl_m: 300}");
  EXPECT_EQ(load_maneuver_config(c.child("m")).min_height_agl_m, 300.0);
  EXPECT_EQ(load_maneuver_config(config::Config::from_string("m: {}").child("m")).min_height_agl_m, 150.0);
  EXPECT_THROW(load_maneuver_config(config::Config::from_string("m: {min_height_agl_m: -1}").child("m")),
               config::ConfigError);
}
