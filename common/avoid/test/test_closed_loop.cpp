#include "dsaa/avoid/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "dsaa/core/units.hpp"

using namespace dsaa;
using namespace dsaa::avoid;

namespace {

// Built-in encounters, written as .daa data (Euclidean: east, north, up in metres): two
// aircraft in straight flight, one row each per second for 160 s.
std::string straight_pair_daa(const Vec3& own_p0, const Vec3& own_v, const Vec3& intr_p0,
                              const Vec3& intr_v) {
  std::ostringstream os;
  os << "NAME sx sy sz vx vy vz time\n[none] [m] [m] [m] [m/s] [m/s] [m/s] [s]\n";
  auto row = [&](const char* name, const Vec3& p, const Vec3& v) {
    os << name << " " << p.x() << " " << p.y() << " " << p.z() << " " << v.x() << " " << v.y()
       << " " << v.z();
  };
  for (int t = 0; t <= 160; ++t) {
    row("own", own_p0 + t * own_v, own_v);
    os << " " << t << "\n";
    row("intruder", intr_p0 + t * intr_v, intr_v);
    os << " " << t << "\n";
  }
  return os.str();
}

// Head-on: own-ship north-bound at 50 m/s from the origin at 1000 m; intruder 8 km north,
// same altitude, south-bound at 50 m/s: collision at t = 80 s.
std::string head_on_daa() {
  return straight_pair_daa(Vec3(0, 0, 1000), Vec3(0, 50, 0), Vec3(0, 8000, 1000), Vec3(0, -50, 0));
}

// Crossing: intruder from the right (east), west-bound at 45 m/s, 20 m below, both at
// (0, 4000) at t = 80 s.
std::string crossing_daa() {
  return straight_pair_daa(Vec3(0, 0, 1000), Vec3(0, 50, 0), Vec3(3600, 4000, 980), Vec3(-45, 0, 0));
}

daa::DaaFile parse(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  return daa::parse_daa(in, name);
}

struct LoopSetup {
  DaidalusConfig alerting = read_daidalus_conf(std::string(DSAA_DEPLOY_DIR) +
                                               "/config/daidalus/DO_365B_no_SUM.conf");
  autopilot::AutopilotLimits limits;  // 25-80 m/s, 30 deg bank / 6 deg/s, 7.5 m/s climb
  AvoidanceConfig avoid;
};

void report(const std::string& name, const ClosedLoopResult& off, const ClosedLoopResult& on) {
  // Markdown row for docs/avoidance.md: miss distances off/on, outcome, command lead time.
  std::printf("| %s | %.0f / %.0f | %s | %.0f / %.0f | %.0f | %s | %d | %.1f | %s |\n",
              name.c_str(), off.min_hsep_m, off.vsep_at_min_hsep_m, off.nmac ? "NMAC" : "clear",
              on.min_hsep_m, on.vsep_at_min_hsep_m, on.min_distance_m,
              on.nmac ? "NMAC" : (on.well_clear_violated ? "no NMAC, WCV" : "well clear"),
              on.max_alert_level, off.time_of_min_hsep_s - on.first_command_time_s,
              on.first_maneuver.c_str());
}

}  // namespace

TEST(ClosedLoop, BuiltInHeadOn) {
  LoopSetup s;
  const auto f = parse(head_on_daa(), "head_on");
  ClosedLoopConfig off_cfg;
  off_cfg.avoidance = false;
  const auto off = run_closed_loop(f, s.alerting, s.limits, s.avoid, off_cfg);
  EXPECT_TRUE(off.nmac);
  EXPECT_NEAR(off.min_hsep_m, 0.0, 1e-6);
  EXPECT_NEAR(off.time_of_min_hsep_s, 80.0, 1e-6);
  const auto on = run_closed_loop(f, s.alerting, s.limits, s.avoid, ClosedLoopConfig{});
  report("built-in head-on", off, on);
  EXPECT_FALSE(on.nmac);
  EXPECT_GT(on.min_hsep_m, s.alerting.params.horizontal_nmac_m);
  EXPECT_FALSE(on.well_clear_violated);  // restored 2200 ft / 450 ft well clear
  EXPECT_GE(on.first_command_time_s, 0.0);
  EXPECT_GE(on.max_alert_level, 2);
}

TEST(ClosedLoop, BuiltInCrossing) {
  LoopSetup s;
  const auto f = parse(crossing_daa(), "crossing");
  ClosedLoopConfig off_cfg;
  off_cfg.avoidance = false;
  const auto off = run_closed_loop(f, s.alerting, s.limits, s.avoid, off_cfg);
  EXPECT_TRUE(off.nmac);
  EXPECT_NEAR(off.min_distance_m, 20.0, 1e-3);
  const auto on = run_closed_loop(f, s.alerting, s.limits, s.avoid, ClosedLoopConfig{});
  report("built-in crossing", off, on);
  EXPECT_FALSE(on.nmac);
  EXPECT_FALSE(on.well_clear_violated);
}

TEST(ClosedLoop, NrcIntercepts) {
  LoopSetup s;
  int nmac_files = 0, avoided = 0;
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(std::string(DSAA_SHARED_DATA) +
                                                           "/encounters/nrc"))
    if (e.path().extension() == ".daa") names.push_back(e.path().string());
  std::sort(names.begin(), names.end());
  for (const auto& path : names) {
    SCOPED_TRACE(path);
    const auto f = daa::read_daa(path);
    ClosedLoopConfig off_cfg;
    off_cfg.avoidance = false;
    const auto off = run_closed_loop(f, s.alerting, s.limits, s.avoid, off_cfg);
    if (!off.nmac) continue;
    ++nmac_files;
    const auto on = run_closed_loop(f, s.alerting, s.limits, s.avoid, ClosedLoopConfig{});
    report(std::filesystem::path(path).stem().string(), off, on);
    EXPECT_FALSE(on.nmac);
    EXPECT_GT(std::hypot(on.min_hsep_m / s.alerting.params.horizontal_nmac_m,
                         on.vsep_at_min_hsep_m / s.alerting.params.vertical_nmac_m), 1.0);
    avoided += on.nmac ? 0 : 1;
  }
  std::printf("NRC intercepts within NMAC from truth: %d, avoided: %d\n", nmac_files, avoided);
  EXPECT_GE(nmac_files, 5);
}
