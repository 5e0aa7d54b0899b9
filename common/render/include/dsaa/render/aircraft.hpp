// Intruder aircraft as simple polygonal meshes with their true overall dimensions, oriented by
// their velocity. Body frame: X nose, Y right wing, Z down (as BRF); the origin is the aircraft's
// reference point (the point whose truth position is given), placed at the centroid of the
// silhouettes of the principal views so the rendered silhouette's centroid sits on the projected
// truth position.
#pragma once

#include <string>
#include <vector>

#include "dsaa/core/frames.hpp"

namespace dsaa::render {

enum class AircraftType { kTecnamP92, kB737_800, kBell205 };

/// Overall dimensions [m]: wingspan (main-rotor diameter for a helicopter), length, height.
struct AircraftDimensions {
  double wingspan_m;
  double length_m;
  double height_m;
};

/// TECNAM P92 9.3 x 6.3 x 2.5 m; Boeing 737-800 34.3 x 39.5 x 12.5 m; Bell 205 (UH-1H) main rotor
/// 14.63 m, length 17.62 m (rotors turning), height 4.39 m.
AircraftDimensions dimensions_of(AircraftType t);
std::string to_string(AircraftType t);
/// "tecnam_p92", "b737_800" or "bell_205"; throws std::invalid_argument naming the bad value.
AircraftType aircraft_type_from_string(const std::string& s);

/// What a surface is made of, for shading: the airframe, hot engine/exhaust parts (thermal), and
/// a rotor disk (drawn semi-transparent: a turning rotor blurs to a faint disk).
enum class Part : unsigned char { kAirframe = 0, kEngine = 1, kRotor = 2 };

struct Triangle {
  core::Vec3 a, b, c;  // [m] [@frame aircraft body]
  Part part;
};

struct AircraftMesh {
  AircraftType type;
  std::vector<Triangle> triangles;
  core::Vec3 min_m, max_m;  // [m] body-frame bounding box
};

/// The closed mesh of a type, scaled so its bounding box is exactly length x wingspan x height.
const AircraftMesh& aircraft_mesh(AircraftType t);

/// Body -> NED rotation of an aircraft flying along velocity_ned (heading = atan2(ve, vn), pitch =
/// flight-path angle, wings level). Below 0.5 m/s (a hovering helicopter) `fallback_heading_rad`
/// is used with level attitude.
core::Mat3 body_to_ned_from_velocity(const core::Vec3& velocity_ned_mps, double fallback_heading_rad);

}  // namespace dsaa::render
