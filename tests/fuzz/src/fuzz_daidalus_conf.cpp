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

namespace {

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// OPEN FINDING (docs/fuzzing.md "Open findings"; the reader is being rewritten): an
// `alerters` value that lists no name ("alerters = ,,") makes parse_daidalus_conf take
// front() of an empty vector (UBSan: reference binding to null pointer), common/avoid/src/
// alerting.cpp. Such inputs are skipped until the rewrite refuses them; remove this then.
bool lists_no_alerter(const std::string& text) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    line = trim(line.substr(0, line.find('#')));
    const auto eq = line.find('=');
    if (eq == std::string::npos || trim(line.substr(0, eq)) != "alerters") continue;
    std::string v = trim(line.substr(eq + 1));
    if (!v.empty() && v.back() == ']' && v.rfind('[') != std::string::npos) v = trim(v.substr(0, v.rfind('[')));
    if (!v.empty() && v.find_first_not_of(", \t\r\n\v\f") == std::string::npos) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (lists_no_alerter(text)) return 0;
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
