#include "dsaa/daa/daa_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "dsaa/core/units.hpp"
#include "dsaa/daa/unit_strings.hpp"

namespace dsaa::daa {

namespace {

enum class Col { kName, kLat, kLon, kAlt, kSx, kSy, kSz, kVx, kVy, kVz, kTrk, kGs, kVs, kTime,
                 kSEw, kSNs, kSEn, kSzStd, kVEw, kVNs, kVEn, kVzStd, kOther };
constexpr int kFirstStd = static_cast<int>(Col::kSEw);

struct ColumnSpec {
  Col col = Col::kOther;
  std::string header;
  Unit unit;
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// Splits on commas and white space; brackets keep their content together ("[ m/s ]").
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char c : line) {
    if (c == '[') ++depth;
    if (c == ']') depth = std::max(0, depth - 1);
    const bool sep = depth == 0 && (c == ',' || std::isspace(static_cast<unsigned char>(c)));
    if (sep) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

Col column_of(const std::string& h) {
  const std::string s = lower(h);
  if (s == "name" || s == "aircraft" || s == "id") return Col::kName;
  if (s == "lat" || s == "latitude") return Col::kLat;
  if (s == "lon" || s == "long" || s == "longitude") return Col::kLon;
  if (s == "alt" || s == "altitude") return Col::kAlt;
  if (s == "sx") return Col::kSx;
  if (s == "sy") return Col::kSy;
  if (s == "sz") return Col::kSz;
  if (s == "vx") return Col::kVx;
  if (s == "vy") return Col::kVy;
  if (s == "vz") return Col::kVz;
  if (s == "trk" || s == "track") return Col::kTrk;
  if (s == "gs") return Col::kGs;
  if (s == "vs") return Col::kVs;
  if (s == "time" || s == "t" || s == "clock" || s == "tm") return Col::kTime;
  if (s == "s_ew_std") return Col::kSEw;
  if (s == "s_ns_std") return Col::kSNs;
  if (s == "s_en_std") return Col::kSEn;
  if (s == "sz_std") return Col::kSzStd;
  if (s == "v_ew_std") return Col::kVEw;
  if (s == "v_ns_std") return Col::kVNs;
  if (s == "v_en_std") return Col::kVEn;
  if (s == "vz_std") return Col::kVzStd;
  return Col::kOther;
}

Unit default_unit(Col c) {
  auto u = [](const char* s) { return *parse_unit(s); };
  switch (c) {
    case Col::kLat: case Col::kLon: case Col::kTrk: return u("deg");
    case Col::kAlt: case Col::kSz: case Col::kSzStd: return u("ft");
    case Col::kSx: case Col::kSy: case Col::kSEw: case Col::kSNs: case Col::kSEn: return u("nmi");
    case Col::kVx: case Col::kVy: case Col::kGs: case Col::kVEw: case Col::kVNs: case Col::kVEn:
      return u("knot");
    case Col::kVz: case Col::kVs: case Col::kVzStd: return u("fpm");
    case Col::kTime: return u("s");
    default: return u("unitless");
  }
}

Dimension expected_dimension(Col c) {
  switch (c) {
    case Col::kLat: case Col::kLon: case Col::kTrk: return Dimension::kAngle;
    case Col::kAlt: case Col::kSx: case Col::kSy: case Col::kSz: case Col::kSEw: case Col::kSNs:
    case Col::kSEn: case Col::kSzStd:
      return Dimension::kLength;
    case Col::kVx: case Col::kVy: case Col::kVz: case Col::kGs: case Col::kVs: case Col::kVEw:
    case Col::kVNs: case Col::kVEn: case Col::kVzStd:
      return Dimension::kSpeed;
    case Col::kTime: return Dimension::kTime;
    default: return Dimension::kNone;
  }
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

bool is_units_line(const std::vector<std::string>& fields) {
  for (const auto& f : fields) {
    if (f.front() == '[' || lower(f) == "unitless") return true;
  }
  return false;
}

class Parser {
 public:
  explicit Parser(const std::string& name) : name_(name) {}

  [[noreturn]] void fail(const std::string& reason) const {
    throw DaaError(name_ + ":" + std::to_string(line_no_) + ": " + reason);
  }

  DaaFile parse(std::istream& in) {
    DaaFile f;
    std::string raw;
    bool have_header = false, units_checked = false;
    while (std::getline(in, raw)) {
      ++line_no_;
      std::string line = raw;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      line = trim(line);
      if (line.empty()) continue;
      if (!have_header) {
        const auto eq = line.find('=');
        if (eq != std::string::npos) {
          const std::string key = trim(line.substr(0, eq));
          if (key.empty()) fail("parameter line without a key");
          f.parameters[key] = trim(line.substr(eq + 1));
          continue;
        }
        parse_header(split_fields(line), f);
        have_header = true;
        continue;
      }
      auto fields = split_fields(line);
      if (!units_checked) {
        units_checked = true;
        if (is_units_line(fields)) {
          parse_units(fields);
          continue;
        }
      }
      parse_row(fields, f);
    }
    if (!have_header) fail("no header line (expected e.g. 'NAME lat lon alt vx vy vz time')");
    if (f.aircraft.empty()) fail("no aircraft rows");
    return f;
  }

 private:
  void parse_header(const std::vector<std::string>& fields, DaaFile& f) {
    bool seen[static_cast<int>(Col::kOther)] = {};
    for (const auto& h : fields) {
      ColumnSpec c;
      c.header = h;
      c.col = column_of(h);
      c.unit = default_unit(c.col);
      if (c.col != Col::kOther) {
        if (seen[static_cast<int>(c.col)]) fail("column '" + h + "' appears twice in the header");
        seen[static_cast<int>(c.col)] = true;
      }
      cols_.push_back(c);
    }
    auto has = [&](Col c) { return seen[static_cast<int>(c)]; };
    if (!has(Col::kName)) fail("header has no NAME column");
    if (!has(Col::kTime)) fail("header has no time column");
    const bool geo = has(Col::kLat) || has(Col::kLon) || has(Col::kAlt);
    const bool euc = has(Col::kSx) || has(Col::kSy) || has(Col::kSz);
    if (geo && euc) fail("header mixes lat/lon/alt and sx/sy/sz columns");
    if (geo && !(has(Col::kLat) && has(Col::kLon) && has(Col::kAlt)))
      fail("header needs all of lat, lon, alt");
    if (euc && !(has(Col::kSx) && has(Col::kSy) && has(Col::kSz)))
      fail("header needs all of sx, sy, sz");
    if (!geo && !euc) fail("header has no position columns (lat lon alt or sx sy sz)");
    const bool cart = has(Col::kVx) || has(Col::kVy) || has(Col::kVz);
    const bool polar = has(Col::kTrk) || has(Col::kGs) || has(Col::kVs);
    if (cart && polar) fail("header mixes vx/vy/vz and trk/gs/vs columns");
    if (cart && !(has(Col::kVx) && has(Col::kVy) && has(Col::kVz)))
      fail("header needs all of vx, vy, vz");
    if (polar && !(has(Col::kTrk) && has(Col::kGs) && has(Col::kVs)))
      fail("header needs all of trk, gs, vs");
    if (!cart && !polar) fail("header has no velocity columns (vx vy vz or trk gs vs)");
    polar_ = polar;
    f.geodetic = geo;
    for (int c = kFirstStd; c < static_cast<int>(Col::kOther); ++c) f.has_std |= seen[c];
  }

  void parse_units(const std::vector<std::string>& fields) {
    if (fields.size() != cols_.size())
      fail("units line has " + std::to_string(fields.size()) + " fields, header has " +
           std::to_string(cols_.size()));
    for (size_t i = 0; i < fields.size(); ++i) {
      auto u = parse_unit(fields[i]);
      if (!u) fail("unknown unit '" + fields[i] + "' for column '" + cols_[i].header + "'");
      const Dimension want = expected_dimension(cols_[i].col);
      if (cols_[i].col != Col::kOther && cols_[i].col != Col::kName && u->dimension != want)
        fail("unit '" + fields[i] + "' is not a " + dimension_name(want) + " for column '" +
             cols_[i].header + "'");
      cols_[i].unit = *u;
    }
  }

  void parse_row(const std::vector<std::string>& fields, DaaFile& f) {
    if (fields.size() != cols_.size())
      fail("expected " + std::to_string(cols_.size()) + " fields, got " +
           std::to_string(fields.size()));
    std::string name;
    double v[static_cast<int>(Col::kOther)] = {};
    for (size_t i = 0; i < fields.size(); ++i) {
      const ColumnSpec& c = cols_[i];
      if (c.col == Col::kName) {
        name = fields[i];
        continue;
      }
      if (c.col == Col::kOther) continue;
      double x = 0;
      if (!parse_number(fields[i], x))
        fail("field '" + c.header + "' is not a finite number: '" + fields[i] + "'");
      v[static_cast<int>(c.col)] = to_si(x, c.unit);
    }
    auto at = [&](Col c) { return v[static_cast<int>(c)]; };
    DaaSample s;
    s.time_s = at(Col::kTime);
    if (f.geodetic) {
      if (std::abs(at(Col::kLat)) > core::kPi / 2 + 1e-12)
        fail("latitude " + std::to_string(core::rad_to_deg(at(Col::kLat))) +
             " deg outside [-90, 90]");
      if (std::abs(at(Col::kLon)) > core::kTwoPi + 1e-12)
        fail("longitude " + std::to_string(core::rad_to_deg(at(Col::kLon))) +
             " deg outside [-360, 360]");
      s.lla = {at(Col::kLat), core::wrap_pi(at(Col::kLon)), at(Col::kAlt)};
      s.position_enu_m = core::Vec3::Constant(core::kNaN);
    } else {
      s.lla = {core::kNaN, core::kNaN, core::kNaN};
      s.position_enu_m = {at(Col::kSx), at(Col::kSy), at(Col::kSz)};
    }
    if (polar_) {
      if (at(Col::kGs) < 0) fail("ground speed gs is negative");
      s.velocity_enu_mps = {at(Col::kGs) * std::sin(at(Col::kTrk)),
                            at(Col::kGs) * std::cos(at(Col::kTrk)), at(Col::kVs)};
    } else {
      s.velocity_enu_mps = {at(Col::kVx), at(Col::kVy), at(Col::kVz)};
    }
    for (int c = kFirstStd; c < static_cast<int>(Col::kOther); ++c) {
      // s_EN_std / v_EN_std carry the sign of the east-north covariance; the others are >= 0.
      const bool signed_col = c == static_cast<int>(Col::kSEn) || c == static_cast<int>(Col::kVEn);
      static const char* const names[] = {"s_EW_std", "s_NS_std", "s_EN_std", "sz_std",
                                          "v_EW_std", "v_NS_std", "v_EN_std", "vz_std"};
      if (!signed_col && v[c] < 0)
        fail(std::string("uncertainty ") + names[c - kFirstStd] + " is negative");
      s.std[static_cast<size_t>(c - kFirstStd)] = v[c];
    }
    auto it = std::find_if(f.aircraft.begin(), f.aircraft.end(),
                           [&](const DaaTrack& t) { return t.name == name; });
    if (it == f.aircraft.end()) {
      f.aircraft.push_back({name, {}});
      it = std::prev(f.aircraft.end());
    }
    if (!it->samples.empty() && !(s.time_s > it->samples.back().time_s)) {
      std::ostringstream os;
      os << std::setprecision(12) << "time " << s.time_s << " s of '" << name
         << "' is not after its previous sample at " << it->samples.back().time_s << " s";
      fail(os.str());
    }
    it->samples.push_back(s);
  }

  std::string name_;
  int line_no_ = 0;
  std::vector<ColumnSpec> cols_;
  bool polar_ = false;
};

}  // namespace

DaaFile parse_daa(std::istream& in, const std::string& name) { return Parser(name).parse(in); }

DaaFile read_daa(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DaaError(path + ": cannot open");
  return parse_daa(in, path);
}

std::vector<double> all_times(const DaaFile& f) {
  std::vector<double> t;
  for (const auto& a : f.aircraft)
    for (const auto& s : a.samples) t.push_back(s.time_s);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

void write_daa(std::ostream& out, const DaaFile& f) {
  // Rows go out interleaved by time and the first row names the own-ship, so an aircraft seen
  // before the own-ship's first sample would read back as the own-ship (found by fuzz_daa).
  if (!f.aircraft.empty() && !f.aircraft[0].samples.empty()) {
    const double own_first = f.aircraft[0].samples.front().time_s;
    for (const auto& a : f.aircraft) {
      if (!a.samples.empty() && a.samples.front().time_s < own_first) {
        std::ostringstream os;
        os << std::setprecision(std::numeric_limits<double>::max_digits10) << "write_daa: aircraft '" << a.name
           << "' has a sample at t = " << a.samples.front().time_s << " s, before the own-ship '" << f.aircraft[0].name
           << "''s first at t = " << own_first << " s (the file would read back with '" << a.name
           << "' as the own-ship)";
        throw DaaError(os.str());
      }
    }
  }
  const auto old_flags = out.flags();
  const auto old_prec = out.precision();
  for (const auto& [k, v] : f.parameters) out << k << " = " << v << "\n";
  if (f.geodetic) {
    out << "NAME, lat, lon, alt, vx, vy, vz, time\n";
    out << "unitless, [deg], [deg], [m], [m/s], [m/s], [m/s], [s]\n";
  } else {
    out << "NAME, sx, sy, sz, vx, vy, vz, time\n";
    out << "unitless, [m], [m], [m], [m/s], [m/s], [m/s], [s]\n";
  }
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  // Interleave rows by time, aircraft in file order within one time.
  std::vector<size_t> next(f.aircraft.size(), 0);
  for (double t : all_times(f)) {
    for (size_t i = 0; i < f.aircraft.size(); ++i) {
      const auto& tr = f.aircraft[i];
      if (next[i] >= tr.samples.size() || tr.samples[next[i]].time_s != t) continue;
      const DaaSample& s = tr.samples[next[i]++];
      out << tr.name << ", ";
      if (f.geodetic)
        out << core::rad_to_deg(s.lla.lat_rad) << ", " << core::rad_to_deg(s.lla.lon_rad) << ", "
            << s.lla.alt_m;
      else
        out << s.position_enu_m.x() << ", " << s.position_enu_m.y() << ", "
            << s.position_enu_m.z();
      out << ", " << s.velocity_enu_mps.x() << ", " << s.velocity_enu_mps.y() << ", "
          << s.velocity_enu_mps.z() << ", " << s.time_s << "\n";
    }
  }
  out.flags(old_flags);
  out.precision(old_prec);
}

void write_daa(const std::string& path, const DaaFile& f) {
  std::ofstream out(path);
  if (!out) throw DaaError(path + ": cannot open for writing");
  write_daa(out, f);
  if (!out) throw DaaError(path + ": write failed");
}

bool state_at(const DaaTrack& track, double t, DaaSample& out) {
  const auto& s = track.samples;
  if (s.empty() || !std::isfinite(t) || t < s.front().time_s || t > s.back().time_s) return false;
  auto hi = std::lower_bound(s.begin(), s.end(), t,
                             [](const DaaSample& a, double x) { return a.time_s < x; });
  if (hi->time_s == t || hi == s.begin()) {
    out = *hi;
    return true;
  }
  const DaaSample& a = *std::prev(hi);
  const DaaSample& b = *hi;
  const double w = (t - a.time_s) / (b.time_s - a.time_s);
  out.time_s = t;
  out.lla.lat_rad = a.lla.lat_rad + w * (b.lla.lat_rad - a.lla.lat_rad);
  out.lla.lon_rad = a.lla.lon_rad + w * core::angle_diff(b.lla.lon_rad, a.lla.lon_rad);
  out.lla.alt_m = a.lla.alt_m + w * (b.lla.alt_m - a.lla.alt_m);
  out.position_enu_m = a.position_enu_m + w * (b.position_enu_m - a.position_enu_m);
  out.velocity_enu_mps = a.velocity_enu_mps + w * (b.velocity_enu_mps - a.velocity_enu_mps);
  for (size_t i = 0; i < out.std.size(); ++i) out.std[i] = a.std[i] + w * (b.std[i] - a.std[i]);
  return true;
}

core::Vec3 position_ned(const DaaSample& s, bool geodetic, const core::LocalNed& frame) {
  if (geodetic) return frame.to_ned(s.lla);
  return {s.position_enu_m.y(), s.position_enu_m.x(), -s.position_enu_m.z()};
}

}  // namespace dsaa::daa

namespace dsaa::daa {

namespace {
// A latitude/longitude on DAIDALUS's sphere, in an earth-centred frame.
core::Vec3 on_sphere(const core::Geodetic& g) {
  const double r = kDaidalusEarthRadiusM;
  return {r * std::cos(g.lat_rad) * std::cos(g.lon_rad), r * std::cos(g.lat_rad) * std::sin(g.lon_rad),
          r * std::sin(g.lat_rad)};
}
}  // namespace

core::Vec3 project_spherical_ned(const core::Geodetic& ref, const core::Geodetic& p) {
  const core::Vec3 d = on_sphere(p) - on_sphere(ref);
  const double sl = std::sin(ref.lon_rad), cl = std::cos(ref.lon_rad);
  const double sp = std::sin(ref.lat_rad), cp = std::cos(ref.lat_rad);
  const double east = -sl * d.x() + cl * d.y();
  const double north = -sp * cl * d.x() - sp * sl * d.y() + cp * d.z();
  return {north, east, -(p.alt_m - ref.alt_m)};
}

core::Vec3 project_velocity_spherical_ned(const core::Geodetic& ref, const core::Geodetic& p,
                                          const core::Vec3& v) {
  constexpr double kStep = 10.0;  // [s] ENUProjection.TIME_STEP
  const double gs = std::hypot(v.x(), v.y());
  const double trk = std::atan2(v.x(), v.y());
  const double delta = gs * kStep / kDaidalusEarthRadiusM;
  core::Geodetic q;
  q.lat_rad = std::asin(std::sin(p.lat_rad) * std::cos(delta) +
                        std::cos(p.lat_rad) * std::sin(delta) * std::cos(trk));
  q.lon_rad = p.lon_rad + std::atan2(std::sin(trk) * std::sin(delta) * std::cos(p.lat_rad),
                                     std::cos(delta) - std::sin(p.lat_rad) * std::sin(q.lat_rad));
  q.alt_m = p.alt_m + v.z() * kStep;
  return (project_spherical_ned(ref, q) - project_spherical_ned(ref, p)) / kStep;
}

}  // namespace dsaa::daa
