#include <gtest/gtest.h>

#include <filesystem>

#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/sim/encounter.hpp"
#include "dsaa/sim/engine.hpp"

using namespace dsaa;
using namespace dsaa::sim;

TEST(Encounter, BuiltinsLoadAndBehave) {
  for (const auto& n : builtin_encounter_names()) {
    const Encounter e = builtin_encounter(n);
    EXPECT_EQ(e.name, n);
    ASSERT_EQ(e.intruders.size(), 1u);
    EXPECT_DOUBLE_EQ(e.intruders[0].spec.wingspan_m, 9.3);
  }
  // Head-on: 4800 m apart, 80 m/s closure -> CPA at 60 s, 5 m vertical.
  const Encounter h = builtin_encounter("head_on");
  const auto o = h.ownship.trajectory->at(60), i = h.intruders[0].trajectory->at(60);
  EXPECT_NEAR((o.position_ned_m - i.position_ned_m).head<2>().norm(), 0.0, 0.5);
  EXPECT_NEAR(o.position_ned_m.z() - i.position_ned_m.z(), 5.0, 1e-6);
  // Chasing: the intruder opens the range at 3 m/s.
  const Encounter c = builtin_encounter("chasing");
  const double r0 = (c.ownship.trajectory->at(0).position_ned_m - c.intruders[0].trajectory->at(0).position_ned_m).norm();
  const double r1 = (c.ownship.trajectory->at(100).position_ned_m - c.intruders[0].trajectory->at(100).position_ned_m).norm();
  EXPECT_NEAR(r1 - r0, 300.0, 1.0);
  EXPECT_THROW(builtin_encounter("nope"), std::invalid_argument);
}

TEST(Encounter, YamlErrorsNameKey) {
  const auto bad = config::Config::from_string(R"(encounter:
  name: x
  duration_s: 10
  origin: {lat_deg: 41, lon_deg: 14}
  ownship: {initial: {alt_m: 900, speed_mps: 40, heading_deg: 0}}
  intruders:
    - {type: jet, initial: {alt_m: 900, speed_mps: 40, heading_deg: 0}}
)", "e.yaml");
  try {
    encounter_from_yaml(bad);
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("e.yaml: key 'encounter.intruders[0].type': must be one of"), std::string::npos) << e.what();
  }
}

TEST(Encounter, NrcDaaFilesLoad) {
  const std::string dir = std::string(DSAA_SHARED_DATA) + "/encounters/nrc";
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    if (f.path().extension() != ".daa") continue;
    const Encounter e = load_encounter(f.path().string());
    EXPECT_GT(e.duration_s, 10.0) << f.path();
    ASSERT_GE(e.intruders.size(), 1u);
    // Own-ship starts at the origin horizontally; altitudes are a few hundred metres.
    const auto o = e.ownship.trajectory->at(0);
    EXPECT_LT(o.position_ned_m.head<2>().norm(), 1e-6);
    EXPECT_GT(-o.position_ned_m.z(), 100.0);
    // Hermite interpolation between 10 Hz samples stays continuous.
    const auto a = e.intruders[0].trajectory->at(5.0), b = e.intruders[0].trajectory->at(5.02);
    EXPECT_LT((a.position_ned_m - b.position_ned_m).norm(), 0.02 * 150);
    ++n;
  }
  EXPECT_EQ(n, 20);
}

TEST(Engine, OwnshipFollowsCommandsThenResumes) {
  ScenarioEngine eng(builtin_encounter("head_on"));
  for (int i = 0; i < 100; ++i) eng.step(0.1);  // 10 s
  EXPECT_FALSE(eng.on_autopilot());
  const auto before = eng.snapshot().ownship;
  eng.command({40.0, 0.0, core::deg_to_rad(60)});  // turn right to 060
  for (int i = 0; i < 300; ++i) eng.step(0.1);
  const auto after = eng.snapshot().ownship;
  EXPECT_TRUE(eng.on_autopilot());
  EXPECT_NEAR(core::rad_to_deg(after.heading_rad), 60.0, 0.5);
  EXPECT_GT(after.position_ned_m.y(), before.position_ned_m.y() + 500);
  eng.release();
  for (int i = 0; i < 300; ++i) eng.step(0.1);
  EXPECT_NEAR(core::angle_diff(eng.snapshot().ownship.heading_rad, 0.0), 0.0, core::deg_to_rad(1));
}

// The RCS table: one loader for radar_sim and the batch chain.
TEST(Encounter, RcsTableByAircraftTypeWithDefaultsAndStrictKeys) {
  const sim::RcsTable d;
  EXPECT_DOUBLE_EQ(d.of(sim::AircraftType::Vla), 1);
  EXPECT_DOUBLE_EQ(d.of(sim::AircraftType::Airliner), 100);
  EXPECT_DOUBLE_EQ(d.of(sim::AircraftType::Helicopter), 10);
  EXPECT_DOUBLE_EQ(d.of(sim::AircraftType::Generic), 2);
  const auto t = sim::load_rcs_table(config::Config::from_string("vla: 0.5\nhelicopter: 8\n"));
  EXPECT_DOUBLE_EQ(t.of(sim::AircraftType::Vla), 0.5);
  EXPECT_DOUBLE_EQ(t.of(sim::AircraftType::Helicopter), 8);
  EXPECT_DOUBLE_EQ(t.of(sim::AircraftType::Airliner), 100);
  EXPECT_THROW(sim::load_rcs_table(config::Config::from_string("glider: 0.3\n")), config::ConfigError);
  EXPECT_THROW(sim::load_rcs_table(config::Config::from_string("vla: -1\n")), config::ConfigError);
}
