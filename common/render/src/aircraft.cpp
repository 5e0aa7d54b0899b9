#include "dsaa/render/aircraft.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dsaa::render {
namespace {

using core::Vec3;

class MeshBuilder {
 public:
  void tri(const Vec3& a, const Vec3& b, const Vec3& c, Part p) { tris_.push_back({a, b, c, p}); }
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, Part p) {
    tri(a, b, c, p);
    tri(a, c, d, p);
  }
  /// A body of revolution about an axis parallel to X through (y0, z0): stations (x, radius),
  /// an n-gon cross-section, capped at both ends. Radii may be 0 (pointed ends).
  void loft(const std::vector<std::pair<double, double>>& stations, double y0, double z0,
            double z_scale, Part p, int n = 10) {
    auto ring = [&](size_t s, int k) {
      const double phi = 2.0 * 3.14159265358979323846 * k / n;
      const double r = stations[s].second;
      return Vec3(stations[s].first, y0 + r * std::cos(phi), z0 + z_scale * r * std::sin(phi));
    };
    for (size_t s = 0; s + 1 < stations.size(); ++s)
      for (int k = 0; k < n; ++k) quad(ring(s, k), ring(s, k + 1), ring(s + 1, k + 1), ring(s + 1, k), p);
    for (size_t s : {size_t{0}, stations.size() - 1}) {
      const Vec3 c(stations[s].first, y0, z0);
      for (int k = 0; k < n; ++k) tri(c, ring(s, k), ring(s, k + 1), p);
    }
  }
  /// A flat plate (wing, tailplane) in the X-Y plane at height z: a trapezoid from the root
  /// (y = y_root, leading edge x_le_root, chord c_root) to the tip (y_tip, x_le_tip, c_tip),
  /// thickness t. Mirrored to the left side when `mirror`.
  void plate_xy(double y_root, double y_tip, double x_le_root, double c_root, double x_le_tip,
                double c_tip, double z, double t, bool mirror, Part p) {
    for (double side : mirror ? std::vector<double>{1.0, -1.0} : std::vector<double>{1.0}) {
      const Vec3 r0(x_le_root, side * y_root, z), r1(x_le_root - c_root, side * y_root, z);
      const Vec3 t0(x_le_tip, side * y_tip, z), t1(x_le_tip - c_tip, side * y_tip, z);
      box_from_face(r0, t0, t1, r1, Vec3(0, 0, t), p);
    }
  }
  /// A flat plate in the X-Z plane (fin): root at z_root (leading edge x_le_root, chord c_root),
  /// tip at z_tip, thickness t along Y.
  void plate_xz(double z_root, double z_tip, double x_le_root, double c_root, double x_le_tip,
                double c_tip, double t, Part p) {
    const Vec3 r0(x_le_root, -0.5 * t, z_root), r1(x_le_root - c_root, -0.5 * t, z_root);
    const Vec3 t0(x_le_tip, -0.5 * t, z_tip), t1(x_le_tip - c_tip, -0.5 * t, z_tip);
    box_from_face(r0, t0, t1, r1, Vec3(0, t, 0), p);
  }
  /// A flat disk (rotor) in the X-Y plane at height z, thickness t.
  void disk(double x0, double z, double radius, double t, Part p, int n = 20) {
    for (int k = 0; k < n; ++k) {
      const double a0 = 2.0 * 3.14159265358979323846 * k / n, a1 = 2.0 * 3.14159265358979323846 * (k + 1) / n;
      const Vec3 c(x0, 0, z), e0(x0 + radius * std::cos(a0), radius * std::sin(a0), z),
          e1(x0 + radius * std::cos(a1), radius * std::sin(a1), z);
      tri(c, e0, e1, p);
      tri(c + Vec3(0, 0, t), e0 + Vec3(0, 0, t), e1 + Vec3(0, 0, t), p);
      quad(e0, e1, e1 + Vec3(0, 0, t), e0 + Vec3(0, 0, t), p);
    }
  }
  /// An axis-aligned box [x0,x1] x [y0,y1] x [z0,z1].
  void box(double x0, double x1, double y0, double y1, double z0, double z1, Part p) {
    box_from_face(Vec3(x0, y0, z0), Vec3(x1, y0, z0), Vec3(x1, y1, z0), Vec3(x0, y1, z0),
                  Vec3(0, 0, z1 - z0), p);
  }
  std::vector<Triangle>& triangles() { return tris_; }

 private:
  /// Extrudes the quad (a, b, c, d) by `e` into a closed box (12 triangles).
  void box_from_face(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e, Part p) {
    quad(a, b, c, d, p);
    quad(a + e, b + e, c + e, d + e, p);
    quad(a, b, b + e, a + e, p);
    quad(b, c, c + e, b + e, p);
    quad(c, d, d + e, c + e, p);
    quad(d, a, a + e, d + e, p);
  }
  std::vector<Triangle> tris_;
};

// Shapes are drawn in rough metres from three-view drawings (nose at +x, z down from the
// fuselage axis), then scaled exactly to the published overall dimensions.
std::vector<Triangle> raw_p92() {
  MeshBuilder m;  // high-wing, strut-braced two-seater, tricycle gear
  m.loft({{3.2, 0.0}, {3.0, 0.40}, {2.4, 0.55}, {1.0, 0.60}, {-0.5, 0.45}, {-2.5, 0.15}, {-3.1, 0.08}},
         0, 0, 1.2, Part::kAirframe);
  m.loft({{3.25, 0.0}, {3.1, 0.30}, {2.6, 0.45}}, 0, 0.05, 1.0, Part::kEngine, 8);  // cowling
  m.plate_xy(0.0, 4.65, 1.35, 1.5, 1.35, 1.5, -0.75, 0.15, true, Part::kAirframe);  // wing on top
  m.plate_xy(0.0, 1.5, -2.2, 0.8, -2.4, 0.6, -0.1, 0.06, true, Part::kAirframe);     // stabilator
  m.plate_xz(-0.15, -1.45, -1.9, 1.0, -2.6, 0.55, 0.08, Part::kAirframe);             // fin
  m.box(0.3, 0.5, -1.2, 1.2, 0.7, 1.05, Part::kAirframe);                             // main gear
  m.box(2.2, 2.35, -0.06, 0.06, 0.6, 1.05, Part::kAirframe);                          // nose gear
  return m.triangles();
}

std::vector<Triangle> raw_b737() {
  MeshBuilder m;  // low swept wing, two underwing turbofans
  m.loft({{19.8, 0.0}, {19.3, 1.2}, {17.5, 1.9}, {14.0, 1.95}, {-12.0, 1.95}, {-16.5, 1.2},
          {-19.7, 0.35}},
         0, 0, 1.05, Part::kAirframe, 12);
  m.plate_xy(1.8, 17.15, 3.5, 7.0, -4.2, 1.3, 1.2, 0.45, true, Part::kAirframe);  // wing
  m.plate_xy(0.5, 7.1, -13.5, 4.5, -17.3, 1.6, -0.6, 0.25, true, Part::kAirframe);  // tailplane
  m.plate_xz(-1.5, -10.5, -11.8, 6.5, -17.8, 2.2, 0.35, Part::kAirframe);           // fin
  for (double y : {-5.0, 5.0})
    m.loft({{6.5, 0.0}, {6.4, 0.95}, {3.5, 0.95}, {2.3, 0.55}, {2.2, 0.0}}, y, 2.2, 1.0, Part::kEngine, 10);
  m.box(0.0, 0.6, -3.0, 3.0, 1.8, 2.25, Part::kAirframe);  // main gear fairing
  return m.triangles();
}

std::vector<Triangle> raw_bell205() {
  MeshBuilder m;  // cabin, tail boom, main rotor disk, tail rotor, skids
  m.loft({{4.2, 0.0}, {4.0, 0.8}, {2.8, 1.25}, {-0.8, 1.25}, {-1.8, 0.7}, {-2.5, 0.45}}, 0, 0, 1.15,
         Part::kAirframe);
  m.loft({{-2.5, 0.45}, {-8.6, 0.2}, {-9.0, 0.15}}, 0, -0.6, 1.0, Part::kAirframe, 8);  // boom
  m.box(-1.6, -0.6, -0.35, 0.35, -1.7, -1.2, Part::kEngine);  // exhaust stack on the deck
  m.box(-0.3, 0.3, -0.15, 0.15, -2.1, -1.2, Part::kAirframe);  // mast
  m.disk(0.0, -2.2, 7.3, 0.1, Part::kRotor);
  m.plate_xz(-0.6, -2.2, -8.2, 0.9, -8.8, 0.6, 0.12, Part::kAirframe);  // tail fin
  m.loft({{-8.55, 0.0}, {-8.6, 1.3}, {-8.65, 0.0}}, 0.35, -1.5, 1.0, Part::kRotor, 12);  // tail rotor
  for (double y : {-1.25, 1.25}) m.box(-2.6, 3.0, y - 0.06, y + 0.06, 1.95, 2.1, Part::kAirframe);
  return m.triangles();
}

/// Reference point: each coordinate is the mean of the silhouette (area) centroids of the two
/// principal orthographic views that show it (plan, side, front), a rotor counting with the
/// renderer's rotor opacity. The rendered silhouette's centroid then stays on the projected
/// reference point for any aspect, to a small fraction of the target size.
Vec3 silhouette_centroid(const std::vector<Triangle>& tris, const Vec3& lo, const Vec3& hi) {
  constexpr int n = 256;
  constexpr double kRotorWeight = 0.3;
  double sum[3] = {0, 0, 0};
  for (int drop = 0; drop < 3; ++drop) {
    const int a = drop == 0 ? 1 : 0, b = drop == 2 ? 1 : 2;
    std::vector<double> cell(n * n, 0.0);
    const double sa = (hi[a] - lo[a]) / n, sb = (hi[b] - lo[b]) / n;
    for (const Triangle& tr : tris) {
      const double w = tr.part == Part::kRotor ? kRotorWeight : 1.0;
      const double ax = tr.a[a], ay = tr.a[b], bx = tr.b[a], by = tr.b[b], cx = tr.c[a], cy = tr.c[b];
      const double area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
      if (std::abs(area) < 1e-12) continue;
      const int i0 = std::max(0, static_cast<int>((std::min({ax, bx, cx}) - lo[a]) / sa));
      const int i1 = std::min(n - 1, static_cast<int>((std::max({ax, bx, cx}) - lo[a]) / sa));
      const int j0 = std::max(0, static_cast<int>((std::min({ay, by, cy}) - lo[b]) / sb));
      const int j1 = std::min(n - 1, static_cast<int>((std::max({ay, by, cy}) - lo[b]) / sb));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const double x = lo[a] + (i + 0.5) * sa, y = lo[b] + (j + 0.5) * sb;
          const double e0 = (bx - ax) * (y - ay) - (by - ay) * (x - ax);
          const double e1 = (cx - bx) * (y - by) - (cy - by) * (x - bx);
          const double e2 = (ax - cx) * (y - cy) - (ay - cy) * (x - cx);
          if ((area > 0 && e0 >= 0 && e1 >= 0 && e2 >= 0) || (area < 0 && e0 <= 0 && e1 <= 0 && e2 <= 0))
            cell[j * n + i] = std::max(cell[j * n + i], w);
        }
    }
    double sw = 0, s_a = 0, s_b = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double w = cell[j * n + i];
        sw += w;
        s_a += w * (lo[a] + (i + 0.5) * sa);
        s_b += w * (lo[b] + (j + 0.5) * sb);
      }
    sum[a] += 0.5 * s_a / sw;
    sum[b] += 0.5 * s_b / sw;
  }
  return Vec3(sum[0], sum[1], sum[2]);
}

AircraftMesh build(AircraftType t) {
  std::vector<Triangle> tris = t == AircraftType::kTecnamP92 ? raw_p92()
                               : t == AircraftType::kB737_800 ? raw_b737()
                                                              : raw_bell205();
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (const auto& tr : tris)
    for (const Vec3* v : {&tr.a, &tr.b, &tr.c}) {
      lo = lo.cwiseMin(*v);
      hi = hi.cwiseMax(*v);
    }
  const AircraftDimensions d = dimensions_of(t);
  const Vec3 scale(d.length_m / (hi.x() - lo.x()), d.wingspan_m / (hi.y() - lo.y()), d.height_m / (hi.z() - lo.z()));
  // Scale about the box centre, then move the origin to the silhouette centroid.
  const Vec3 mid = 0.5 * (lo + hi);
  for (auto& tr : tris)
    for (Vec3* v : {&tr.a, &tr.b, &tr.c}) *v = (*v - mid).cwiseProduct(scale);
  const Vec3 centroid = silhouette_centroid(tris, (lo - mid).cwiseProduct(scale), (hi - mid).cwiseProduct(scale));
  AircraftMesh mesh{t, std::move(tris), Vec3::Zero(), Vec3::Zero()};
  lo = Vec3::Constant(1e9);
  hi = Vec3::Constant(-1e9);
  for (auto& tr : mesh.triangles)
    for (Vec3* v : {&tr.a, &tr.b, &tr.c}) {
      *v -= centroid;
      lo = lo.cwiseMin(*v);
      hi = hi.cwiseMax(*v);
    }
  mesh.min_m = lo;
  mesh.max_m = hi;
  return mesh;
}

}  // namespace

AircraftDimensions dimensions_of(AircraftType t) {
  switch (t) {
    case AircraftType::kTecnamP92: return {9.3, 6.3, 2.5};
    case AircraftType::kB737_800: return {34.3, 39.5, 12.5};
    case AircraftType::kBell205: return {14.63, 17.62, 4.39};
  }
  throw std::invalid_argument("unknown aircraft type");
}

std::string to_string(AircraftType t) {
  switch (t) {
    case AircraftType::kTecnamP92: return "tecnam_p92";
    case AircraftType::kB737_800: return "b737_800";
    case AircraftType::kBell205: return "bell_205";
  }
  return "unknown";
}

AircraftType aircraft_type_from_string(const std::string& s) {
  if (s == "tecnam_p92") return AircraftType::kTecnamP92;
  if (s == "b737_800") return AircraftType::kB737_800;
  if (s == "bell_205") return AircraftType::kBell205;
  throw std::invalid_argument("unknown aircraft type '" + s + "' (expected tecnam_p92, b737_800 or bell_205)");
}

const AircraftMesh& aircraft_mesh(AircraftType t) {
  static const AircraftMesh p92 = build(AircraftType::kTecnamP92);
  static const AircraftMesh b737 = build(AircraftType::kB737_800);
  static const AircraftMesh bell = build(AircraftType::kBell205);
  switch (t) {
    case AircraftType::kTecnamP92: return p92;
    case AircraftType::kB737_800: return b737;
    case AircraftType::kBell205: return bell;
  }
  throw std::invalid_argument("unknown aircraft type");
}

core::Mat3 body_to_ned_from_velocity(const core::Vec3& v, double fallback_heading_rad) {
  const double ground_speed = std::hypot(v.x(), v.y());
  if (!v.allFinite() || v.norm() < 0.5) return core::m321(fallback_heading_rad, 0.0, 0.0).transpose();
  const double heading = ground_speed > 1e-9 ? std::atan2(v.y(), v.x()) : fallback_heading_rad;
  const double gamma = std::atan2(-v.z(), ground_speed);
  return core::m321(heading, gamma, 0.0).transpose();
}

}  // namespace dsaa::render
