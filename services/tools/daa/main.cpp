// dsaa-daa --conf FILE(.conf|.yaml) --out FILE.csv [--alerter NAME] ENCOUNTER.daa
// Runs the DO-365 alerting (common/avoid) at every time step of a DAIDALUS encounter file and
// writes one CSV row per time step and intruder; a per-intruder summary goes to stderr.
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "dsaa/avoid/daa_alerting.hpp"
#include "dsaa/core/units.hpp"

namespace {

int usage(const char* why) {
  std::fprintf(stderr,
               "dsaa-daa: %s\nusage: dsaa-daa --conf FILE(.conf|.yaml) --out FILE.csv "
               "[--alerter NAME] ENCOUNTER.daa\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string conf, out, alerter, encounter;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= argc) return false;
      dst = argv[++i];
      return true;
    };
    if (a == "--conf") {
      if (!value(conf)) return usage("--conf needs a file");
    } else if (a == "--out") {
      if (!value(out)) return usage("--out needs a file");
    } else if (a == "--alerter") {
      if (!value(alerter)) return usage("--alerter needs a name");
    } else if (a == "-h" || a == "--help") {
      usage("help");
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (encounter.empty()) {
      encounter = a;
    } else {
      return usage("only one encounter file");
    }
  }
  if (conf.empty()) return usage("--conf is required");
  if (out.empty()) return usage("--out is required");
  if (encounter.empty()) return usage("an encounter .daa file is required");
  try {
    const dsaa::avoid::DaidalusConfig cfg = dsaa::avoid::load_alerting_config(conf);
    if (!alerter.empty()) cfg.alerter(alerter);  // fails early on an unknown name
    const dsaa::daa::DaaFile f = dsaa::daa::read_daa(encounter);
    if (f.aircraft.size() < 2) throw std::runtime_error(encounter + ": no intruder in the file");
    const auto rows = dsaa::avoid::run_alerting(f, cfg, alerter);
    std::ofstream os(out);
    if (!os) throw std::runtime_error(out + ": cannot open for writing");
    dsaa::avoid::write_alert_csv(os, rows);
    os.close();
    if (!os) throw std::runtime_error(out + ": write failed");
    for (const auto& s : dsaa::avoid::summarise(rows, cfg.params)) {
      std::fprintf(stderr,
                   "%s: ownship %s intruder %s: max alert %d, first alert L1 %.1f L2 %.1f "
                   "L3 %.1f s, min hsep %.1f m (vsep %.1f m) at %.1f s, %s\n",
                   encounter.c_str(), f.aircraft[0].name.c_str(), s.intruder.c_str(),
                   s.max_alert_level, s.first_alert_time_s[1], s.first_alert_time_s[2],
                   s.first_alert_time_s[3], s.min_hsep_m, s.vsep_at_min_hsep_m,
                   s.time_of_min_hsep_s, s.nmac ? "NMAC" : "no NMAC");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dsaa-daa: %s\n", e.what());
    return 1;
  }
  return 0;
}
