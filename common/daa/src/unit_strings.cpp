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

struct Entry {
  const char* alias;
  const char* canonical;
  Dimension dim;
  double to_si;
};

constexpr double kG = core::kStandardGravity;

const std::vector<Entry>& table() {
  using core::kDegToRad;
  using core::kFootToMetre;
  using core::kKnotToMps;
  using core::kNauticalMileToMetre;
  static const std::vector<Entry> t = {
      {"unitless", "unitless", Dimension::kNone, 1.0},
      {"none", "unitless", Dimension::kNone, 1.0},
      {"", "unitless", Dimension::kNone, 1.0},
      {"deg", "deg", Dimension::kAngle, kDegToRad},
      {"degree", "deg", Dimension::kAngle, kDegToRad},
      {"degrees", "deg", Dimension::kAngle, kDegToRad},
      {"rad", "rad", Dimension::kAngle, 1.0},
      {"radian", "rad", Dimension::kAngle, 1.0},
      {"m", "m", Dimension::kLength, 1.0},
      {"meter", "m", Dimension::kLength, 1.0},
      {"metre", "m", Dimension::kLength, 1.0},
      {"km", "km", Dimension::kLength, 1000.0},
      {"ft", "ft", Dimension::kLength, kFootToMetre},
      {"feet", "ft", Dimension::kLength, kFootToMetre},
      {"foot", "ft", Dimension::kLength, kFootToMetre},
      {"nmi", "nmi", Dimension::kLength, kNauticalMileToMetre},
      {"nm", "nmi", Dimension::kLength, kNauticalMileToMetre},
      {"mi", "mi", Dimension::kLength, 1609.344},
      {"m/s", "m/s", Dimension::kSpeed, 1.0},
      {"nmi/s", "nmi/s", Dimension::kSpeed, kNauticalMileToMetre},
      {"nm/s", "nmi/s", Dimension::kSpeed, kNauticalMileToMetre},
      {"nmi/h", "knot", Dimension::kSpeed, kKnotToMps},
      {"km/s", "km/s", Dimension::kSpeed, 1000.0},
      {"mps", "m/s", Dimension::kSpeed, 1.0},
      {"knot", "knot", Dimension::kSpeed, kKnotToMps},
      {"knots", "knot", Dimension::kSpeed, kKnotToMps},
      {"kts", "knot", Dimension::kSpeed, kKnotToMps},
      {"kt", "knot", Dimension::kSpeed, kKnotToMps},
      {"kn", "knot", Dimension::kSpeed, kKnotToMps},
      {"fpm", "fpm", Dimension::kSpeed, core::kFpmToMps},
      {"ft/min", "fpm", Dimension::kSpeed, core::kFpmToMps},
      {"ft/s", "ft/s", Dimension::kSpeed, kFootToMetre},
      {"fps", "ft/s", Dimension::kSpeed, kFootToMetre},
      {"km/h", "km/h", Dimension::kSpeed, 1000.0 / 3600.0},
      {"kph", "km/h", Dimension::kSpeed, 1000.0 / 3600.0},
      {"mph", "mph", Dimension::kSpeed, 1609.344 / 3600.0},
      {"s", "s", Dimension::kTime, 1.0},
      {"sec", "s", Dimension::kTime, 1.0},
      {"ms", "ms", Dimension::kTime, 1e-3},
      {"min", "min", Dimension::kTime, 60.0},
      {"h", "h", Dimension::kTime, 3600.0},
      {"hr", "h", Dimension::kTime, 3600.0},
      {"m/s^2", "m/s^2", Dimension::kAcceleration, 1.0},
      {"ft/s^2", "ft/s^2", Dimension::kAcceleration, kFootToMetre},
      {"g", "G", Dimension::kAcceleration, kG},
      {"deg/s", "deg/s", Dimension::kAngularRate, kDegToRad},
      {"rad/s", "rad/s", Dimension::kAngularRate, 1.0},
  };
  return t;
}

}  // namespace

std::optional<Unit> parse_unit(const std::string& text) {
  const std::string key = normalise(text);
  for (const Entry& e : table()) {
    if (key == e.alias) return Unit{e.canonical, e.dim, e.to_si};
  }
  return std::nullopt;
}

}  // namespace dsaa::daa
