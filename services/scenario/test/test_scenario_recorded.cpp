// The scenario service flying a recorded .daa encounter (NRC_Intercept9, Bell 205 own-ship) as
// a process over DDS: the own-ship truth it publishes follows the record (position at the
// record's sample times) and its attitude is the bank-to-turn attitude of the recorded
// velocities. Until session 4 the published roll whipped +-45 deg from one record sample to
// the next (the position spline differentiated twice; docs/batch.md).
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <vector>

#include "dsaa/core/units.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/sim/encounter.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

TEST(ScenarioRecorded, PublishesTheRecordWithASteadyAttitude) {
  const std::string daa = std::string(DSAA_SHARED_DATA) + "/encounters/nrc/NRC_Intercept9.daa";
  const std::string dir = itest::scratch_dir("scenario_recorded");
  const int domain = itest::unique_domain(71);
  const auto cfg = itest::patched_config("scenario", dir, {{"scenario.encounter", daa}, {"scenario.time_scale", "20.0"},
                                                           {"scenario.start_delay_s", "1.0"},
                                                           {"scenario.exit_when_finished", "false"}});
  runtime::Participant probe("probe", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml", "dsaa_participant", {},
                             runtime::security_from_env("harness"));
  std::mutex m;
  std::vector<msg::SimTruth> truth;
  auto reader = probe.reader<msg::SimTruthPubSubType>("dsaa/sim/truth", "truth", [&](const msg::SimTruth& t, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m);
    truth.push_back(t);
  });
  auto p = itest::start_service("scenario", cfg, domain, dir);
  const bool done = itest::wait_until([&] {
    std::lock_guard<std::mutex> l(m);
    return !truth.empty() && truth.back().sim_time_s() > 150.0;
  }, 60s);
  ASSERT_TRUE(p.running()) << itest::tail(dir + "/scenario.log");
  ASSERT_TRUE(done) << "no truth up to 150 s of the encounter\n" << itest::tail(dir + "/scenario.log");
  p.stop();

  const sim::Encounter rec = sim::load_encounter(daa);
  std::lock_guard<std::mutex> l(m);
  double max_roll = 0, max_pos_err = 0;
  int checked = 0;
  for (const auto& t : truth) {
    const double ts = t.sim_time_s();
    if (ts <= 0 || ts > 150) continue;
    const auto& o = t.ownship();
    ASSERT_TRUE(std::isfinite(o.roll_rad()) && std::isfinite(o.pitch_rad()));
    max_roll = std::max(max_roll, std::abs(o.roll_rad()));
    const auto k = rec.ownship.trajectory->at(ts);
    const core::Vec3 pos(o.position_ned_m().x(), o.position_ned_m().y(), o.position_ned_m().z());
    max_pos_err = std::max(max_pos_err, (pos - k.position_ned_m).norm());
    ++checked;
  }
  EXPECT_GE(checked, 200);
  // The record's own-ship flies nearly straight at 41-53 m/s: its bank from the recorded
  // velocities stays within about 10 deg (docs/scenarios.md); the old interpolation reached 45.
  EXPECT_LT(core::rad_to_deg(max_roll), 15.0);
  EXPECT_LT(max_pos_err, 0.01) << "the service does not fly the record";
  std::printf("%d truth samples, max |roll| %.1f deg, max position error %.4f m\n", checked,
              core::rad_to_deg(max_roll), max_pos_err);
}
