#include "dsaa/daa/unit_strings.hpp"

#include <algorithm>
#include <cctype>
#include <utility>
#include <vector>

#include "dsaa/core/units.hpp"

namespace dsaa::daa {

const char* dimension_name(Dimension d) {
  switch (d) {
    case Dimension::kNone: return "unitless";
    case Dimension::kAngle: return "angle";
    case Dimension::kLength: return "length";
    case Dimension::kSpeed: return "speed";
    case Dimension::kTime: return "time";
    case Dimension::kAcceleration: return "acceleration";
    case Dimension::kAngularRate: return "angular rate";
  }
  return "?";
}

namespace {

std::string normalise(const std::string& text) {
  std::string s;
  for (char c : text) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == '[' || c == ']') continue;
    s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return s;
}

// One unit: its canonical name, dimension and factor to SI, and every spelling that means it.
struct Entry {
  const char* canonical;
  Dimension dim;
  double to_si;
  std::vector<const char*> aliases;
};

constexpr double kG = core::kStandardGravity;

const std::vector<Entry>& table() {
  using core::kDegToRad;
  using core::kFootToMetre;
  using core::kKnotToMps;
  using core::kNauticalMileToMetre;
  static const std::vector<Entry> t = {
      {"unitless", Dimension::kNone, 1.0, {"unitless", "none", ""}},
      {"deg", Dimension::kAngle, kDegToRad, {"deg", "degree", "degrees"}},
      {"rad", Dimension::kAngle, 1.0, {"rad", "radian"}},
      {"m", Dimension::kLength, 1.0, {"m", "meter", "metre"}},
      {"km", Dimension::kLength, 1000.0, {"km"}},
      {"ft", Dimension::kLength, kFootToMetre, {"ft", "feet", "foot"}},
      {"nmi", Dimension::kLength, kNauticalMileToMetre, {"nmi", "nm"}},
      {"mi", Dimension::kLength, 1609.344, {"mi"}},
      {"m/s", Dimension::kSpeed, 1.0, {"m/s", "mps"}},
      {"nmi/s", Dimension::kSpeed, kNauticalMileToMetre, {"nmi/s", "nm/s"}},
      {"knot", Dimension::kSpeed, kKnotToMps, {"nmi/h", "knot", "knots", "kts", "kt", "kn"}},
      {"km/s", Dimension::kSpeed, 1000.0, {"km/s"}},
      {"fpm", Dimension::kSpeed, core::kFpmToMps, {"fpm", "ft/min"}},
      {"ft/s", Dimension::kSpeed, kFootToMetre, {"ft/s", "fps"}},
      {"km/h", Dimension::kSpeed, 1000.0 / 3600.0, {"km/h", "kph"}},
      {"mph", Dimension::kSpeed, 1609.344 / 3600.0, {"mph"}},
      {"s", Dimension::kTime, 1.0, {"s", "sec"}},
      {"ms", Dimension::kTime, 1e-3, {"ms"}},
      {"min", Dimension::kTime, 60.0, {"min"}},
      {"h", Dimension::kTime, 3600.0, {"h", "hr"}},
      {"m/s^2", Dimension::kAcceleration, 1.0, {"m/s^2"}},
      {"ft/s^2", Dimension::kAcceleration, kFootToMetre, {"ft/s^2"}},
      {"G", Dimension::kAcceleration, kG, {"g"}},
      {"deg/s", Dimension::kAngularRate, kDegToRad, {"deg/s"}},
      {"rad/s", Dimension::kAngularRate, 1.0, {"rad/s"}},
  };
  return t;
}

}  // namespace

std::optional<Unit> parse_unit(const std::string& text) {
  const std::string key = normalise(text);
  for (const Entry& e : table())
    for (const char* alias : e.aliases)
      if (key == alias) return Unit{e.canonical, e.dim, e.to_si};
  return std::nullopt;
}

}  // namespace dsaa::daa
