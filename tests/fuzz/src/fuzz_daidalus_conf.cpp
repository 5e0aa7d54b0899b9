// libFuzzer target: the DAIDALUS alerting configuration reader (.conf), through its public entry
// point parse_daidalus_conf (dsaa/avoid/alerting.hpp on main; docs/avoidance.md).
//
// Input: the text of a .conf file. Checked: the reader either returns a configuration or throws
// AlertingConfigError naming the file (any other exception, a crash, leak or undefined
// behaviour is a finding); an accepted configuration passes validate(), names a default alerter
// it has, and every alerter's raw alert level is computable for a few encounter geometries.
#include <cctype>
#include <cstdint>
#include <cstdlib>

#include "fuzz_check.hpp"
#include <sstream>
#include <string>

#include "dsaa/avoid/alerting.hpp"

using namespace dsaa;


extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  avoid::DaidalusConfig c;
  try {
    c = avoid::parse_daidalus_conf(in, "fuzz.conf");
  } catch (const avoid::AlertingConfigError& e) {
    FUZZ_REQUIRE(std::string(e.what()).rfind("fuzz.conf", 0) == 0);
    return 0;
  }
  c.validate("fuzz.conf");  // a throw here is a finding: the reader returned an invalid config
  const avoid::Alerter& def = c.alerter(c.default_alerter);
  FUZZ_REQUIRE(def.most_severe() >= 1);
  // Relative position and velocity (intruder minus own-ship, NED, m and m/s).
  const core::Vec3 states[][2] = {{{3000, 0, 0}, {-100, 0, 0}},
                                  {{500, 200, -50}, {-60, -20, 5}},
                                  {{0, 0, 0}, {0, 0, 0}},
                                  {{-20000, 15000, 3000}, {150, -120, -10}}};
  for (const auto& a : c.alerters) {
    for (const auto& sv : states) {
      for (int current = 0; current <= a.most_severe(); ++current) {
        const int level = avoid::raw_alert_level(c, a, sv[0], sv[1], current);
        FUZZ_REQUIRE(level >= 0 && level <= a.most_severe());
      }
    }
  }
  return 0;
}
