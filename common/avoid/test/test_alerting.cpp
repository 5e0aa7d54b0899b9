#include "dsaa/avoid/alerting.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "dsaa/config/config.hpp"

using namespace dsaa::avoid;
using dsaa::core::Vec3;

namespace {
constexpr double kFt = 0.3048;
const std::string kConf = std::string(DSAA_DEPLOY_DIR) + "/config/daidalus/DO_365B_no_SUM.conf";

std::string conf_error(const std::string& text) {
  std::istringstream in(text);
  try {
    parse_daidalus_conf(in, "x.conf");
  } catch (const AlertingConfigError& e) {
    return e.what();
  }
  return "";
}

// DAIDALUS v2's own form: per-alerter detector names and the detector class.
const std::string kMinimal =
    "alerters = A\n"
    "A_alert_1_detector = det_1\n"
    "A_alert_1_alerting_time = 55 [s]\n"
    "A_load_core_detection_det_1 = gov.nasa.larcfm.ACCoRD.WCV_TAUMOD\n"
    "A_det_1_WCV_DTHR = 2200 [ft]\n"
    "A_det_1_WCV_ZTHR = 450 [ft]\n"
    "A_det_1_WCV_TTHR = 0 [s]\n";
const std::string kDaidalusDir = std::string(DSAA_SHARED_DATA) + "/daidalus/";
}  // namespace

TEST(Alerting, DeployConfMatchesBuiltIn) {
  const DaidalusConfig f = read_daidalus_conf(kConf);
  const DaidalusConfig b = default_daidalus_config();
  EXPECT_EQ(f.default_alerter, "DWC_Non_Coop");
  ASSERT_EQ(f.alerters.size(), b.alerters.size());
  for (size_t i = 0; i < b.alerters.size(); ++i) {
    EXPECT_EQ(f.alerters[i].name, b.alerters[i].name);
    ASSERT_EQ(f.alerters[i].levels.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
      const auto& lf = f.alerters[i].levels[k];
      const auto& lb = b.alerters[i].levels[k];
      EXPECT_EQ(lf.detector, lb.detector);
      EXPECT_DOUBLE_EQ(lf.alerting_time_s, lb.alerting_time_s);
      EXPECT_DOUBLE_EQ(lf.early_alerting_time_s, lb.early_alerting_time_s);
      EXPECT_EQ(lf.region, lb.region);
      const auto& tf = f.detector(lf.detector).table();
      const auto& tb = b.detector(lb.detector).table();
      EXPECT_NEAR(tf.dthr_m, tb.dthr_m, 1e-9);
      EXPECT_NEAR(tf.hmd_m, tb.hmd_m, 1e-9);
      EXPECT_NEAR(tf.zthr_m, tb.zthr_m, 1e-9);
      EXPECT_DOUBLE_EQ(tf.tthr_s, tb.tthr_s);
    }
  }
  // The non-cooperative DWC of the issue: HMD = DMOD = 2200 ft, ZTHR 450 ft, TAUMOD 0.
  const auto& nc = f.detector(f.alerter("DWC_Non_Coop").levels[1].detector).table();
  EXPECT_NEAR(nc.dthr_m, 670.56, 1e-9);
  EXPECT_NEAR(nc.hmd_m, 670.56, 1e-9);
  EXPECT_NEAR(nc.zthr_m, 137.16, 1e-9);
  EXPECT_EQ(nc.tthr_s, 0.0);
  EXPECT_NEAR(f.detector("DWC_Phase_I_det_2").table().dthr_m, 0.66 * 1852, 1e-9);
  EXPECT_DOUBLE_EQ(f.params.lookahead_time_s, 180);
  EXPECT_DOUBLE_EQ(f.params.hysteresis_time_s, b.params.hysteresis_time_s);
  EXPECT_DOUBLE_EQ(f.params.persistence_time_s, b.params.persistence_time_s);
  EXPECT_EQ(f.params.alerting_m, b.params.alerting_m);
  EXPECT_EQ(f.params.alerting_n, b.params.alerting_n);
  EXPECT_NEAR(f.params.horizontal_nmac_m, 152.4, 1e-9);
  EXPECT_NEAR(f.params.vertical_nmac_m, 30.48, 1e-9);
  EXPECT_TRUE(f.other_keys.count("turn_rate"));  // bands keys are kept, not used
}

TEST(Alerting, ConfUnitsAndDefaults) {
  std::istringstream in(kMinimal + "lookahead_time = 2 [min]\nalerting_m = 1\nalerting_n = 3\n");
  const DaidalusConfig c = parse_daidalus_conf(in, "m.conf");
  EXPECT_DOUBLE_EQ(c.params.lookahead_time_s, 120);
  EXPECT_EQ(c.default_alerter, "A");
  EXPECT_DOUBLE_EQ(c.alerters[0].levels[0].early_alerting_time_s, 55);  // defaults to alerting
  EXPECT_NEAR(c.detector("A_det_1").table().dthr_m, 670.56, 1e-9);
  EXPECT_NEAR(c.detector("A_det_1").table().hmd_m, 670.56, 1e-9);
}

TEST(Alerting, ConfErrorsNameLineAndReason) {
  EXPECT_EQ(conf_error("alerters A\n"), "x.conf:1: expected 'key = value [unit]', got 'alerters A'");
  EXPECT_EQ(conf_error(kMinimal + "lookahead_time = 3 [furlong]\n"),
            "x.conf:8: key 'lookahead_time': unknown unit '[furlong]'");
  EXPECT_EQ(conf_error(kMinimal + "lookahead_time = 3 [ft]\n"),
            "x.conf:8: key 'lookahead_time': unit '[ft]' is not a time");
  EXPECT_EQ(conf_error(kMinimal + "hysteresis_time = abc [s]\n"),
            "x.conf:8: key 'hysteresis_time': not a finite number: 'abc'");
  EXPECT_EQ(conf_error(kMinimal + "A_det_1_WCV_TTHR = 3 [s]\n"),
            "x.conf:8: key 'A_det_1_WCV_TTHR' repeated (first on line 7)");
  std::string bad_type = kMinimal;
  bad_type.replace(bad_type.find("WCV_TAUMOD"), 10, "WCV_HZ");
  EXPECT_EQ(conf_error(bad_type),
            "x.conf:4: key 'A_load_core_detection_det_1': detector class "
            "'gov.nasa.larcfm.ACCoRD.WCV_HZ' not supported (WCV_TAUMOD, WCV_TCPA, WCV_TAUMOD_SUM, "
            "CDCylinder, TCAS3D)");
  // A key nobody knows: an error naming its line; a DAIDALUS key DSAA does not use: accepted.
  EXPECT_EQ(conf_error(kMinimal + "turn_rate = 3 [deg/s]\nlookahead = 3 [s]\n"),
            "x.conf:9: unknown key 'lookahead' (neither a DAIDALUS v2 key nor a dsaa_ extra)");
  EXPECT_EQ(conf_error(kMinimal + "A_alert_1_spread_hdir = 10 [deg]\n"),
            "x.conf:8: key 'A_alert_1_spread_hdir': kinematic alerting (spread > 0) is not "
            "supported by DSAA; set it to 0");
  EXPECT_EQ(conf_error("alerters = A\n"), "x.conf:1: alerter 'A' has no 'A_alert_1_detector'");
  // Found by fuzz_daidalus_conf (tests/fuzz/daidalus_conf/found_no_alerter.conf): a list without
  // a name took front() of an empty vector.
  EXPECT_EQ(conf_error("# x\nalerters = ,,,\n"), "x.conf:2: key 'alerters': lists no alerter");
  EXPECT_EQ(conf_error(kMinimal + "A_alert_1_early_alerting_time = 20 [s]\n"),
            "x.conf: alerter 'A' level 1: early alerting time must be >= alerting time");
  EXPECT_EQ(conf_error(kMinimal + "dsaa_default_alerter = B\n"),
            "x.conf: default alerter 'B' is not among the alerters");
  EXPECT_THROW(read_daidalus_conf("/nonexistent.conf"), AlertingConfigError);
}

TEST(Alerting, YamlLayout) {
  const auto y = dsaa::config::Config::from_string(
      "lookahead_time_s: 120\n"
      "persistence_time_s: 2\n"
      "default_alerter: NC\n"
      "detectors:\n"
      "  - {id: d1, type: WCV_TAUMOD, dthr_ft: 2200, zthr_ft: 450, tthr_s: 0}\n"
      "  - {id: d2, type: WCV_TCPA, dthr_nmi: 0.66, hmd_nmi: 0.5, zthr_m: 137.16, tthr_s: 35}\n"
      "alerters:\n"
      "  - name: NC\n"
      "    levels:\n"
      "      - {detector: d1, alerting_time_s: 55, early_alerting_time_s: 110, region: MID}\n"
      "      - {detector: d2, alerting_time_s: 25, region: NEAR}\n",
      "a.yaml");
  const DaidalusConfig c = load_daidalus_yaml(y);
  EXPECT_DOUBLE_EQ(c.params.lookahead_time_s, 120);
  EXPECT_NEAR(c.detector("d1").table().dthr_m, 670.56, 1e-9);
  EXPECT_EQ(c.detector("d2").kind(), DetectorKind::kWcvTcpa);
  EXPECT_NEAR(c.detector("d2").table().hmd_m, 926, 1e-9);
  EXPECT_EQ(c.alerter("NC").levels[1].region, Region::kNear);
  EXPECT_DOUBLE_EQ(c.alerter("NC").levels[1].early_alerting_time_s, 25);
  const auto bad = dsaa::config::Config::from_string(
      "detectors:\n  - {id: d1, type: WCV_TAUMOD, dthr_ft: 2200, zthr_ft: 450, tthr_s: 0}\n"
      "alerters:\n  - name: NC\n    levels:\n      - {detector: d9, alerting_time_s: 55}\n",
      "b.yaml");
  try {
    load_daidalus_yaml(bad);
    FAIL();
  } catch (const dsaa::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown detector 'd9'"), std::string::npos) << e.what();
  }
}

TEST(Alerting, RawLevelsNonCoopHeadOn) {
  // Co-altitude head-on, closure 100 m/s, miss 0: violation entry at (R - 670.56)/100 s.
  const DaidalusConfig c = default_daidalus_config();
  const Alerter& nc = c.alerter("DWC_Non_Coop");
  const Vec3 v(-100, 0, 0);
  EXPECT_EQ(raw_alert_level(c, nc, Vec3(3000, 0, 0), v, 0), 3);  // 23.3 s <= 25
  EXPECT_EQ(raw_alert_level(c, nc, Vec3(5000, 0, 0), v, 0), 2);  // 43.3 s <= 55
  EXPECT_EQ(raw_alert_level(c, nc, Vec3(8000, 0, 0), v, 0), 0);  // 73.3 s > 55
  EXPECT_EQ(raw_alert_level(c, nc, Vec3(8000, 0, 0), v, 2), 2);  // held: 73.3 <= early 110
  EXPECT_EQ(raw_alert_level(c, nc, Vec3(4000, 0, 0), v, 3), 3);  // 33.3 <= early 55
  // 600 ft vertical offset: inside the preventive ZTHR 700 ft only.
  EXPECT_EQ(raw_alert_level(c, nc, Vec3(5000, 0, -600 * kFt), v, 0), 1);
  EXPECT_EQ(raw_alert_level(c, nc, Vec3(5000, 0, -800 * kFt), v, 0), 0);
}

// MofN.java: after a reset the window holds M copies of the first value (then N - M invalid
// entries), so the first raw level passes at once; the old window started empty (level 0).
TEST(Alerting, HysteresisMofNStartsWithMCopies) {
  AlertingParameters p;
  p.alerting_m = 2;
  p.alerting_n = 3;
  p.hysteresis_time_s = 5.0;
  AlertingHysteresis h(p);
  EXPECT_EQ(h.update(0.0, 2), 2);  // {2, -1, 2}: two >= 2
  EXPECT_EQ(h.update(1.0, 0), 0);  // {-1, 2, 0}
  EXPECT_EQ(h.update(2.0, 2), 2);  // {2, 0, 2}: two >= 2
  EXPECT_EQ(h.update(3.0, 1), 1);  // {0, 2, 1}: >= 2 once, >= 1 twice
  EXPECT_EQ(h.update(4.0, 0), 1);  // {2, 1, 0}
  EXPECT_EQ(h.update(5.0, 0), 0);  // {1, 0, 0}
}

// AlertingHysteresis.java: updates more than hysteresis_time apart reset the state, so
// hysteresis_time = 0 resets at every step (no persistence, no M of N memory). The old code
// read 0 as "never reset" and kept level 3 here.
TEST(Alerting, HysteresisTimeZeroClearsState) {
  AlertingParameters p;
  p.alerting_m = 2;
  p.alerting_n = 3;
  p.persistence_time_s = 4.0;
  p.hysteresis_time_s = 0.0;
  AlertingHysteresis h(p);
  EXPECT_EQ(h.update(0.0, 3), 3);
  EXPECT_EQ(h.update(1.0, 0), 0);
  EXPECT_EQ(h.update(2.0, 2), 2);
}

// AlertingHysteresis.java: the persistence timer starts when the level rises, not when it
// falls. Raised to 2 at 0 s, down to 1 at 4 s (persistence over), then the 1 is not held at
// 5 s: 5 s since the rise. The old code restarted the timer at the fall and held 1.
TEST(Alerting, PersistenceTimerRestartsOnlyOnRise) {
  AlertingParameters p;
  p.persistence_time_s = 4.0;
  p.hysteresis_time_s = 5.0;
  AlertingHysteresis h(p);
  EXPECT_EQ(h.update(0.0, 2), 2);
  EXPECT_EQ(h.update(2.0, 1), 2);  // held
  EXPECT_EQ(h.update(4.0, 1), 1);
  EXPECT_EQ(h.update(5.0, 0), 0);
  EXPECT_EQ(h.update(6.0, 3), 3);  // a rise restarts it
  EXPECT_EQ(h.update(9.0, 0), 3);
}

// Daidalus.java: the early alerting time applies to the level the intruder is at only. At
// 8 km head-on (entry in 73.3 s) an intruder at level 3 drops to 0: levels 2 and 1 use their
// 55 s alerting time. The old rule (early time for every level <= current) gave 2.
TEST(Alerting, EarlyAlertingTimeForCurrentLevelOnly) {
  const DaidalusConfig c = default_daidalus_config();
  const Alerter& nc = c.alerter("DWC_Non_Coop");
  const Vec3 v(-100, 0, 0);
  EXPECT_EQ(raw_alert_level(c, nc, Vec3(8000, 0, 0), v, 3), 0);
  EXPECT_EQ(raw_alert_level(c, nc, Vec3(8000, 0, 0), v, 2), 2);
  EXPECT_EQ(raw_alert_level(c, nc, Vec3(8000, 0, 0), v, 1), 1);
}

TEST(Alerting, HysteresisPersistenceAndReset) {
  AlertingParameters p;
  p.persistence_time_s = 4.0;
  p.hysteresis_time_s = 5.0;
  AlertingHysteresis h(p);
  EXPECT_EQ(h.update(0.0, 3), 3);
  EXPECT_EQ(h.update(1.0, 0), 3);  // kept: raised 1 s ago < 4 s
  EXPECT_EQ(h.update(3.9, 0), 3);
  EXPECT_EQ(h.update(4.0, 0), 0);  // 4 s after it was raised
  EXPECT_EQ(h.update(5.0, 2), 2);
  EXPECT_EQ(h.update(11.0, 0), 0);  // 6 s gap > hysteresis time: reset, raw level taken
  EXPECT_EQ(h.update(12.0, 2), 2);
  EXPECT_EQ(h.update(11.5, 0), 0);  // time went backwards: reset
  // Without persistence, the level follows the raw level.
  AlertingHysteresis plain;
  EXPECT_EQ(plain.update(0.0, 2), 2);
  EXPECT_EQ(plain.update(0.1, 0), 0);
}

// Every DAIDALUS v2.0.4 file loads as DAIDALUS wrote it.
TEST(Alerting, EveryDaidalusConfLoadsUnchanged) {
  for (const char* f : {"Buffered_DWC_SC_228_nom_a.conf", "Buffered_DWC_SC_228_nom_b.conf",
                        "CD3D.conf", "DO_365A_SUM.conf", "DO_365A_no_SUM.conf",
                        "DO_365B_SUM.conf", "DO_365B_no_SUM.conf", "TCAS3D.conf"}) {
    SCOPED_TRACE(f);
    const DaidalusConfig c = read_daidalus_conf(kDaidalusDir + f);
    EXPECT_FALSE(c.alerters.empty());
    EXPECT_TRUE(c.other_keys.count("turn_rate"));  // a DAIDALUS key DSAA does not use
    EXPECT_FALSE(c.other_keys.count("alerting_m"));
    EXPECT_NE(unused_keys_note(c, f).find("turn_rate"), std::string::npos);
  }
  const DaidalusConfig b = read_daidalus_conf(kDaidalusDir + "DO_365B_no_SUM.conf");
  EXPECT_EQ(b.default_alerter, "DWC_Phase_I");  // DAIDALUS: alerter 1 unless told otherwise
  ASSERT_EQ(b.alerters.size(), 3u);
  EXPECT_EQ(b.alerter("DWC_Non_Coop").levels[0].region, Region::kNone);
  EXPECT_EQ(b.params.alerting_n, 4);
  EXPECT_NEAR(b.detector("DWC_Phase_II_det_1").table().dthr_m, 1500 * kFt, 1e-9);
  const DaidalusConfig s = read_daidalus_conf(kDaidalusDir + "DO_365B_SUM.conf");
  EXPECT_EQ(s.detector("DWC_Non_Coop_SUM_det_2").kind(), DetectorKind::kWcvTaumodSum);
  EXPECT_DOUBLE_EQ(s.params.sum.h_pos_z_score, 1.5);
  EXPECT_DOUBLE_EQ(s.params.sum.h_vel_z_score_min, 0.5);
  EXPECT_DOUBLE_EQ(s.params.sum.h_vel_z_score_max, 1.0);
  EXPECT_NEAR(s.params.sum.h_vel_z_distance_m, 5 * 1852.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.params.sum.v_pos_z_score, 0.75);
  EXPECT_DOUBLE_EQ(s.params.sum.v_vel_z_score, 1.5);
  const DaidalusConfig cd = read_daidalus_conf(kDaidalusDir + "CD3D.conf");
  const Detector& cyl = cd.detector("CD3D_det_1");
  EXPECT_EQ(cyl.kind(), DetectorKind::kCdCylinder);
  EXPECT_NEAR(cyl.table().dthr_m, 5 * 1852.0, 1e-9);
  EXPECT_NEAR(cyl.table().zthr_m, 1000 * kFt, 1e-9);
  const DaidalusConfig t = read_daidalus_conf(kDaidalusDir + "TCAS3D.conf");
  const Detector& ta = t.detector("TCASII_det_1");
  EXPECT_EQ(ta.kind(), DetectorKind::kTcas3d);
  EXPECT_FALSE(ta.tcas_hmd_filter());
  EXPECT_TRUE(t.detector("TCASII_det_2").tcas_hmd_filter());
  ASSERT_EQ(ta.tcas_levels().size(), 8u);
  EXPECT_EQ(ta.tcas_sensitivity_level(500 * kFt), 2);
  EXPECT_EQ(ta.tcas_sensitivity_level(3000 * kFt), 4);
  EXPECT_EQ(ta.tcas_sensitivity_level(45000 * kFt), 8);
  EXPECT_DOUBLE_EQ(ta.tcas_levels()[3].table.tthr_s, 30.0);
  EXPECT_NEAR(ta.tcas_levels()[7].table.zthr_m, 1200 * kFt, 1e-9);
  const DaidalusConfig na = read_daidalus_conf(kDaidalusDir + "Buffered_DWC_SC_228_nom_a.conf");
  EXPECT_DOUBLE_EQ(na.detector("Buffered_DWC_Phase_I_det_1").table().tcoa_s, 20.0);
}

TEST(Alerting, LoadByExtension) {
  const std::string yaml = ::testing::TempDir() + "/alerting_by_ext.yaml";
  std::ofstream(yaml) << "alerting:\n  detectors:\n    - {id: d, type: WCV_TCPA, dthr_ft: 2200, "
                         "zthr_ft: 450, tthr_s: 20}\n  alerters:\n    - name: A\n      levels:\n"
                         "        - {detector: d, alerting_time_s: 40}\n";
  const DaidalusConfig y = load_alerting_config(yaml);
  EXPECT_EQ(y.default_alerter, "A");
  EXPECT_EQ(y.detector("d").kind(), DetectorKind::kWcvTcpa);
  EXPECT_EQ(load_alerting_config(kConf).default_alerter, "DWC_Non_Coop");
  EXPECT_THROW(load_alerting_config("/tmp/x.json"), AlertingConfigError);
}
