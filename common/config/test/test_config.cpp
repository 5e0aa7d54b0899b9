#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "dsaa/config/config.hpp"

using dsaa::config::Config;
using dsaa::config::ConfigError;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, TypedValuesAndDefaults) {
  const auto c = Config::from_string("radar:\n  range_sigma_m: 20\n  name: ka\n  fov_az_deg: 110\n", "r.yaml");
  const auto r = c.child("radar");
  EXPECT_DOUBLE_EQ(r.get<double>("range_sigma_m"), 20.0);
  EXPECT_EQ(r.get<std::string>("name"), "ka");
  EXPECT_NEAR(r.get_angle("fov_az_deg"), 110 * M_PI / 180, 1e-15);
  EXPECT_EQ(r.get<int>("missing", 7), 7);
}

TEST(Config, ErrorsNameFileKeyAndReason) {
  const auto c = Config::from_string("radar:\n  range_sigma_m: -3\n  rate_hz: abc\n  mode: x\n", "radar_sim.yaml");
  const auto r = c.child("radar");
  EXPECT_EQ(error_of([&] { r.get_positive("range_sigma_m"); }),
            "radar_sim.yaml: key 'radar.range_sigma_m': must be > 0 (got -3)");
  EXPECT_EQ(error_of([&] { r.get<double>("rate_hz"); }),
            "radar_sim.yaml: key 'radar.rate_hz': has the wrong type (got 'abc')");
  EXPECT_EQ(error_of([&] { r.get<double>("pd"); }), "radar_sim.yaml: key 'radar.pd': is required but missing");
  EXPECT_EQ(error_of([&] { r.get_enum("mode", {"a", "b"}); }),
            "radar_sim.yaml: key 'radar.mode': must be one of {a, b} (got 'x')");
  EXPECT_EQ(error_of([&] { r.get_range("range_sigma_m", 0, 10); }),
            "radar_sim.yaml: key 'radar.range_sigma_m': must be in [0, 10] (got -3)");
  EXPECT_EQ(error_of([&] { r.check_keys({"range_sigma_m", "rate_hz"}); }),
            "radar_sim.yaml: key 'radar.mode': unknown key (misspelt?)");
}

TEST(Config, AngleKeysNeedUnitSuffix) {
  const auto c = Config::from_string("a: 1\nb_rad: 0.5\n");
  EXPECT_NE(error_of([&] { c.get_angle("a"); }).find("must end in _deg or _rad"), std::string::npos);
  EXPECT_DOUBLE_EQ(c.get_angle("b_rad"), 0.5);
}

TEST(Config, ListsAndNumbers) {
  const auto c = Config::from_string("t: [1, 2.5, 3]\nitems:\n  - {x: 1}\n  - {x: 2}\nbad: [1, q]\n", "f.yaml");
  EXPECT_EQ(c.get_numbers("t"), (std::vector<double>{1, 2.5, 3}));
  const auto items = c.list("items");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[1].get<int>("x"), 2);
  EXPECT_EQ(error_of([&] { items[1].get<int>("y"); }), "f.yaml: key 'items[1].y': is required but missing");
  EXPECT_EQ(error_of([&] { c.get_numbers("bad"); }), "f.yaml: key 'bad': element 1 is not a number");
}

TEST(Config, FileErrors) {
  EXPECT_EQ(error_of([] { Config::load_file("/nonexistent/x.yaml"); }), "/nonexistent/x.yaml: cannot open file");
  const std::string p = ::testing::TempDir() + "/bad.yaml";
  std::ofstream(p) << "a: [1, 2\n";
  EXPECT_NE(error_of([&] { Config::load_file(p); }).find(p + ": YAML syntax error at line"), std::string::npos);
}

TEST(Config, OverridesSetDottedKeys) {
  auto c = Config::from_string("avoidance:\n  mode: auto\n  rate_hz: 10\nlist: [1]\n", "a.yaml");
  c.apply_overrides({"avoidance.mode=advisory", "avoidance.decision.trigger_level=3", "new_key={x: 2}"});
  EXPECT_EQ(c.child("avoidance").get<std::string>("mode"), "advisory");
  EXPECT_EQ(c.child("avoidance").get<int>("rate_hz"), 10);  // siblings untouched
  EXPECT_EQ(c.child("avoidance").child("decision").get<int>("trigger_level"), 3);
  EXPECT_EQ(c.child("new_key").get<int>("x"), 2);
  EXPECT_EQ(error_of([&] { c.apply_overrides({"avoidance.mode"}); }),
            "a.yaml: override 'avoidance.mode' is not KEY=VALUE");
  EXPECT_EQ(error_of([&] { c.set("list.x", "1"); }), "a.yaml: override 'list.x': 'list' is not a map");
  EXPECT_EQ(error_of([&] { c.set("a..b", "1"); }), "a.yaml: override key 'a..b' is not a dotted key path");
  EXPECT_NE(error_of([&] { c.set("a", "[1, 2"); }).find("value is not YAML"), std::string::npos);
}
