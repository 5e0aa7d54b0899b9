#include "dsaa/avoid/daa_alerting.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

using namespace dsaa;
using namespace dsaa::avoid;

namespace {
// Euclidean head-on: own-ship east-bound... here north-bound at 50 m/s from the origin,
// intruder 6 km north, 100 m east, 200 ft above, south-bound at 50 m/s, 1 s steps.
daa::DaaFile head_on_file() {
  std::ostringstream os;
  os << "NAME sx sy sz vx vy vz time\n[none] [m] [m] [ft] [m/s] [m/s] [m/s] [s]\n";
  for (int t = 0; t <= 80; ++t) {
    os << "own 0 " << 50 * t << " 1000 0 50 0 " << t << "\n";
    os << "bad 100 " << 6000 - 50 * t << " 1200 0 -50 0 " << t << "\n";
  }
  std::istringstream in(os.str());
  return daa::parse_daa(in, "head_on");
}
}  // namespace

TEST(DaaAlerting, HeaderVerbatim) {
  std::ostringstream os;
  write_alert_csv(os, {});
  EXPECT_EQ(os.str(),
            "time_s,ownship,intruder,alerter,alert_level,time_to_violation_s,hsep_m,vsep_m,"
            "hclosure_mps,vclosure_mps,hmd_m,vmd_m,tcpa_s,dcpa_m,taumod_s\n");
}

TEST(DaaAlerting, HeadOnRowsHandComputed) {
  DaidalusConfig cfg = default_daidalus_config();
  cfg.params.alerting_m = cfg.params.alerting_n = 0;  // raw levels for the hand check
  cfg.params.persistence_time_s = 0;
  const auto rows = run_alerting(head_on_file(), cfg);
  ASSERT_EQ(rows.size(), 81u);
  // t = 0: range 6000 m along north, closure 100 m/s, tcpa 60 s, dcpa 100 m, vsep 200 ft.
  const ThreatAssessment& a0 = rows[0].a;
  EXPECT_EQ(rows[0].ownship, "own");
  EXPECT_EQ(rows[0].intruder, "bad");
  EXPECT_EQ(a0.alerter, "DWC_Non_Coop");
  EXPECT_NEAR(a0.hsep_m, std::hypot(6000.0, 100.0), 1e-6);
  EXPECT_NEAR(a0.vsep_m, 200 * 0.3048, 1e-9);
  EXPECT_NEAR(a0.hclosure_mps, 100.0, 1e-9);
  EXPECT_NEAR(a0.vclosure_mps, 0.0, 1e-12);
  EXPECT_NEAR(a0.tcpa_s, 60.0, 1e-9);
  EXPECT_NEAR(a0.dcpa_m, 100.0, 1e-6);
  EXPECT_NEAR(a0.hmd_m, 100.0, 1e-6);
  EXPECT_NEAR(a0.vmd_m, 200 * 0.3048, 1e-9);
  // taumod with DMOD 670.56: (670.56^2 - |s|^2) / (s.v), s.v = -600000.
  EXPECT_NEAR(*a0.taumod_s, (670.56 * 670.56 - (6000.0 * 6000 + 100 * 100)) / -600000.0, 1e-9);
  // Entry in the 2200 ft cylinder: along-track 663.06 m -> (6000 - 663.06) / 100 = 53.37 s.
  const double x = std::sqrt(670.56 * 670.56 - 100.0 * 100);
  ASSERT_TRUE(a0.time_to_violation_s.has_value());
  EXPECT_NEAR(*a0.time_to_violation_s, (6000 - x) / 100, 1e-6);
  // Levels: corrective (55 s) from t = 0, warning (25 s) from t >= 53.37 - 25 = 28.37 s.
  EXPECT_EQ(rows[0].a.alert_level, 2);
  EXPECT_EQ(rows[28].a.alert_level, 2);
  EXPECT_EQ(rows[29].a.alert_level, 3);
  // After the pass (t = 67 s) the intruder is behind and diverging: level 0, no taumod.
  EXPECT_EQ(rows[67].a.alert_level, 0);
  EXPECT_FALSE(rows[67].a.taumod_s.has_value());
  EXPECT_FALSE(rows[67].a.time_to_violation_s.has_value());
  std::ostringstream os;
  write_alert_csv(os, {rows[67]});
  EXPECT_NE(os.str().find(",0,,"), std::string::npos);  // empty time to violation
  EXPECT_EQ(os.str().back(), '\n');
  const auto s = summarise(rows, cfg.params);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].max_alert_level, 3);
  EXPECT_NEAR(s[0].min_hsep_m, 100.0, 1e-6);  // at t = 60 s exactly
  EXPECT_FALSE(s[0].nmac);                    // 200 ft vertical > 100 ft
}

TEST(DaaAlerting, EveryNrcFileRuns) {
  const DaidalusConfig cfg = read_daidalus_conf(std::string(DSAA_DEPLOY_DIR) +
                                                "/config/daidalus/DO_365B_no_SUM.conf");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(DSAA_SHARED_DATA) +
                                                           "/encounters/nrc")) {
    if (e.path().extension() != ".daa") continue;
    ++files;
    SCOPED_TRACE(e.path().string());
    const auto f = daa::read_daa(e.path().string());
    const auto rows = run_alerting(f, cfg);
    ASSERT_EQ(rows.size(), f.aircraft[0].samples.size());  // both aircraft at every time
    // Every NRC file is an intercept: it reaches the warning level before the closest point.
    const auto s = summarise(rows, cfg.params);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].max_alert_level, 3);
    EXPECT_LT(s[0].first_alert_time_s[3], s[0].time_of_min_hsep_s);
    EXPECT_LT(s[0].first_alert_time_s[2], s[0].first_alert_time_s[3]);
    for (const auto& r : rows) {
      ASSERT_GE(r.a.alert_level, 0);
      ASSERT_LE(r.a.alert_level, 3);
      ASSERT_LE(r.a.hmd_m, r.a.hsep_m + 1e-6);  // the miss distance never exceeds separation
    }
  }
  EXPECT_EQ(files, 20);
}

namespace {
daa::DaaFile geodetic_pair(double dlon_deg, bool with_std) {
  std::ostringstream os;
  os << "NAME lat lon alt vx vy vz time s_EW_std s_NS_std s_EN_std sz_std v_EW_std v_NS_std "
        "v_EN_std vz_std\n"
     << "[none] [deg] [deg] [m] [m/s] [m/s] [m/s] [s] [m] [m] [m] [m] [m/s] [m/s] [m/s] [m/s]\n";
  const char* sd = with_std ? " 30 30 0 10 3 3 0 1\n" : " 0 0 0 0 0 0 0 0\n";
  for (int t = 0; t <= 60; ++t) {
    os << "own 45 " << -75.0 + 1e-5 * 0 << " 600 0 0 0 " << t << sd;
    os << "intr 45 " << -75.0 + dlon_deg << " 600 0 0 0 " << t << sd;
  }
  std::istringstream in(os.str());
  return daa::parse_daa(in, "pair");
}
}  // namespace

// DAIDALUS projects geodetic states on its spherical earth (ENUProjection.java, R = 6366707 m):
// same latitude, 0.1 deg of longitude apart -> east = R cos(lat) sin(dlon). The old frame
// (WGS-84 tangent plane) was 0.35 % longer east-west at 45 deg.
TEST(DaaAlerting, GeodeticInputUsesDaidalusSphericalProjection) {
  const auto f = geodetic_pair(0.1, false);
  const auto r = relative_state_at(f, 1, 0.0);
  ASSERT_TRUE(r);
  const double lat = 45 * M_PI / 180, dlon = 0.1 * M_PI / 180;
  EXPECT_NEAR(r->position_ned_m.y(), daa::kDaidalusEarthRadiusM * std::cos(lat) * std::sin(dlon), 1e-6);
  EXPECT_NEAR(r->position_ned_m.x(),
              daa::kDaidalusEarthRadiusM * std::sin(lat) * std::cos(lat) * (1 - std::cos(dlon)), 1e-6);
  EXPECT_NEAR(r->position_ned_m.z(), 0.0, 1e-9);
  EXPECT_NEAR(r->own_altitude_m, 600.0, 1e-9);
  const auto w = relative_state_at(f, 1, 0.0, Projection::kWgs84Tangent);
  ASSERT_TRUE(w);
  EXPECT_GT(w->position_ned_m.y() / r->position_ned_m.y(), 1.003);
  // A velocity due east at the intruder projects (nearly) due east in the own-ship's plane.
  const Vec3 pv = daa::project_velocity_spherical_ned(f.aircraft[0].samples[0].lla,
                                                      f.aircraft[1].samples[0].lla, Vec3(100, 0, 1));
  EXPECT_NEAR(pv.y(), 100.0, 0.01);
  EXPECT_NEAR(pv.z(), -1.0, 1e-9);
}

// DO-365B SUM from the .daa std columns: with DO_365B_SUM.conf an intruder that is nominally
// clear (stationary, 2300 ft apart > DMOD 2200 ft) alerts once its positions are uncertain.
TEST(DaaAlerting, StdColumnsDriveSum) {
  const DaidalusConfig sum = read_daidalus_conf(std::string(DSAA_SHARED_DATA) +
                                                "/daidalus/DO_365B_SUM.conf");
  const double dlon = 2300 * 0.3048 / (daa::kDaidalusEarthRadiusM * std::cos(M_PI / 4)) * 180 / M_PI;
  const auto plain = run_alerting(geodetic_pair(dlon, false), sum, "DWC_Non_Coop_SUM");
  const auto uncertain = run_alerting(geodetic_pair(dlon, true), sum, "DWC_Non_Coop_SUM");
  ASSERT_EQ(plain.size(), uncertain.size());
  EXPECT_EQ(plain.back().a.alert_level, 0);
  EXPECT_EQ(uncertain.back().a.alert_level, 3);
  // 1.5 x (30 + 30) m of horizontal position error, 0.75 x (10 + 10) m vertically.
  EXPECT_NEAR(uncertain.back().a.sum.s_err_m, 90.0, 1e-6);
  EXPECT_NEAR(uncertain.back().a.sum.sz_err_m, 15.0, 1e-9);
  // Range 701 m - 90 m of a 5 nmi velocity z-distance: z = 1 - 0.5 * 611/9260.
  EXPECT_NEAR(uncertain.back().a.sum.v_err_mps, 6 * (1 - 0.5 * (701.04 - 90) / 9260), 1e-3);
}
