// The DAIDALUS encounter format (.daa): an optional block of `key = value` parameter lines, a
// header line naming the columns, an optional units line, then one row per aircraft and time:
//
//   NAME,     lat,    lon,    alt,    vx,     vy,     vz,     time
//   unitless, [deg],  [deg],  [ft],   [m/s],  [m/s],  [m/s],  [s]
//   C-FYZV,   45.23,  -75.28, 2041.5, -30.62, 18.93,  -0.39,  153066.6
//
// Fields are separated by commas and/or white space. Positions are geodetic (lat lon alt) or
// Euclidean (sx sy sz: east, north, up); velocities Cartesian (vx east, vy north, vz up) or
// polar (trk gs vs). Without a units line DAIDALUS's defaults apply: deg, ft, nmi (sx, sy),
// knot (vx, vy, gs), fpm (vz, vs), s. The first aircraft in the file is the own-ship. '#'
// starts a comment; blank lines are ignored. Every error names "file:line: reason".
// DAIDALUS's sensor-uncertainty columns s_EW_std s_NS_std s_EN_std sz_std v_EW_std v_NS_std
// v_EN_std vz_std (any subset; missing ones are 0) are read into DaaSample::std, with the
// position defaults [nmi] (sz_std [ft]) and velocity defaults [knot] (vz_std [fpm]).
#pragma once

#include <array>
#include <iosfwd>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "dsaa/core/frames.hpp"

namespace dsaa::daa {

class DaaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DaaSample {
  double time_s = 0;                                 // [s] file time
  core::Geodetic lla{};                              // valid if the file is geodetic
  core::Vec3 position_enu_m = core::Vec3::Zero();    // [m] east, north, up; valid if !geodetic
  core::Vec3 velocity_enu_mps = core::Vec3::Zero();  // [m/s] east, north, up
  /// 1-sigmas [m, m/s]: s_EW, s_NS, s_EN, sz, v_EW, v_NS, v_EN, vz (DAIDALUS SUMData order).
  std::array<double, 8> std{};
};

struct DaaTrack {
  std::string name;
  std::vector<DaaSample> samples;  // time strictly ascending
};

struct DaaFile {
  bool geodetic = true;
  bool has_std = false;                           // the file has uncertainty columns
  std::vector<DaaTrack> aircraft;                 // [0] = own-ship
  std::map<std::string, std::string> parameters;  // `key = value` lines before the header
};

/// Reads a file; throws DaaError("path:line: reason") on any problem (also "path: cannot open").
DaaFile read_daa(const std::string& path);
/// Parses a stream; `name` is used in error messages.
DaaFile parse_daa(std::istream& in, const std::string& name);

/// Writes the file with a units line: geodetic files as NAME lat lon alt vx vy vz time in
/// [deg] [deg] [m] [m/s] [m/s] [m/s] [s], Euclidean ones as NAME sx sy sz vx vy vz time in
/// [m] [m] [m] [m/s] [m/s] [m/s] [s]; rows interleaved by time. Full double precision.
/// Throws DaaError when an aircraft has a sample before the own-ship's first one (its row would
/// come first, and the file would read back with it as the own-ship).
void write_daa(std::ostream& out, const DaaFile& f);
/// Writes to a path; throws DaaError if it cannot be opened.
void write_daa(const std::string& path, const DaaFile& f);

/// Times in the file, ascending, each appearing once (union over aircraft).
std::vector<double> all_times(const DaaFile& f);

/// State of a track at time t: linear interpolation of position and velocity between the
/// bracketing samples (geodetic positions interpolated in lat/lon/alt). Returns false when t is
/// outside [first, last] sample time.
bool state_at(const DaaTrack& track, double t, DaaSample& out);

/// A sample's position in a local NED frame: geodetic samples via WGS84 about `frame`'s origin,
/// Euclidean ones as (north, east, -up) (the frame is then unused).
core::Vec3 position_ned(const DaaSample& s, bool geodetic, const core::LocalNed& frame);
/// DAIDALUS's spherical earth radius (GreatCircle.java: 1 nmi per arc minute) [m].
constexpr double kDaidalusEarthRadiusM = 1852.0 * 180.0 * 60.0 / 3.14159265358979323846;

/// DAIDALUS's ENUProjection.java about `ref`: both points on the sphere of radius
/// kDaidalusEarthRadiusM, the orthographic projection onto the tangent plane at `ref`
/// (east, north) and up = altitude difference. Returned as NED [m].
core::Vec3 project_spherical_ned(const core::Geodetic& ref, const core::Geodetic& p);
/// ENUProjection.projectVelocity: the point `p` moved 10 s along the great circle of its
/// velocity (east, north, up at p) and both ends projected; returned as NED [m/s].
core::Vec3 project_velocity_spherical_ned(const core::Geodetic& ref, const core::Geodetic& p,
                                          const core::Vec3& velocity_enu_mps);

/// Velocity east-north-up -> north-east-down.
inline core::Vec3 velocity_ned(const DaaSample& s) {
  return {s.velocity_enu_mps.y(), s.velocity_enu_mps.x(), -s.velocity_enu_mps.z()};
}

}  // namespace dsaa::daa
