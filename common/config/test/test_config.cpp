#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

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
  EXPECT_EQ(error_of([] { Config::load_file("/nonexistent/x.yaml"); }),
            "/nonexistent/x.yaml: cannot open file (it does not exist)");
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

// Issue 14: what yaml-cpp loads silently is refused, with the file and the line.
TEST(Config, RepeatedKeysAreRefusedWithBothLines) {
  EXPECT_EQ(error_of([] { Config::from_string("radar:\n  port: 1\n  host: a\n  port: 2\n", "r.yaml"); }),
            "r.yaml: line 4: key 'radar.port' appears twice (first at line 2)");
  EXPECT_EQ(error_of([] { Config::from_string("a: 1\nb: 2\na: 3\n", "t.yaml"); }),
            "t.yaml: line 3: key 'a' appears twice (first at line 1)");
  EXPECT_NE(error_of([] { Config::from_string("l:\n  - {x: 1, x: 2}\n", "l.yaml"); }).find("key 'l[0].x' appears twice"),
            std::string::npos);
  // The same key in sibling maps, or in list elements, is fine.
  EXPECT_EQ(error_of([] { Config::from_string("a: {x: 1}\nb: {x: 2}\nl: [{x: 1}, {x: 2}]\n"); }), "");
  // Quoting does not make a second key.
  EXPECT_NE(error_of([] { Config::from_string("a: 1\n'a': 2\n"); }).find("appears twice"), std::string::npos);
}

TEST(Config, SecondDocumentsAndStructuredKeysAreRefused) {
  EXPECT_EQ(error_of([] { Config::from_string("a: 1\n---\nb: 2\n", "d.yaml"); }),
            "d.yaml: line 2: a second YAML document ('---'): a config file holds one");
  EXPECT_NE(error_of([] { Config::from_string("? [a, b]\n: 1\n", "k.yaml"); }).find("k.yaml: line 1: a list used as a key"),
            std::string::npos);
  EXPECT_NE(error_of([] { Config::from_string("x: &k a\n*k : 1\n", "k.yaml"); }).find("null or an alias"),
            std::string::npos);
  EXPECT_EQ(error_of([] { Config::from_string("- 1\n- 2\n", "s.yaml"); }),
            "s.yaml: the document must be a map of keys (it is a list)");
  EXPECT_EQ(error_of([] { Config::from_string("hello\n", "s.yaml"); }),
            "s.yaml: the document must be a map of keys (it is a single value)");
  EXPECT_EQ(error_of([] { Config::from_string("", "e.yaml"); }), "");  // an empty file: all defaults
}

TEST(Config, AFolderOrAHugeFileIsRefusedByName) {
  const std::string dir = ::testing::TempDir() + "/config_dir.yaml";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(error_of([&] { Config::load_file(dir); }), dir + ": is a folder, not a YAML file");
  EXPECT_EQ(error_of([] { Config::load_file("/dev/zero"); }), "/dev/zero: larger than 16 MiB: not a config file");
}

TEST(Config, IntegersAreReadExactly) {
  const auto c = Config::from_string(
      "port: 47100.5\nwhole: 47100.0\nsci: 1e3\nneg: -1\nbig: 70000\noct: 017\nhex: 0x10\nhuge: 1e20\n"
      "exact: 9007199254740993\nword: abc\nnan: .nan\ninf: .inf\n",
      "n.yaml");
  EXPECT_EQ(error_of([&] { c.get_int("port", 1, 65535); }), "n.yaml: key 'port': must be an integer (got '47100.5')");
  EXPECT_EQ(error_of([&] { c.get<uint16_t>("port"); }), "n.yaml: key 'port': must be an integer (got '47100.5')");
  EXPECT_EQ(error_of([&] { c.get<int>("port"); }), "n.yaml: key 'port': must be an integer (got '47100.5')");
  EXPECT_EQ(c.get_int("whole", 1, 65535), 47100);
  EXPECT_EQ(c.get<int>("sci"), 1000);
  EXPECT_EQ(error_of([&] { c.get<unsigned>("neg"); }), "n.yaml: key 'neg': must be an integer in [0, 4294967295] (got -1)");
  EXPECT_EQ(error_of([&] { c.get<uint16_t>("big"); }), "n.yaml: key 'big': must be an integer in [0, 65535] (got 70000)");
  EXPECT_EQ(error_of([&] { c.get<uint8_t>("big"); }), "n.yaml: key 'big': must be an integer in [0, 255] (got 70000)");
  EXPECT_EQ(error_of([&] { c.get_int("big", 1, 65535); }),
            "n.yaml: key 'big': must be an integer in [1, 65535] (got 70000)");
  EXPECT_EQ(c.get<int>("oct"), 17);  // decimal, as YAML 1.2 reads it (yaml-cpp alone says 15)
  EXPECT_EQ(c.get<int>("hex"), 16);
  EXPECT_EQ(error_of([&] { c.get<int64_t>("huge"); }), "n.yaml: key 'huge': must be an integer (got '1e20')");
  EXPECT_EQ(c.get<int64_t>("exact"), 9007199254740993);  // digits are read exactly, beyond 2^53
  EXPECT_EQ(error_of([&] { c.get_int("word", 0, 10); }), "n.yaml: key 'word': must be an integer (got 'abc')");
  EXPECT_EQ(error_of([&] { c.get<int>("nan"); }), "n.yaml: key 'nan': must be an integer (got '.nan')");
  EXPECT_EQ(error_of([&] { c.get<double>("nan"); }), "n.yaml: key 'nan': is not a number (NaN)");
  EXPECT_TRUE(std::isinf(c.get<double>("inf")));  // get_range and get_positive refuse it
  EXPECT_EQ(c.get_int("missing", 0, 10, 7), 7);
}

TEST(Config, UnreadKeysAreFoundAcrossChildren) {
  const auto c = Config::from_string("service: {name: x}\nradr: {port: 1}\ntopics: {plots: a, plot: b}\nradar: {}\n", "u.yaml");
  c.optional_child("service");
  c.optional_child("radar");
  const auto t = c.child("topics");
  (void)t.get<std::string>("plots", "dflt");
  (void)t.get<std::string>("status", "dflt");  // asked for, absent
  EXPECT_EQ(c.unread_keys(), (std::vector<std::string>{"radr"}));
  EXPECT_EQ(t.unread_keys(), (std::vector<std::string>{"plot"}));
  EXPECT_EQ(error_of([&] { c.check_all_read("radar"); }),
            "u.yaml: key 'radr': not read by radar (misspelt? here it reads radar, service, topics)");
  EXPECT_EQ(error_of([&] { t.check_all_read("radar"); }),
            "u.yaml: key 'topics.plot': not read by radar (misspelt? here it reads plots, status)");
  // check_keys declares keys known: they count as read.
  c.check_keys({"service", "radr", "topics", "radar"});
  EXPECT_TRUE(c.unread_keys().empty());
}

TEST(Config, OverrideValuesAreStrictToo) {
  auto c = Config::from_string("a: {b: 1}\n", "o.yaml");
  EXPECT_NE(error_of([&] { c.set("a.c", "{x: 1, x: 2}"); }).find("appears twice"), std::string::npos);
  c.set("a.c", "{x: 1, y: 2}");
  EXPECT_EQ(c.child("a").child("c").get<int>("y"), 2);
}
