// libFuzzer target: the DAIDALUS encounter reader (.daa, common/daa).
//
// Input: the text of a .daa file. Checked: parse_daa either returns or throws DaaError naming
// the file and line (any other exception, a crash, leak or undefined behaviour is a finding);
// an accepted file has at least one aircraft, every value finite, times strictly ascending per
// aircraft; it survives write_daa -> parse_daa with the same aircraft, times and values (to
// rounding); all_times, state_at and position_ned work on it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "fuzz_check.hpp"
#include <sstream>
#include <string>

#include "dsaa/daa/daa_file.hpp"

using namespace dsaa;

namespace {

bool close(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::max(std::abs(a), std::abs(b))); }
bool finite(const core::Vec3& v) { return v.allFinite(); }

void check_accepted(const daa::DaaFile& f) {
  FUZZ_REQUIRE(!f.aircraft.empty());
  for (const auto& t : f.aircraft) {
    FUZZ_REQUIRE(!t.samples.empty());
    for (size_t i = 0; i < t.samples.size(); ++i) {
      const auto& s = t.samples[i];
      FUZZ_REQUIRE(std::isfinite(s.time_s) && finite(s.velocity_enu_mps));
      if (f.geodetic) {
        FUZZ_REQUIRE(std::isfinite(s.lla.lat_rad) && std::isfinite(s.lla.lon_rad) && std::isfinite(s.lla.alt_m));
      } else {
        FUZZ_REQUIRE(finite(s.position_enu_m));
      }
      if (i) FUZZ_REQUIRE(s.time_s > t.samples[i - 1].time_s);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  daa::DaaFile f;
  try {
    f = daa::parse_daa(in, "fuzz.daa");
  } catch (const daa::DaaError& e) {
    FUZZ_REQUIRE(std::string(e.what()).rfind("fuzz.daa:", 0) == 0);
    return 0;
  }
  check_accepted(f);

  // Round trip. The own-ship stays first; the others may come back in another order (rows are
  // interleaved by time), so they are matched by name (a name is one aircraft).
  std::ostringstream out;
  try {
    daa::write_daa(out, f);
  } catch (const daa::DaaError&) {
    bool earlier = false;  // refused only when an aircraft starts before the own-ship
    for (const auto& t : f.aircraft) earlier |= t.samples.front().time_s < f.aircraft[0].samples.front().time_s;
    FUZZ_REQUIRE(earlier);
    return 0;
  }
  std::istringstream back_in(out.str());
  const daa::DaaFile g = daa::parse_daa(back_in, "rewritten.daa");  // a throw here is a finding
  FUZZ_REQUIRE(g.geodetic == f.geodetic && g.aircraft.size() == f.aircraft.size());
  FUZZ_REQUIRE(g.aircraft[0].name == f.aircraft[0].name);
  for (const auto& x : f.aircraft) {
    const auto it = std::find_if(g.aircraft.begin(), g.aircraft.end(), [&](const auto& t) { return t.name == x.name; });
    FUZZ_REQUIRE(it != g.aircraft.end());
    const auto& y = *it;
    FUZZ_REQUIRE(x.samples.size() == y.samples.size());
    for (size_t i = 0; i < x.samples.size(); ++i) {
      const auto& p = x.samples[i];
      const auto& q = y.samples[i];
      FUZZ_REQUIRE(close(p.time_s, q.time_s));
      for (int k = 0; k < 3; ++k) FUZZ_REQUIRE(close(p.velocity_enu_mps[k], q.velocity_enu_mps[k]));
      if (f.geodetic) {
        FUZZ_REQUIRE(close(p.lla.lat_rad, q.lla.lat_rad) && close(p.lla.lon_rad, q.lla.lon_rad) &&
                     close(p.lla.alt_m, q.lla.alt_m));
      } else {
        for (int k = 0; k < 3; ++k) FUZZ_REQUIRE(close(p.position_enu_m[k], q.position_enu_m[k]));
      }
    }
  }

  const auto times = daa::all_times(f);
  for (size_t i = 1; i < times.size(); ++i) FUZZ_REQUIRE(times[i] > times[i - 1]);
  const core::LocalNed frame(f.geodetic ? f.aircraft[0].samples[0].lla : core::Geodetic{});
  for (const auto& t : f.aircraft) {
    for (double tt : {times.front(), 0.5 * times.front() + 0.5 * times.back(), times.back()}) {
      daa::DaaSample s;
      if (daa::state_at(t, tt, s)) {
        (void)daa::position_ned(s, f.geodetic, frame);
        (void)daa::velocity_ned(s);
      }
    }
  }
  return 0;
}
