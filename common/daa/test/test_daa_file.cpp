#include "dsaa/daa/daa_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "dsaa/core/units.hpp"

namespace fs = std::filesystem;
using namespace dsaa;
using daa::DaaError;
using daa::parse_daa;

namespace {

std::string nrc_dir() { return std::string(DSAA_SHARED_DATA) + "/encounters/nrc"; }

std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    parse_daa(in, "t.daa");
  } catch (const DaaError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DaaFile, EveryNrcFileParses) {
  int files = 0;
  for (const auto& e : fs::directory_iterator(nrc_dir())) {
    if (e.path().extension() != ".daa") continue;
    ++files;
    SCOPED_TRACE(e.path().string());
    const daa::DaaFile f = daa::read_daa(e.path().string());
    EXPECT_TRUE(f.geodetic);
    ASSERT_EQ(f.aircraft.size(), 2u);
    EXPECT_EQ(f.aircraft[0].name, "C-FYZV");  // first row of every NRC file
    for (const auto& a : f.aircraft) {
      ASSERT_GT(a.samples.size(), 10u);
      for (size_t i = 1; i < a.samples.size(); ++i)
        ASSERT_GT(a.samples[i].time_s, a.samples[i - 1].time_s);
      for (const auto& s : a.samples) {
        ASSERT_NEAR(s.lla.lat_rad, core::deg_to_rad(45.3), core::deg_to_rad(1.0));
        ASSERT_NEAR(s.lla.lon_rad, core::deg_to_rad(-75.4), core::deg_to_rad(1.0));
        ASSERT_LT(s.velocity_enu_mps.norm(), 150.0);
      }
    }
  }
  EXPECT_EQ(files, 20);
}

TEST(DaaFile, NrcFirstRowValuesInSi) {
  const auto f = daa::read_daa(nrc_dir() + "/NRC_Intercept1.daa");
  // "C-FYZV, 45.234728, -75.283930, 2041.596680, -30.621098, 18.932829, -0.394544 153066.600000"
  const auto& s = f.aircraft[0].samples.front();
  EXPECT_NEAR(s.lla.lat_rad, 45.234728 * core::kDegToRad, 1e-15);
  EXPECT_NEAR(s.lla.lon_rad, -75.283930 * core::kDegToRad, 1e-15);
  EXPECT_NEAR(s.lla.alt_m, 2041.596680 * 0.3048, 1e-9);
  EXPECT_NEAR(s.velocity_enu_mps.x(), -30.621098, 1e-12);
  EXPECT_NEAR(s.velocity_enu_mps.y(), 18.932829, 1e-12);
  EXPECT_NEAR(s.velocity_enu_mps.z(), -0.394544, 1e-12);
  EXPECT_NEAR(s.time_s, 153066.6, 1e-9);
  EXPECT_EQ(f.aircraft[1].name, "C-FPTP");
}

TEST(DaaFile, RoundTripWriteRead) {
  const auto f = daa::read_daa(nrc_dir() + "/NRC_Intercept2.daa");
  std::stringstream ss;
  daa::write_daa(ss, f);
  const auto g = parse_daa(ss, "roundtrip");
  ASSERT_EQ(g.aircraft.size(), f.aircraft.size());
  for (size_t i = 0; i < f.aircraft.size(); ++i) {
    ASSERT_EQ(g.aircraft[i].name, f.aircraft[i].name);
    ASSERT_EQ(g.aircraft[i].samples.size(), f.aircraft[i].samples.size());
    for (size_t k = 0; k < f.aircraft[i].samples.size(); ++k) {
      const auto& a = f.aircraft[i].samples[k];
      const auto& b = g.aircraft[i].samples[k];
      ASSERT_NEAR(a.lla.lat_rad, b.lla.lat_rad, 1e-14);
      ASSERT_NEAR(a.lla.lon_rad, b.lla.lon_rad, 1e-14);
      ASSERT_NEAR(a.lla.alt_m, b.lla.alt_m, 1e-9);
      ASSERT_NEAR((a.velocity_enu_mps - b.velocity_enu_mps).norm(), 0.0, 1e-12);
      ASSERT_EQ(a.time_s, b.time_s);
    }
  }
}

// Found by fuzz_daa (tests/fuzz, docs/fuzzing.md): the own-ship's first sample after an
// intruder's. Rows are written interleaved by time, so the intruder's row came first and the
// file read back with the intruder as the own-ship. write_daa now refuses such a file, naming
// both aircraft; with the own-ship first in time the round trip keeps it first.
TEST(DaaFile, WriteRefusesAnAircraftBeforeTheOwnShip) {
  std::istringstream in(
      "NAME lat lon alt trk gs vs t\n"
      "own 0 0 0 0 0 0 5\n"
      "o 0 0 0 0 0 0 0\n");
  const auto f = parse_daa(in, "late_own.daa");
  ASSERT_EQ(f.aircraft[0].name, "own");
  std::stringstream ss;
  try {
    daa::write_daa(ss, f);
    FAIL() << "written:\n" << ss.str();
  } catch (const DaaError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'o'"), std::string::npos) << what;
    EXPECT_NE(what.find("'own'"), std::string::npos) << what;
  }
  std::istringstream in2(
      "NAME lat lon alt trk gs vs t\n"
      "own 0 0 0 0 0 0 0\n"
      "o 0 0 0 0 0 0 5\n");
  std::stringstream ok;
  daa::write_daa(ok, parse_daa(in2, "own_first.daa"));
  EXPECT_EQ(parse_daa(ok, "again").aircraft[0].name, "own");
}

TEST(DaaFile, EuclideanRoundTripAndDefaultUnits) {
  // No units line: DAIDALUS defaults sx/sy nmi, sz ft, vx/vy knot, vz fpm, time s.
  std::istringstream in(
      "# a comment line\n"
      "\n"
      "NAME sx sy sz vx vy vz time\n"
      "own 0 0 10000 0 200 0 0   # trailing comment\n"
      "intr 5 -1 10500 -300 0 -600 0\n"
      "own 0 0.0555555555555556 10000 0 200 0 1\n");
  const auto f = parse_daa(in, "euc");
  EXPECT_FALSE(f.geodetic);
  ASSERT_EQ(f.aircraft.size(), 2u);
  const auto& i0 = f.aircraft[1].samples[0];
  EXPECT_NEAR(i0.position_enu_m.x(), 5 * 1852.0, 1e-9);
  EXPECT_NEAR(i0.position_enu_m.y(), -1852.0, 1e-9);
  EXPECT_NEAR(i0.position_enu_m.z(), 10500 * 0.3048, 1e-9);
  EXPECT_NEAR(i0.velocity_enu_mps.x(), -300 * 1852.0 / 3600.0, 1e-9);
  EXPECT_NEAR(i0.velocity_enu_mps.z(), -600 * 0.3048 / 60.0, 1e-12);
  std::stringstream ss;
  daa::write_daa(ss, f);
  const auto g = parse_daa(ss, "euc2");
  EXPECT_FALSE(g.geodetic);
  EXPECT_NEAR((g.aircraft[0].samples[1].position_enu_m - f.aircraft[0].samples[1].position_enu_m)
                  .norm(), 0.0, 1e-9);
  // Interpolation half way: north 0.5 * 0.0555... nmi.
  daa::DaaSample mid;
  ASSERT_TRUE(daa::state_at(f.aircraft[0], 0.5, mid));
  EXPECT_NEAR(mid.position_enu_m.y(), 0.5 * 0.0555555555555556 * 1852.0, 1e-6);
  EXPECT_FALSE(daa::state_at(f.aircraft[0], 1.5, mid));
  const core::Vec3 ned = daa::position_ned(i0, false, core::LocalNed{});
  EXPECT_NEAR(ned.x(), -1852.0, 1e-9);
  EXPECT_NEAR(ned.y(), 5 * 1852.0, 1e-9);
  EXPECT_NEAR(ned.z(), -10500 * 0.3048, 1e-9);
}

TEST(DaaFile, UnitsLineHonoured) {
  std::istringstream in(
      "NAME, lat, lon, alt, trk, gs, vs, time\n"
      "[none], [rad], [rad], [m], [deg], [kts], [ft/min], [min]\n"
      "A, 0.5, -1.0, 1000, 90, 100, 1000, 2\n");
  const auto f = parse_daa(in, "u");
  const auto& s = f.aircraft[0].samples[0];
  EXPECT_DOUBLE_EQ(s.lla.lat_rad, 0.5);
  EXPECT_DOUBLE_EQ(s.lla.lon_rad, -1.0);
  EXPECT_DOUBLE_EQ(s.lla.alt_m, 1000.0);
  // Track 90 deg = due east: vx = gs, vy = 0.
  EXPECT_NEAR(s.velocity_enu_mps.x(), 100 * 1852.0 / 3600.0, 1e-9);
  EXPECT_NEAR(s.velocity_enu_mps.y(), 0.0, 1e-9);
  EXPECT_NEAR(s.velocity_enu_mps.z(), 1000 * 0.3048 / 60.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.time_s, 120.0);
}

TEST(DaaFile, ParametersBeforeHeader) {
  std::istringstream in(
      "alerter = DWC_Phase_I\n"
      "NAME sx sy sz vx vy vz time\n"
      "[none] [m] [m] [m] [m/s] [m/s] [m/s] [s]\n"
      "A 0 0 0 1 0 0 0\n");
  const auto f = parse_daa(in, "p");
  EXPECT_EQ(f.parameters.at("alerter"), "DWC_Phase_I");
}

TEST(DaaFile, MalformedLinesNameFileLineAndReason) {
  const std::string h = "NAME sx sy sz vx vy vz time\n";
  EXPECT_EQ(error_of(h + "A 0 0 0 1 0 0\n"), "t.daa:2: expected 8 fields, got 7");
  EXPECT_EQ(error_of(h + "A 0 zero 0 1 0 0 0\n"),
            "t.daa:2: field 'sy' is not a finite number: 'zero'");
  EXPECT_EQ(error_of(h + "A 0 0 nan 1 0 0 0\n"),
            "t.daa:2: field 'sz' is not a finite number: 'nan'");
  EXPECT_EQ(error_of(h + "[none] [m] [m] [furlong] [m/s] [m/s] [m/s] [s]\n"),
            "t.daa:2: unknown unit '[furlong]' for column 'sz'");
  EXPECT_EQ(error_of(h + "[none] [m] [m] [s] [m/s] [m/s] [m/s] [s]\n"),
            "t.daa:2: unit '[s]' is not a length for column 'sz'");
  EXPECT_EQ(error_of(h + "\nA 0 0 0 1 0 0 1\n# c\nA 0 0 0 1 0 0 1\n"),
            "t.daa:5: time 1 s of 'A' is not after its previous sample at 1 s");
  EXPECT_EQ(error_of("NAME sx sy vx vy vz time\nA 0 0 0 0 0 0\n"),
            "t.daa:1: header needs all of sx, sy, sz");
  EXPECT_EQ(error_of("NAME lat lon alt sx sy sz vx vy vz time\n"),
            "t.daa:1: header mixes lat/lon/alt and sx/sy/sz columns");
  EXPECT_EQ(error_of("NAME sx sy sz time\n"),
            "t.daa:1: header has no velocity columns (vx vy vz or trk gs vs)");
  EXPECT_EQ(error_of("NAME lat lon alt vx vy vz time\nA 95 0 0 0 0 0 0\n"),
            "t.daa:2: latitude 95.000000 deg outside [-90, 90]");
  EXPECT_EQ(error_of("# only a comment\n"),
            "t.daa:1: no header line (expected e.g. 'NAME lat lon alt vx vy vz time')");
  EXPECT_EQ(error_of(h), "t.daa:1: no aircraft rows");
  EXPECT_THROW(daa::read_daa("/nonexistent/x.daa"), DaaError);
}

// DAIDALUS's uncertainty columns, with their units and defaults (nmi, ft, knot, fpm).
TEST(DaaFile, UncertaintyColumns) {
  using namespace dsaa::daa;
  std::istringstream in(
      "NAME sx sy sz vx vy vz time s_EW_std s_NS_std s_EN_std sz_std v_EW_std v_NS_std v_EN_std vz_std\n"
      "[none] [m] [m] [m] [m/s] [m/s] [m/s] [s] [nmi] [m] [m] [ft] [nmi/s] [knot] [m/s] [fpm]\n"
      "a 0 0 0 0 0 0 0 0.01 20 -5 100 0.001 2 -0.5 60\n"
      "a 0 0 0 0 0 0 1 0.03 20 -5 100 0.001 2 -0.5 60\n");
  const DaaFile f = parse_daa(in, "u.daa");
  ASSERT_TRUE(f.has_std);
  const auto& s = f.aircraft[0].samples[0].std;
  EXPECT_NEAR(s[0], 18.52, 1e-9);
  EXPECT_NEAR(s[2], -5, 1e-12);
  EXPECT_NEAR(s[3], 30.48, 1e-9);
  EXPECT_NEAR(s[4], 1.852, 1e-9);
  EXPECT_NEAR(s[5], 2 * 1852.0 / 3600, 1e-9);
  EXPECT_NEAR(s[7], 60 * 0.3048 / 60, 1e-9);
  DaaSample mid;
  ASSERT_TRUE(state_at(f.aircraft[0], 0.5, mid));
  EXPECT_NEAR(mid.std[0], 0.02 * 1852, 1e-9);
  std::istringstream bad("NAME sx sy sz vx vy vz time sz_std\na 0 0 0 0 0 0 0 -1\n");
  try {
    parse_daa(bad, "b.daa");
    FAIL();
  } catch (const DaaError& e) {
    EXPECT_EQ(std::string(e.what()), "b.daa:2: uncertainty sz_std is negative");
  }
  std::istringstream plain("NAME sx sy sz vx vy vz time\na 0 0 0 0 0 0 0\n");
  EXPECT_FALSE(parse_daa(plain, "p.daa").has_std);
}
