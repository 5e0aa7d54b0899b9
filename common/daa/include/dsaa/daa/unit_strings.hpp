// Unit strings as DAIDALUS writes them ("[deg]", "[ft]", "[knot]", "[fpm]", "[m/s]", "[s]",
// "unitless", ...) and their conversion to SI. Used by the .daa and .conf readers.
#pragma once

#include <optional>
#include <string>

namespace dsaa::daa {

enum class Dimension { kNone, kAngle, kLength, kSpeed, kTime, kAcceleration, kAngularRate };

const char* dimension_name(Dimension d);

struct Unit {
  std::string name;           // canonical DAIDALUS spelling, e.g. "ft", "knot", "m/s"
  Dimension dimension = Dimension::kNone;
  double to_si = 1.0;         // SI value = value * to_si (rad, m, m/s, s, m/s^2, rad/s)
};

/// Parses a unit string with or without brackets ("[ft]", "ft", " [ m/s ] "). Case-insensitive
/// for the usual aliases (kts, kn, knots, NM, ft/min, deg/s ...). Empty optional if unknown.
std::optional<Unit> parse_unit(const std::string& text);

/// Converts a value in `unit` to SI.
inline double to_si(double value, const Unit& unit) { return value * unit.to_si; }
inline double from_si(double value_si, const Unit& unit) { return value_si / unit.to_si; }

}  // namespace dsaa::daa
