// libFuzzer target: YAML configuration loading (common/config, docs/configuration.md).
//
// Input: a YAML document, optionally followed by a NUL byte and `KEY=VALUE` override lines
// (the command line's --set). Checked: Config::from_string either returns or throws ConfigError
// naming the file; on every key of the document (walked to a bounded depth and node count, so
// aliases do not multiply the work) each typed reader either returns or throws ConfigError
// naming the file and the key; overrides, unread_keys and check_all_read behave the same way;
// a radar model section (the radar service's real reader) is read when present. Any other
// exception, a crash, leak, hang or undefined behaviour is a finding.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "fuzz_check.hpp"
#include <sstream>
#include <string>
#include <vector>

#include "dsaa/config/config.hpp"
#include "dsaa/radar/radar_model.hpp"

using dsaa::config::Config;
using dsaa::config::ConfigError;

namespace {


const std::string kFile = "fuzz.yaml";

bool names_file(const ConfigError& e) { return std::string(e.what()).rfind(kFile, 0) == 0; }

// Runs f; a ConfigError must name the file (and so the key, by construction of fail()).
template <class F>
void attempt(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    FUZZ_REQUIRE(names_file(e));
  }
}

// Every typed reader on every key would throw (and catch) a dozen ConfigErrors per key, which
// costs more than the parse; each key gets the structural readers and one typed reader, picked
// by its position, so every reader is still tried across the corpus.
struct Walk {
  int nodes = 0;
  unsigned pick = 0;
  void visit(const Config& c, int depth) {
    if (depth > 16 || ++nodes > 500 || !c.node().IsMap()) return;
    for (const std::string& k : c.keys()) {
      FUZZ_REQUIRE(c.has(k) == !c.node()[k].IsNull());  // has(): present and not null
      switch (pick++ % 12) {
        case 0: attempt([&] { (void)c.get<double>(k); }); break;
        case 1: attempt([&] { (void)c.get<int>(k); }); break;
        case 2: attempt([&] { (void)c.get<uint16_t>(k); }); break;
        case 3: attempt([&] { (void)c.get<int64_t>(k, 0); }); break;
        case 4: attempt([&] { (void)c.get<bool>(k); }); break;
        case 5: attempt([&] { (void)c.get<std::string>(k); }); break;
        case 6:
          attempt([&] {
            const double v = c.get_range(k, -1e6, 1e6);
            FUZZ_REQUIRE(v >= -1e6 && v <= 1e6);
          });
          break;
        case 7:
          attempt([&] {
            const int64_t v = c.get_int(k, -100000, 100000);
            FUZZ_REQUIRE(v >= -100000 && v <= 100000);
          });
          break;
        case 8: attempt([&] { FUZZ_REQUIRE(c.get_positive(k) > 0); }); break;
        case 9: attempt([&] { FUZZ_REQUIRE(std::isfinite(c.get_angle(k))); }); break;
        case 10: attempt([&] { (void)c.get_enum(k, {"off", "advisory", "auto"}); }); break;
        default:
          attempt([&] {
            for (double v : c.get_numbers(k)) FUZZ_REQUIRE(!std::isnan(v));
          });
      }
      const YAML::Node n = c.node()[k];
      if (n.IsMap()) attempt([&] { visit(c.child(k), depth + 1); });
      if (n.IsSequence()) {
        attempt([&] {
          for (const Config& e : c.list(k)) visit(e, depth + 1);
        });
      }
    }
    (void)c.unread_keys();
    attempt([&] { c.check_all_read("fuzz"); });
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  const size_t nul = in.find('\0');
  const std::string yaml = in.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string::npos) {
    std::istringstream rest(in.substr(nul + 1));
    for (std::string line; std::getline(rest, line) && overrides.size() < 8;) overrides.push_back(line);
  }

  std::optional<Config> c;
  attempt([&] { c.emplace(Config::from_string(yaml, kFile)); });
  if (!c) return 0;
  attempt([&] { c->apply_overrides(overrides); });
  attempt([&] { c->check_keys({"radar", "service", "dds", "topics", "health", "log"}); });
  Walk{}.visit(*c, 0);
  if (c->node().IsMap() && c->has("radar")) {
    attempt([&] { (void)dsaa::radar::RadarModelConfig::from_config(c->child("radar")); });
  }
  return 0;
}
