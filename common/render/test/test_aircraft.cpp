// Intruder meshes: true dimensions, reference point, orientation by velocity.
#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/render/aircraft.hpp"

using namespace dsaa::render;
using dsaa::core::Vec3;

TEST(Aircraft, MeshesHaveTheTrueDimensions) {
  for (AircraftType t : {AircraftType::kTecnamP92, AircraftType::kB737_800, AircraftType::kBell205}) {
    const AircraftMesh& m = aircraft_mesh(t);
    const AircraftDimensions d = dimensions_of(t);
    const Vec3 size = m.max_m - m.min_m;
    EXPECT_NEAR(size.x(), d.length_m, 1e-9) << to_string(t);
    EXPECT_NEAR(size.y(), d.wingspan_m, 1e-9) << to_string(t);
    EXPECT_NEAR(size.z(), d.height_m, 1e-9) << to_string(t);
    EXPECT_GT(m.triangles.size(), 50u);
    // The reference point lies inside the bounding box, near its middle.
    EXPECT_LT(m.max_m.x() + m.min_m.x(), 0.3 * d.length_m);
    EXPECT_LT(std::abs(m.max_m.z() + m.min_m.z()), 0.6 * d.height_m);
    // Fixed-wing types are symmetric about the X-Z plane (the Bell's tail rotor sits on one side).
    if (t != AircraftType::kBell205) EXPECT_NEAR(m.max_m.y(), -m.min_m.y(), 1e-6);
  }
  EXPECT_DOUBLE_EQ(dimensions_of(AircraftType::kTecnamP92).wingspan_m, 9.3);
  EXPECT_DOUBLE_EQ(dimensions_of(AircraftType::kB737_800).length_m, 39.5);
  EXPECT_DOUBLE_EQ(dimensions_of(AircraftType::kB737_800).height_m, 12.5);
}

TEST(Aircraft, TypeNames) {
  EXPECT_EQ(aircraft_type_from_string("b737_800"), AircraftType::kB737_800);
  EXPECT_EQ(to_string(AircraftType::kBell205), "bell_205");
  EXPECT_THROW(aircraft_type_from_string("a380"), std::invalid_argument);
}

TEST(Aircraft, OrientationFollowsVelocity) {
  // Flying east: the nose (body X) points east, the right wing (body Y) south.
  const auto r = body_to_ned_from_velocity(Vec3(0, 60, 0), 0.0);
  EXPECT_TRUE((r * Vec3::UnitX()).isApprox(Vec3(0, 1, 0), 1e-12));
  EXPECT_TRUE((r * Vec3::UnitY()).isApprox(Vec3(-1, 0, 0), 1e-12));
  // Climbing at 45 deg northwards: nose up.
  const auto c = body_to_ned_from_velocity(Vec3(50, 0, -50), 0.0);
  EXPECT_TRUE((c * Vec3::UnitX()).isApprox(Vec3(1, 0, -1).normalized(), 1e-12));
  // Hovering: the fallback heading, level.
  const auto h = body_to_ned_from_velocity(Vec3(0.1, 0, 0), M_PI / 2);
  EXPECT_TRUE((h * Vec3::UnitX()).isApprox(Vec3(0, 1, 0), 1e-12));
  EXPECT_TRUE((h * Vec3::UnitZ()).isApprox(Vec3(0, 0, 1), 1e-12));
}
