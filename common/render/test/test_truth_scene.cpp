// Simulation truth -> the sensors' scenes (the scene projector's and radar_sim's conversion, and
// the batch chain's): what the scenario publishes for an encounter, the renderer's scene and the
// radar's from it, and the errors naming a bad field.
#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/config/config.hpp"
#include "dsaa/render/truth_scene.hpp"
#include "dsaa/sim/radar_truth.hpp"

using namespace dsaa;

namespace {
sim::Encounter encounter(double ground_alt_m) {
  const auto c = config::Config::from_string(
      "encounter:\n  name: t\n  duration_s: 20\n  origin: {lat_deg: 45, lon_deg: 7, alt_m: 100}\n  ground_alt_m: " +
      std::to_string(ground_alt_m) +
      "\n  sun: {azimuth_deg: 90, elevation_deg: 30}\n"
      "  ownship:\n    name: OWN\n    type: vla\n    initial: {north_m: 0, east_m: 0, alt_m: 1100, speed_mps: 40, heading_deg: 0}\n"
      "  intruders:\n"
      "    - {name: A, type: airliner, initial: {north_m: 9000, east_m: 0, alt_m: 1150, speed_mps: 120, heading_deg: 180}}\n"
      "    - {name: H, type: helicopter, initial: {north_m: 3000, east_m: 500, alt_m: 1000, speed_mps: 30, heading_deg: 270}}\n");
  return sim::encounter_from_yaml(c);
}
}  // namespace

TEST(TruthScene, TheEncountersTruthGivesTheRenderersAndTheRadarsScenes) {
  const sim::Encounter e = encounter(250);
  sim::ScenarioEngine engine(e);
  const core::LocalNed frame(e.origin);
  const sim::Snapshot snap = engine.step(0.02);
  const sim::TruthSample t = sim::truth_sample(e, snap, frame);
  EXPECT_EQ(t.t_ns, 20'000'000);
  EXPECT_DOUBLE_EQ(t.ground_alt_m, 250);
  ASSERT_EQ(t.intruders.size(), 2u);
  EXPECT_EQ(t.intruders[0].type, sim::AircraftType::Airliner);
  // Geodetic altitude, as the scenario publishes it: 1100 m at the origin.
  EXPECT_NEAR(t.ownship.alt_m, 1100, 0.1);
  EXPECT_DOUBLE_EQ(t.origin_alt_m, 100);
  EXPECT_NEAR(t.height_agl_m(), 850, 0.1);
  {  // The height is the flat NED frame's: 20 km out, the geodetic altitude is 31 m higher.
    sim::TruthSample far = t;
    far.ownship.state.position_ned_m = {20000, 0, -1000};
    far.ownship.alt_m = frame.to_geodetic(far.ownship.state.position_ned_m).alt_m;
    EXPECT_NEAR(far.ownship.alt_m - 1100, 31.4, 0.5);
    EXPECT_DOUBLE_EQ(far.height_agl_m(), 100 + 1000 - 250);
  }

  render::Environment base;
  const render::Scene s = render::scene_from_truth(t, base);
  EXPECT_NEAR(s.pose.height_agl_m, 850, 0.1);
  EXPECT_NEAR(s.environment.sun.azimuth_ned_rad, core::deg_to_rad(90), 1e-12);
  EXPECT_NEAR(s.environment.sun.elevation_rad, core::deg_to_rad(30), 1e-12);
  ASSERT_EQ(s.intruders.size(), 2u);
  EXPECT_EQ(s.intruders[0].type, render::AircraftType::kB737_800);
  EXPECT_EQ(s.intruders[1].type, render::AircraftType::kBell205);
  EXPECT_EQ(s.intruders[1].id, static_cast<int>(t.intruders[1].id));
  EXPECT_EQ(s.intruders[0].position_ned_m, snap.intruders[0].position_ned_m);

  sim::RcsTable rcs;
  rcs.airliner_m2 = 77;
  rcs.helicopter_m2 = 7;
  uint64_t bad = 0;
  const auto r = sim::radar_scene(t, rcs, bad);
  ASSERT_TRUE(r);
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(r->time_ns, t.t_ns);
  EXPECT_NEAR(r->ownship.height_agl_m, 850, 0.1);
  ASSERT_EQ(r->targets.size(), 2u);
  EXPECT_DOUBLE_EQ(r->targets[0].rcs_m2, 77);
  EXPECT_DOUBLE_EQ(r->targets[1].rcs_m2, 7);
}

TEST(TruthScene, AircraftTypesMapToTheirAirframes) {
  EXPECT_EQ(render::aircraft_type(sim::AircraftType::Vla), render::AircraftType::kTecnamP92);
  EXPECT_EQ(render::aircraft_type(sim::AircraftType::Generic), render::AircraftType::kTecnamP92);
  EXPECT_EQ(render::aircraft_type(sim::AircraftType::Airliner), render::AircraftType::kB737_800);
  EXPECT_EQ(render::aircraft_type(sim::AircraftType::Helicopter), render::AircraftType::kBell205);
}

TEST(TruthScene, BadTruthIsNamed) {
  const sim::Encounter e = encounter(0);
  sim::ScenarioEngine engine(e);
  const sim::TruthSample good = sim::truth_sample(e, engine.step(0.02), core::LocalNed(e.origin));
  const render::Environment base;
  const auto what = [&](const sim::TruthSample& t) -> std::string {
    try {
      render::scene_from_truth(t, base);
    } catch (const std::invalid_argument& ex) {
      return ex.what();
    }
    return "";
  };
  sim::TruthSample t = good;
  t.ownship.state.roll_rad = NAN;
  EXPECT_NE(what(t).find("ownship pose"), std::string::npos) << what(t);
  uint64_t bad = 0;
  EXPECT_FALSE(sim::radar_scene(t, {}, bad));
  t = good;
  t.ground_alt_m = 2000;  // above the own-ship
  EXPECT_NE(what(t).find("below the ground height"), std::string::npos) << what(t);
  t = good;
  t.origin_alt_m = NAN;
  EXPECT_NE(what(t).find("origin height"), std::string::npos) << what(t);
  t = good;
  t.ground_alt_m = NAN;
  EXPECT_NE(what(t).find("ground height"), std::string::npos) << what(t);
  t = good;
  t.intruders[1].state.position_ned_m.x() = INFINITY;
  EXPECT_NE(what(t).find("intruder " + std::to_string(t.intruders[1].id)), std::string::npos) << what(t);
  // The radar leaves the bad intruder out and counts it.
  const auto r = sim::radar_scene(t, {}, bad);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->targets.size(), 1u);
  EXPECT_EQ(bad, 1u);
}

TEST(TruthScene, AServicesOwnGroundKeyIsRefusedNamingTheEncounters) {
  const auto c = config::Config::from_string("radar_sim: {ground_alt_m: 0, seed: 1}");
  try {
    sim::refuse_ground_key(c.child("radar_sim"), "ground_alt_m");
    FAIL() << "accepted";
  } catch (const config::ConfigError& ex) {
    const std::string w = ex.what();
    EXPECT_NE(w.find("radar_sim.ground_alt_m"), std::string::npos) << w;
    EXPECT_NE(w.find("encounter's ground_alt_m"), std::string::npos) << w;
  }
  EXPECT_NO_THROW(sim::refuse_ground_key(config::Config::from_string("p: {seed: 1}").child("p"), "ground_elevation_m"));
}
