#include "dsaa/render/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <memory>
#include <mutex>
#include <tuple>
#include <opencv2/core/utility.hpp>
#include <string>

#include "dsaa/render/hash_noise.hpp"
#include "fast_math.hpp"

// The row kernels below are compiled for AVX2 and for baseline x86-64 (DSAA_ROW_KERNEL): the
// pixels do not depend on the machine.
#include "dsaa/core/row_kernel.hpp"

namespace dsaa::render {
namespace {

using core::Mat3;
using core::Vec3;

constexpr int kNodeStep = 4;                  // texture nodes every 4 px, bilinear in between
constexpr double kSunRadiusRad = 0.004654;    // apparent solar radius, 0.2666 deg
constexpr double kSunDiskDn = 20.0 * 255.0;   // the disk saturates any visible exposure
constexpr double kSunDiskK = 400.0;           // [K] above air: saturates the thermal sensor
constexpr double kRotorAlpha = 0.3;           // a turning rotor blurs to a faint disk
constexpr double kLapseRateKPerM = 0.0065;    // ISA troposphere
constexpr int kTextureOctaves = 4;
constexpr int kCloudOctaves = 5;
constexpr double kCloudEdge = 0.15;           // soft cloud edge, in normalised field units
constexpr uint64_t kSkySalt = 0x51A7E5EEDULL, kCloudSalt = 0xC10D5ULL, kGroundSalt = 0x6A0D5ULL;
constexpr uint64_t kPixelNoiseSalt = 0x9015EULL;

/// Sample statistics of fbm3 (its spread and quantiles), measured once on a fixed lattice of
/// points so the normalised fields have unit standard deviation and cloud cover is a true
/// sky fraction.
struct FbmStats {
  double mean = 0, stdev = 1;
  std::vector<double> sorted;  // normalised samples, ascending
  explicit FbmStats(int octaves) {
    constexpr int n = 24000;
    std::vector<double> v(n);
    for (int i = 0; i < n; ++i) {
      const double x = 0.37 * i, y = 11.3 + 0.011 * i, z = 5.0 + 0.293 * (i % 997);
      v[i] = fbm3(0xF00DULL, x, y, z, octaves);
    }
    double s = 0, s2 = 0;
    for (double x : v) s += x, s2 += x * x;
    mean = s / n;
    stdev = std::sqrt(std::max(1e-12, s2 / n - mean * mean));
    for (double& x : v) x = (x - mean) / stdev;
    std::sort(v.begin(), v.end());
    sorted = std::move(v);
  }
  double quantile(double p) const {
    const double idx = std::clamp(p, 0.0, 1.0) * (sorted.size() - 1);
    const auto i = static_cast<size_t>(idx);
    const double f = idx - i;
    return i + 1 < sorted.size() ? sorted[i] * (1 - f) + sorted[i + 1] * f : sorted.back();
  }
};
const FbmStats& texture_stats() {
  static const FbmStats s(kTextureOctaves);
  return s;
}
const FbmStats& cloud_stats() {
  static const FbmStats s(kCloudOctaves);
  return s;
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

/// Channel tints, normalised to unit Rec.601 luma, for the colour camera (R, G, B).
using Tint = std::array<double, 3>;
Tint luma_normalised(Tint t) {
  const double y = 0.299 * t[0] + 0.587 * t[1] + 0.114 * t[2];
  return {t[0] / y, t[1] / y, t[2] / y};
}
const Tint kSkyTint = luma_normalised({0.72, 0.95, 1.45});
const Tint kGroundTint = luma_normalised({1.10, 1.00, 0.72});
const Tint kGreyTint = {1.0, 1.0, 1.0};

int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - 2 - i;
  return i;
}

/// Per-frame constants shared by all pixels.
struct FrameSetup {
  Mat3 r_nc;  // CRF -> NED
  double dip = 0, sin_dip = 0;
  double ifov = 0;  // [rad/px]
  Vec3 sun_ned = Vec3::UnitX();
  double sun_visibility = 0;  // [-] 0 if no sun; cloud-attenuated
  double cloud_threshold = 1e9;
};

}  // namespace

struct Renderer::Layer {
  int index = 0;          // intruder index in the scene
  cv::Rect box;           // full-frame pixels of the mask
  int samples = 8;        // subsamples per axis
  std::vector<uint64_t> masks[3];  // per pixel per Part, one bit per subsample
  double transmittance = 1;        // C_R
  double airframe_value = 0, engine_value = 0;  // DN or K (absolute), or DN contrast (relative)
  bool relative = false;  // values are contrasts against the background, not luminances
  double range = 0;
  bool drawn = false;

  /// Coverage of airframe, engine and rotor at a pixel (rows of `box`).
  void coverage(int u, int v, double& ca, double& ce, double& cr) const {
    ca = ce = cr = 0;
    if (!box.contains({u, v})) return;
    const size_t k = static_cast<size_t>(v - box.y) * box.width + (u - box.x);
    const uint64_t ma = masks[0][k], me = masks[1][k], mr = masks[2][k];
    const double n = samples * samples;
    ce = __builtin_popcountll(me) / n;
    ca = __builtin_popcountll(ma & ~me) / n;
    cr = __builtin_popcountll(mr & ~(ma | me)) / n;
  }
  double alpha(int u, int v) const {
    double ca, ce, cr;
    coverage(u, v, ca, ce, cr);
    return ca + ce + kRotorAlpha * cr;
  }
};

namespace {

/// What the texture fields of a region depend on besides the height: the attitude, the
/// environment's textures, clouds, haze and sun (and whether it is above the horizon), and the
/// region. With an equal key, the fields at the nodes computed are the same numbers; the ground
/// transmittance depends on the height too, and which nodes are computed on the horizon.
struct NodeKey {
  double heading = 0, pitch = 0, roll = 0;
  uint64_t seed = 0;
  double tex = 0, gtex = 0, cloud_scale = 0, cloud_cover = 0, visibility = 0, scale_height = 0, haze_factor = 0;
  bool sun_on = false;
  double sun_az = 0, sun_el = 0, glare_radius = 0;
  int x = 0, y = 0, w = 0, h = 0;
  auto tie() const {
    return std::tie(heading, pitch, roll, seed, tex, gtex, cloud_scale, cloud_cover, visibility, scale_height,
                    haze_factor, sun_on, sun_az, sun_el, glare_radius, x, y, w, h);
  }
  bool operator==(const NodeKey& o) const { return tie() == o.tie(); }
};
NodeKey node_key(const Scene& s, const cv::Rect& reg, bool sun) {
  const auto& e = s.environment;
  return {s.pose.heading_rad, s.pose.pitch_rad, s.pose.roll_rad, e.seed, e.texture_scale_rad,
          e.ground_texture_scale_rad, e.cloud_scale_rad, e.cloud_cover, e.haze.sea_level_visibility_m,
          e.haze.scale_height_m, e.thermal.haze_factor, sun, e.sun.azimuth_ned_rad, e.sun.elevation_rad,
          e.glare_saturation_radius_rad, reg.x, reg.y, reg.width, reg.height};
}
/// The node fields of one region of one frame (read-only once made).
struct NodeFields {
  bool valid = false;
  NodeKey key;
  double height = 0;                                   // of gtrans
  std::vector<unsigned char> node_sky, node_ground, node_gtrans;  // nodes computed
  std::vector<float> sky, cloud, ground, gtrans, glare;
  std::vector<unsigned char> glare_far;  // per node row
};

}  // namespace

/// The nodes of the last frame: a frame whose attitude, height and environment are those of the
/// frame before (straight and level flight) reuses them. Shared by copies of a renderer.
struct Renderer::NodeCache {
  std::mutex m;
  std::shared_ptr<NodeFields> last;
  /// The last frame's fields to reuse and update when no render reads them any more (else new,
  /// empty ones; buffers allocated afresh every frame also cost page faults).
  std::shared_ptr<NodeFields> recycle() {
    std::lock_guard<std::mutex> lock(m);
    if (last && last.use_count() == 1) return std::move(last);
    return std::make_shared<NodeFields>();
  }
  void store(std::shared_ptr<NodeFields> f) {
    std::lock_guard<std::mutex> lock(m);
    last = std::move(f);
  }
};

Renderer::Renderer(vision::CameraModel camera, SensorModel sensor)
    : camera_(std::move(camera)), sensor_(sensor), node_cache_(std::make_shared<NodeCache>()) {
  validate(sensor_);
  const int w = camera_.width(), h = camera_.height();
  if (static_cast<uint64_t>(w) * h > UINT32_MAX)
    throw std::invalid_argument("Renderer: image of " + std::to_string(w) + " x " + std::to_string(h) +
                                " pixels exceeds the 32-bit pixel index of the noise");
  const size_t plane = static_cast<size_t>(w) * h;
  rays_.resize(plane * 3);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v)
      for (int u = 0; u < w; ++u) {
        const Vec3 r = camera_.pixel_to_crf_ray(Eigen::Vector2d(u, v));
        const size_t k = static_cast<size_t>(v) * w + u;
        rays_[k] = static_cast<float>(r.x());
        rays_[plane + k] = static_cast<float>(r.y());
        rays_[2 * plane + k] = static_cast<float>(r.z());
      }
  });
  nodes_x_ = (w - 1) / kNodeStep + 2;
  nodes_y_ = (h - 1) / kNodeStep + 2;
  const size_t node_plane = static_cast<size_t>(nodes_x_) * nodes_y_;
  node_rays_.resize(node_plane * 3);
  for (int j = 0; j < nodes_y_; ++j)
    for (int i = 0; i < nodes_x_; ++i) {
      // Nodes just past the last pixel use the pinhole law (outside the calibrated lens area).
      const double u = i * kNodeStep, v = j * kNodeStep;
      Vec3 r;
      if (u <= w - 1 && v <= h - 1) {
        r = camera_.pixel_to_crf_ray(Eigen::Vector2d(u, v));
      } else {
        const auto& k = camera_.intrinsics();
        r = Vec3(1.0, (u - k.cx) / k.fx, (v - k.cy) / k.fy).normalized();
      }
      const size_t k = static_cast<size_t>(j) * nodes_x_ + i;
      node_rays_[k] = static_cast<float>(r.x());
      node_rays_[node_plane + k] = static_cast<float>(r.y());
      node_rays_[2 * node_plane + k] = static_cast<float>(r.z());
    }
  if (sensor_.blur_sigma_px > 0) {
    const int r = static_cast<int>(std::ceil(3.0 * sensor_.blur_sigma_px));
    double sum = 0;
    std::vector<double> k(2 * r + 1);
    for (int i = -r; i <= r; ++i) sum += k[i + r] = std::exp(-0.5 * i * i / (sensor_.blur_sigma_px * sensor_.blur_sigma_px));
    for (double x : k) kernel_.push_back(static_cast<float>(x / sum));
  } else {
    kernel_ = {1.0f};
  }
}

core::Mat3 Renderer::ned_to_crf(const OwnShipPose& p) const {
  return camera_.alignment() * core::m321(p.heading_rad, p.pitch_rad, p.roll_rad);
}

RenderResult Renderer::render(const Scene& scene, uint64_t frame_index) const {
  return render_window(scene, frame_index, cv::Rect(0, 0, camera_.width(), camera_.height()));
}

std::vector<Renderer::Layer> Renderer::rasterise(const Scene& scene, const Mat3& r_cn,
                                                 std::vector<IntruderTruth>& truth) const {
  const auto& env = scene.environment;
  const auto& pose = scene.pose;
  const Mat3 r_bn = core::m321(pose.heading_rad, pose.pitch_rad, pose.roll_rad);
  const cv::Rect image(0, 0, camera_.width(), camera_.height());
  const bool thermal = sensor_.modality == Modality::kThermal;
  std::vector<Layer> layers;
  truth.clear();
  for (size_t n = 0; n < scene.intruders.size(); ++n) {
    const Intruder& in = scene.intruders[n];
    IntruderTruth t;
    t.id = in.id;
    t.type = in.type;
    const Vec3 rel = in.position_ned_m - pose.position_ned_m;
    t.range_m = rel.norm();
    const core::Rae rae = core::cartesian_to_rae(r_bn * rel);
    t.azimuth_brf_rad = rae.azimuth_rad;
    t.elevation_brf_rad = rae.elevation_rad;
    const Vec3 p_crf = r_cn * rel;
    if (auto uv = camera_.project_crf(p_crf)) {
      t.projected_px = *uv;
      t.in_fov = camera_.in_image(*uv) && camera_.pixel_to_crf_ray(*uv).dot(p_crf.normalized()) > std::cos(1e-6);
    }
    const double h_intr = pose.height_agl_m - rel.z();
    const double el_ned = std::atan2(-rel.z(), std::hypot(rel.x(), rel.y()));
    const double ground = ground_intersection_m(pose.height_agl_m, el_ned);
    t.behind_ground = h_intr < 0 || (ground >= 0 && ground < t.range_m);
    const double c_vis = env.haze.transmittance(pose.height_agl_m, std::max(0.0, h_intr), t.range_m);
    t.contrast_transmittance = thermal ? std::pow(c_vis, env.thermal.haze_factor) : c_vis;

    Layer L;
    L.index = static_cast<int>(n);
    L.range = t.range_m;
    L.transmittance = t.contrast_transmittance;
    if (thermal) {
      const double t_local = env.thermal.air_temperature_k - kLapseRateKPerM * (h_intr - pose.height_agl_m);
      L.airframe_value = t_local + env.thermal.airframe_delta_k;
      L.engine_value = t_local + env.thermal.engine_delta_k;
    } else {
      // Visible: an intrinsic contrast against whatever lies behind (sky, cloud or ground),
      // attenuated by C_R below; the airframe carries no absolute luminance of its own.
      L.relative = true;
      L.airframe_value = L.engine_value = env.target_contrast_dn;
    }
    // Project the mesh; triangles with a vertex closer than 1 m in front of the lens are skipped.
    const AircraftMesh& mesh = aircraft_mesh(in.type);
    const Mat3 r_c_body = r_cn * body_to_ned_from_velocity(in.velocity_ned_mps, in.heading_rad);
    struct Tri2 {
      Eigen::Vector2d a, b, c;
      Part part;
    };
    std::vector<Tri2> tris;
    double lo_u = 1e18, lo_v = 1e18, hi_u = -1e18, hi_v = -1e18;
    if (!t.behind_ground && p_crf.x() > 1.0) {
      tris.reserve(mesh.triangles.size());
      for (const Triangle& tr : mesh.triangles) {
        const Vec3 a = p_crf + r_c_body * tr.a, b = p_crf + r_c_body * tr.b, c = p_crf + r_c_body * tr.c;
        if (a.x() < 1.0 || b.x() < 1.0 || c.x() < 1.0) continue;
        const auto pa = camera_.project_crf(a), pb = camera_.project_crf(b), pc = camera_.project_crf(c);
        if (!pa || !pb || !pc) continue;
        tris.push_back({*pa, *pb, *pc, tr.part});
        for (const auto* q : {&*pa, &*pb, &*pc}) {
          lo_u = std::min(lo_u, q->x());
          hi_u = std::max(hi_u, q->x());
          lo_v = std::min(lo_v, q->y());
          hi_v = std::max(hi_v, q->y());
        }
      }
    }
    // Pixel (u, v) covers [u - 0.5, u + 0.5) x [v - 0.5, v + 0.5).
    if (!tris.empty() && hi_u > -0.5 && hi_v > -0.5 && lo_u < image.width - 0.5 && lo_v < image.height - 0.5 &&
        hi_u - lo_u < 4.0 * image.width && hi_v - lo_v < 4.0 * image.height) {
      const int u0 = static_cast<int>(std::floor(lo_u + 0.5)), u1 = static_cast<int>(std::floor(hi_u + 0.5));
      const int v0 = static_cast<int>(std::floor(lo_v + 0.5)), v1 = static_cast<int>(std::floor(hi_v + 0.5));
      L.box = cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1) & image;
      L.samples = std::max(L.box.width, L.box.height) <= 64 ? 8 : 4;
      for (auto& m : L.masks) m.assign(static_cast<size_t>(L.box.area()), 0);
      const int ns = L.samples;
      for (const Tri2& tr : tris) {
        const double area = (tr.b - tr.a).x() * (tr.c - tr.a).y() - (tr.b - tr.a).y() * (tr.c - tr.a).x();
        if (std::abs(area) < 1e-12) continue;
        const double sgn = area > 0 ? 1.0 : -1.0;
        const int tu0 = std::max(L.box.x, static_cast<int>(std::floor(std::min({tr.a.x(), tr.b.x(), tr.c.x()}) + 0.5)));
        const int tu1 = std::min(L.box.x + L.box.width - 1,
                                 static_cast<int>(std::floor(std::max({tr.a.x(), tr.b.x(), tr.c.x()}) + 0.5)));
        const int tv0 = std::max(L.box.y, static_cast<int>(std::floor(std::min({tr.a.y(), tr.b.y(), tr.c.y()}) + 0.5)));
        const int tv1 = std::min(L.box.y + L.box.height - 1,
                                 static_cast<int>(std::floor(std::max({tr.a.y(), tr.b.y(), tr.c.y()}) + 0.5)));
        auto edge = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, double x, double y) {
          return (q.x() - p.x()) * (y - p.y()) - (q.y() - p.y()) * (x - p.x());
        };
        auto& mask = L.masks[static_cast<int>(tr.part)];
        for (int v = tv0; v <= tv1; ++v)
          for (int u = tu0; u <= tu1; ++u) {
            uint64_t bits = 0;
            for (int sy = 0; sy < ns; ++sy) {
              const double y = v - 0.5 + (sy + 0.5) / ns;
              for (int sx = 0; sx < ns; ++sx) {
                const double x = u - 0.5 + (sx + 0.5) / ns;
                if (sgn * edge(tr.a, tr.b, x, y) >= 0 && sgn * edge(tr.b, tr.c, x, y) >= 0 &&
                    sgn * edge(tr.c, tr.a, x, y) >= 0)
                  bits |= uint64_t{1} << (sy * ns + sx);
              }
            }
            mask[static_cast<size_t>(v - L.box.y) * L.box.width + (u - L.box.x)] |= bits;
          }
      }
      // Silhouette truth over the whole frame.
      double sw = 0, su = 0, sv = 0;
      int bu0 = INT32_MAX, bv0 = INT32_MAX, bu1 = -1, bv1 = -1;
      for (int v = L.box.y; v < L.box.y + L.box.height; ++v)
        for (int u = L.box.x; u < L.box.x + L.box.width; ++u) {
          const double a = L.alpha(u, v);
          if (a <= 0) continue;
          sw += a;
          su += a * u;
          sv += a * v;
          bu0 = std::min(bu0, u);
          bv0 = std::min(bv0, v);
          bu1 = std::max(bu1, u);
          bv1 = std::max(bv1, v);
        }
      if (sw > 0) {
        L.drawn = true;
        t.area_px = sw;
        t.centroid_px = Eigen::Vector2d(su / sw, sv / sw);
        t.bbox = cv::Rect(bu0, bv0, bu1 - bu0 + 1, bv1 - bv0 + 1);
      }
    }
    truth.push_back(t);
    layers.push_back(std::move(L));
  }
  // Occlusion by nearer intruders, then far-to-near drawing order.
  for (auto& li : layers) {
    IntruderTruth& t = truth[li.index];
    if (!li.drawn) continue;
    double total = 0, seen = 0;
    for (int v = li.box.y; v < li.box.y + li.box.height; ++v)
      for (int u = li.box.x; u < li.box.x + li.box.width; ++u) {
        const double a = li.alpha(u, v);
        if (a <= 0) continue;
        double pass = 1;
        for (const auto& lj : layers)
          if (lj.drawn && lj.range < li.range) pass *= 1.0 - std::min(1.0, lj.alpha(u, v));
        total += a;
        seen += a * pass;
      }
    t.unoccluded_fraction = total > 0 ? seen / total : 0;
    t.visible = t.in_fov && !t.behind_ground && t.unoccluded_fraction >= 0.5 && t.area_px > 0;
  }
  std::sort(layers.begin(), layers.end(), [](const Layer& a, const Layer& b) { return a.range > b.range; });
  return layers;
}

namespace {

/// What the per-pixel passes need of a frame, in single precision.
struct PixelParams {
  float m20 = 0, m21 = 0, m22 = 0;   // row 2 of CRF -> NED: d_z = m2 . ray
  float sin_dip = 0, inv_cos_dip = 1, inv_ifov = 1;
  // background
  float sky_mean = 0, sky_gain = 0, sky_std = 0;
  float cloud_mean = 0, cloud_std = 0, ground_mean = 0, ground_std = 0, horizon_sky = 0;
  float t_air = 0, log_one_minus_eps = 0;  // thermal sky law
  int cloud_mode = 0;                      // 0 none, 1 partial (smoothstep), 2 overcast
  float cloud_e0 = 0, cloud_inv_width = 0;
  // sun
  bool sun = false;
  float sx = 0, sy = 0, sz = 0;  // sun direction in CRF
  float sun_vis = 0, sat_value = 0, glare_radius = 0, sun_value = 0;
  float tint_sky[3] = {1, 1, 1}, tint_ground[3] = {1, 1, 1};
};

inline float ground_coverage(const PixelParams& P, float rz_dot, float& above) {
  float sin_el = -rz_dot;
  sin_el = fast::clamp(sin_el, -1.0f, 1.0f);
  above = (sin_el + P.sin_dip) * P.inv_cos_dip;
  const float g = 0.5f - above * P.inv_ifov;
  return fast::clamp(g, 0.0f, 1.0f);
}

/// Angle between the ray (x, y, z) and the sun, from atan2(|r x s|, r . s): accurate also a few
/// microradians from it.
__attribute__((always_inline)) inline float sun_angle(const PixelParams& P, float x, float y, float z) {
  const float cx = y * P.sz - z * P.sy, cy = z * P.sx - x * P.sz, cz = x * P.sy - y * P.sx;
  return fast::atan2_upper(std::sqrt(cx * cx + cy * cy + cz * cz), x * P.sx + y * P.sy + z * P.sz);
}

/// The sun's glare at angle theta from it: (glare_radius / theta)^2 of the saturation value,
/// theta no smaller than the sun's radius.
__attribute__((always_inline)) inline float glare_at(const PixelParams& P, float theta) {
  const float th = theta > static_cast<float>(kSunRadiusRad) ? theta : static_cast<float>(kSunRadiusRad);
  const float q = P.glare_radius / th;
  return P.sun_vis * P.sat_value * q * q;
}

/// Background radiance of n pixels of one row (sky, cloud, sun disk, ground; no intruders and
/// no glare), per channel plane, and the glare separately (it is added after the intruders).
/// Inputs: rays, and per pixel the node-interpolated fields zs (sky), zg (ground/cloud texture),
/// zc (cloud), gt (ground transmittance).
template <Modality kMode, int kCloud, bool kSun>
DSAA_ROW_KERNEL void background_row(const PixelParams& params, int n, const float* __restrict rx, const float* __restrict ry,
                    const float* __restrict rz, const float* __restrict zs, const float* __restrict zg,
                    const float* __restrict zc, const float* __restrict gt, float* __restrict out0,
                    float* __restrict out1, float* __restrict out2, float* __restrict glare) {
  const PixelParams P = params;  // a local copy: the outputs cannot alias it
  for (int i = 0; i < n; ++i) {
    float above;
    const float gcov = ground_coverage(P, P.m20 * rx[i] + P.m21 * ry[i] + P.m22 * rz[i], above);
    float a_cloud = 0.0f;
    if (kCloud == 2) {
      a_cloud = 1.0f;
    } else if (kCloud == 1) {
      float t = (zc[i] - P.cloud_e0) * P.cloud_inv_width;
      t = fast::clamp(t, 0.0f, 1.0f);
      a_cloud = t * t * (3.0f - 2.0f * t);
    }
    float sky, cloud, gnd;
    const float el_above = above > 0.0f ? above : 0.0f;
    if (kMode == Modality::kThermal) {
      float sin_el = -(P.m20 * rx[i] + P.m21 * ry[i] + P.m22 * rz[i]);
      sin_el = sin_el > 1.0f ? 1.0f : sin_el;
      const float e = 1.0f - fast::exp(P.log_one_minus_eps / (sin_el > 0.0f ? sin_el : 1.0f));
      const float t_sky = sin_el > 0.0f ? P.t_air * std::sqrt(std::sqrt(e)) : P.t_air;
      sky = t_sky + P.sky_std * zs[i];
      cloud = P.cloud_mean + P.cloud_std * zg[i];
      gnd = P.ground_mean + P.ground_std * zg[i];
      gnd = gt[i] * gnd + (1.0f - gt[i]) * P.t_air;
    } else {
      sky = P.sky_mean * (1.0f + P.sky_gain * (fast::exp(el_above * (-1.0f / 0.12f)) - 0.5f)) + P.sky_std * zs[i];
      cloud = P.cloud_mean + P.cloud_std * zg[i];
      gnd = P.ground_mean + P.ground_std * zg[i];
      gnd = gt[i] * gnd + (1.0f - gt[i]) * P.horizon_sky;
    }
    float sun_disk = 0.0f, gl = 0.0f;
    if (kSun) {
      const float theta = sun_angle(P, rx[i], ry[i], rz[i]);
      float d = 0.5f + (static_cast<float>(kSunRadiusRad) - theta) * P.inv_ifov;
      d = fast::clamp(d, 0.0f, 1.0f);
      sun_disk = d * (1.0f - 0.9f * a_cloud);
      gl = glare_at(P, theta);
    }
    glare[i] = gl;
    auto channel = [&](int c) {
      float x = (1.0f - a_cloud) * sky * P.tint_sky[c] + a_cloud * cloud;
      x = x * (1.0f - sun_disk) + sun_disk * P.sun_value;
      return x * (1.0f - gcov) + gcov * gnd * P.tint_ground[c];
    };
    out0[i] = channel(0);
    if (kMode == Modality::kColor) {
      out1[i] = channel(1);
      out2[i] = channel(2);
    }
  }
}

/// background_row with the frame's invariants (modality, cloud mode, sun) as template arguments.
template <Modality kMode>
void background_row_for(const PixelParams& P, bool sun, int n, const float* rx, const float* ry, const float* rz,
                        const float* zs, const float* zg, const float* zc, const float* gt, float* o0, float* o1,
                        float* o2, float* glare) {
  using F = void (*)(const PixelParams&, int, const float*, const float*, const float*, const float*, const float*,
                     const float*, const float*, float*, float*, float*, float*);
  static constexpr F table[3][2] = {{background_row<kMode, 0, false>, background_row<kMode, 0, true>},
                                    {background_row<kMode, 1, false>, background_row<kMode, 1, true>},
                                    {background_row<kMode, 2, false>, background_row<kMode, 2, true>}};
  table[P.cloud_mode][sun ? 1 : 0](P, n, rx, ry, rz, zs, zg, zc, gt, o0, o1, o2, glare);
}

/// The glare of background_row at n texture nodes, and their angles to the sun.
DSAA_ROW_KERNEL void glare_nodes(const PixelParams& params, int n, const float* __restrict rx, const float* __restrict ry,
                                 const float* __restrict rz, float* __restrict theta, float* __restrict glare) {
  const PixelParams P = params;
  for (int i = 0; i < n; ++i) {
    theta[i] = sun_angle(P, rx[i], ry[i], rz[i]);
    glare[i] = glare_at(P, theta[i]);
  }
}

/// dst[i] = sum_k kern[k] src[i + k] (k = 0..taps-1 in this order, as the border path).
DSAA_ROW_KERNEL void convolve_row(int n, const float* __restrict src, const float* __restrict kern, int taps, float* __restrict dst) {
  if (taps == 7) {  // the default PSF in one pass, the same sum in the same order
    const float w0 = kern[0], w1 = kern[1], w2 = kern[2], w3 = kern[3], w4 = kern[4], w5 = kern[5], w6 = kern[6];
    for (int i = 0; i < n; ++i) {
      float a = 0.0f;
      a += w0 * src[i];
      a += w1 * src[i + 1];
      a += w2 * src[i + 2];
      a += w3 * src[i + 3];
      a += w4 * src[i + 4];
      a += w5 * src[i + 5];
      a += w6 * src[i + 6];
      dst[i] = a;
    }
    return;
  }
  for (int i = 0; i < n; ++i) dst[i] = 0.0f;
  for (int k = 0; k < taps; ++k) {
    const float w = kern[k];
    const float* s = src + k;
    for (int i = 0; i < n; ++i) dst[i] += w * s[i];
  }
}

/// Column blur: dst[i] = sum_k kern[k] rows[k][i].
/// The default PSF (sigma 0.7 px: 7 taps) in one pass, the same sum in the same order.
DSAA_ROW_KERNEL void convolve_rows7(int n, const float* const* rows, const float* __restrict kern, float* __restrict dst) {
  const float* __restrict r0 = rows[0];
  const float* __restrict r1 = rows[1];
  const float* __restrict r2 = rows[2];
  const float* __restrict r3 = rows[3];
  const float* __restrict r4 = rows[4];
  const float* __restrict r5 = rows[5];
  const float* __restrict r6 = rows[6];
  const float w0 = kern[0], w1 = kern[1], w2 = kern[2], w3 = kern[3], w4 = kern[4], w5 = kern[5], w6 = kern[6];
  for (int i = 0; i < n; ++i) {
    float a = 0.0f;
    a += w0 * r0[i];
    a += w1 * r1[i];
    a += w2 * r2[i];
    a += w3 * r3[i];
    a += w4 * r4[i];
    a += w5 * r5[i];
    a += w6 * r6[i];
    dst[i] = a;
  }
}

DSAA_ROW_KERNEL void convolve_rows(int n, const float* const* rows, const float* __restrict kern, int taps, float* __restrict dst) {
  if (taps == 7) {
    convolve_rows7(n, rows, kern, dst);
    return;
  }
  for (int i = 0; i < n; ++i) dst[i] = 0.0f;
  for (int k = 0; k < taps; ++k) {
    const float w = kern[k];
    const float* s = rows[k];
    for (int i = 0; i < n; ++i) dst[i] += w * s[i];
  }
}

/// z[i] = standard normal deviate of full-frame pixel pix0 + i; the pixels 2m, 2m + 1 share one
/// Box-Muller draw. Writes z[-1] and z[n] too when the row starts or ends inside a pair.
DSAA_ROW_KERNEL void gaussian_row(const fast::NoiseKey key, uint32_t pix0, int n, float* __restrict z) {
  const uint32_t m0 = pix0 >> 1;
  const int lead = static_cast<int>(pix0 & 1);
  const int pairs = (lead + n + 1) >> 1;
  float* zz = z - lead;  // zz[2 p] is pixel 2 (m0 + p)
  for (int p = 0; p < pairs; ++p) fast::pair_gaussians(key, m0 + static_cast<uint32_t>(p), zz[2 * p], zz[2 * p + 1]);
}

/// Visible: shot + read noise (z: the pixels' standard normal deviates, unused without noise),
/// rounding, 8-bit clamp.
template <bool noise>
DSAA_ROW_KERNEL void quantise_visible(int n, const float* __restrict s, const float* __restrict z, float g, float read2,
                                      uint8_t* __restrict out) {
  const float inv_g = 1.0f / g;
  for (int i = 0; i < n; ++i) {
    float dn = s[i];
    if (noise) {
      const float sig = s[i] > 0.0f ? s[i] : 0.0f;
      dn += z[i] * std::sqrt(sig * g + read2) * inv_g;
    }
    dn = fast::clamp(dn, 0.0f, 255.0f);
    out[i] = static_cast<uint8_t>(static_cast<int32_t>(dn + 0.5f));
  }
}

/// Thermal: NETD noise, rounding, 14-bit clamp.
template <bool noise>
DSAA_ROW_KERNEL void quantise_thermal(int n, const float* __restrict s, const float* __restrict z, float counts_at_air,
                                      float counts_per_k, float t_air, float noise_counts, uint16_t* __restrict out) {
  for (int i = 0; i < n; ++i) {
    float c = counts_at_air + counts_per_k * (s[i] - t_air);
    if (noise) c += z[i] * noise_counts;
    c = fast::clamp(c, 0.0f, 16383.0f);
    out[i] = static_cast<uint16_t>(static_cast<int32_t>(c + 0.5f));
  }
}

/// Bilinear interpolation of a node field along one pixel row: the two node rows j, j + 1 at
/// vertical fraction fy, then horizontally at fractions 0, 1/4, 2/4, 3/4 within each cell.
/// out[4 i + q] for nodes i = 0..gw-2 (pixel u = 4 (gi0 + i) + q).
DSAA_ROW_KERNEL void node_row(const float* f, int gw, int j, float fy, float* col, float* out) {
  const float* a = f + static_cast<size_t>(j) * gw;
  const float* b = a + gw;
  for (int i = 0; i < gw; ++i) col[i] = a[i] + (b[i] - a[i]) * fy;
  for (int i = 0; i + 1 < gw; ++i) {
    const float v0 = col[i], d = col[i + 1] - col[i];
    out[4 * i] = v0;
    out[4 * i + 1] = v0 + d * 0.25f;
    out[4 * i + 2] = v0 + d * 0.5f;
    out[4 * i + 3] = v0 + d * 0.75f;
  }
}

/// f(i) for i = i0..i1: the texture-node loops, compiled for AVX2 too (the scalar double fbm3
/// runs ~30 % faster with AVX2's rounding and wider registers; same IEEE operations).
template <class F>
DSAA_ROW_KERNEL void for_each_node(int i0, int i1, F& f) {
  for (int i = i0; i <= i1; ++i) f(i);
}

/// Per-thread scratch, reused from frame to frame (a frame's buffers are megabytes; fresh ones
/// cost page faults every frame).
struct Scratch {
  std::vector<float> tmp;                            // row-blurred radiance, planes
  std::vector<float> node_theta;
  std::vector<unsigned char> cell_sky, cell_ground, node_sky, node_ground, node_gtrans;
  template <class T>
  static T* sized(std::vector<T>& v, size_t n) {
    if (v.size() < n) v.resize(n);
    return v.data();
  }
};
Scratch& scratch() {
  static thread_local Scratch s;
  return s;
}
/// Row buffers of one worker, for one stripe of rows.
struct RowBuffers {
  std::vector<float> buf;
  float* get(size_t n) {
    if (buf.size() < n) buf.resize(n);
    return buf.data();
  }
};
RowBuffers& row_buffers() {
  static thread_local RowBuffers b;
  return b;
}

}  // namespace

/// The state render_window's steps share (renderer.hpp: Renderer::Window).
struct Renderer::Window {
  explicit Window(const Scene& s) : scene(s) {}
  const Scene& scene;
  RenderResult out;
  int W = 0, H = 0;
  cv::Rect roi;
  bool thermal = false, colour = false;
  int nch = 1;
  FrameSetup fs;
  Mat3 r_cn;
  PixelParams P;
  std::vector<Layer> layers;
  // The region rendered before blurring and the pixels' lines of sight.
  int r = 0;
  cv::Rect reg;
  const float *ray_x = nullptr, *ray_y = nullptr, *ray_z = nullptr;
  // The node grid of the region and its fields (kept alive while the rows read them).
  int gi0 = 0, gj0 = 0, gw = 0;
  bool partial_cloud = false;
  std::shared_ptr<const NodeFields> fields;
  // Row-blurred radiance, planes of reg.height x roi.width.
  float* tmp = nullptr;
  size_t tmp_plane = 0;

  /// The cloud field at a direction (normalised fBm).
  double cloud_field(double x, double y, double z, LatticeCache* cache = nullptr) const {
    const auto& env = scene.environment;
    const double k_cloud = 1.0 / env.cloud_scale_rad;
    const auto& cstat = cloud_stats();
    return (fbm3(env.seed ^ kCloudSalt, x * k_cloud, y * k_cloud, z * k_cloud, kCloudOctaves, cache) - cstat.mean) /
           cstat.stdev;
  }
};

RenderResult Renderer::render_window(const Scene& scene, uint64_t frame_index, cv::Rect roi_in) const {
  Window w(scene);
  frame_constants(w, roi_in);  // validation, the frame's geometry, sun and clouds, the intruders' layers, PixelParams
  blur_region(w);              // the region rendered before blurring: roi plus the kernel radius
  node_fields(w);              // 1-2: the texture, cloud, ground transmittance and glare nodes the region reads
  background_rows(w);          // 3: background, intruders, glare and the row PSF of every region row
  sensor_columns(w, frame_index);  // 4: the column PSF, the Bayer channel, sensor noise, quantisation
  return std::move(w.out);
}

void Renderer::frame_constants(Window& w, cv::Rect roi_in) const {
  const Scene& scene = w.scene;
  validate(scene.pose);
  validate(scene.environment);
  for (const auto& in : scene.intruders) validate(in);
  const int W = camera_.width(), H = camera_.height();
  w.W = W;
  w.H = H;
  const cv::Rect roi = w.roi = roi_in & cv::Rect(0, 0, W, H);
  if (roi.empty())
    throw std::invalid_argument("render_window: roi (" + std::to_string(roi_in.x) + ", " + std::to_string(roi_in.y) +
                                ", " + std::to_string(roi_in.width) + " x " + std::to_string(roi_in.height) +
                                ") does not intersect the image");
  const auto& env = scene.environment;
  const bool thermal = w.thermal = sensor_.modality == Modality::kThermal;
  const bool colour = w.colour = sensor_.modality == Modality::kColor;
  w.nch = colour ? 3 : 1;

  RenderResult& out = w.out;
  out.roi = roi;
  FrameSetup& fs = w.fs;
  const Mat3 r_cn = w.r_cn = ned_to_crf(scene.pose);
  fs.r_nc = r_cn.transpose();
  fs.dip = horizon_dip_rad(scene.pose.height_agl_m);
  fs.sin_dip = std::sin(fs.dip);
  out.horizon_dip_rad = fs.dip;
  fs.ifov = 1.0 / camera_.intrinsics().fy;
  const auto& cstat = cloud_stats();
  auto cloud_field = [&](double x, double y, double z) { return w.cloud_field(x, y, z); };
  if (env.cloud_cover > 0) fs.cloud_threshold = env.cloud_cover >= 1 ? -1e9 : cstat.quantile(1.0 - env.cloud_cover);
  auto cloud_alpha = [&](double field) {
    if (env.cloud_cover <= 0) return 0.0;
    if (env.cloud_cover >= 1) return 1.0;
    return smoothstep(fs.cloud_threshold - kCloudEdge, fs.cloud_threshold + kCloudEdge, field);
  };
  if (env.sun.enabled && env.sun.elevation_rad > -fs.dip) {
    fs.sun_ned = core::los_unit(env.sun.azimuth_ned_rad, env.sun.elevation_rad);
    fs.sun_visibility = 1.0 - 0.9 * cloud_alpha(cloud_field(fs.sun_ned.x(), fs.sun_ned.y(), fs.sun_ned.z()));
  }

  std::vector<IntruderTruth> truth;
  w.layers = rasterise(scene, r_cn, truth);
  out.truth = std::move(truth);

  // Per-pixel constants.
  PixelParams& P = w.P;
  P.m20 = static_cast<float>(fs.r_nc(2, 0));
  P.m21 = static_cast<float>(fs.r_nc(2, 1));
  P.m22 = static_cast<float>(fs.r_nc(2, 2));
  P.sin_dip = static_cast<float>(fs.sin_dip);
  P.inv_cos_dip = static_cast<float>(1.0 / std::cos(fs.dip));
  P.inv_ifov = static_cast<float>(1.0 / fs.ifov);
  const double t_air = env.thermal.air_temperature_k;
  P.t_air = static_cast<float>(t_air);
  if (thermal) {
    P.sky_std = static_cast<float>(env.thermal.sky_std_k);
    P.cloud_mean = static_cast<float>(t_air + env.thermal.cloud_delta_k);
    P.cloud_std = 0.5f;
    P.ground_mean = static_cast<float>(t_air + env.thermal.ground_delta_k);
    P.ground_std = static_cast<float>(env.thermal.ground_std_k);
    P.log_one_minus_eps = static_cast<float>(std::log(1.0 - env.thermal.zenith_emissivity));
  } else {
    P.sky_mean = static_cast<float>(env.sky_mean_dn);
    P.sky_gain = static_cast<float>(env.sky_horizon_gain);
    P.sky_std = static_cast<float>(env.sky_std_dn);
    P.cloud_mean = static_cast<float>(env.cloud_mean_dn);
    P.cloud_std = static_cast<float>(env.cloud_std_dn);
    P.ground_mean = static_cast<float>(env.ground_mean_dn);
    P.ground_std = static_cast<float>(env.ground_std_dn);
    P.horizon_sky = static_cast<float>(env.sky_mean_dn * (1.0 + 0.5 * env.sky_horizon_gain));
  }
  P.cloud_mode = env.cloud_cover <= 0 ? 0 : env.cloud_cover >= 1 ? 2 : 1;
  P.cloud_e0 = static_cast<float>(fs.cloud_threshold - kCloudEdge);
  P.cloud_inv_width = static_cast<float>(1.0 / (2 * kCloudEdge));
  P.sun = fs.sun_visibility > 0;
  if (P.sun) {
    const Vec3 s_crf = r_cn * fs.sun_ned;
    P.sx = static_cast<float>(s_crf.x());
    P.sy = static_cast<float>(s_crf.y());
    P.sz = static_cast<float>(s_crf.z());
  }
  P.sun_vis = static_cast<float>(fs.sun_visibility);
  P.sat_value = static_cast<float>(thermal ? (16383.0 - sensor_.counts_at_air) / sensor_.counts_per_kelvin : 255.0);
  P.glare_radius = static_cast<float>(thermal ? 0.15 * env.glare_saturation_radius_rad : env.glare_saturation_radius_rad);
  P.sun_value = static_cast<float>(thermal ? t_air + kSunDiskK : kSunDiskDn);
  if (colour)
    for (int c = 0; c < 3; ++c) {
      P.tint_sky[c] = static_cast<float>(kSkyTint[c]);
      P.tint_ground[c] = static_cast<float>(kGroundTint[c]);
    }

}

void Renderer::blur_region(Window& w) const {
  const cv::Rect roi = w.roi;
  // Region rendered before blurring: roi plus the kernel radius, clipped to the image.
  w.r = static_cast<int>(kernel_.size() / 2);
  const int r = w.r;
  w.reg = cv::Rect(roi.x - r, roi.y - r, roi.width + 2 * r, roi.height + 2 * r) & cv::Rect(0, 0, w.W, w.H);
  const size_t plane = static_cast<size_t>(w.W) * w.H;
  w.ray_x = rays_.data();
  w.ray_y = w.ray_x + plane;
  w.ray_z = w.ray_y + plane;

}

void Renderer::node_fields(Window& w) const {
  const Scene& scene = w.scene;
  const auto& env = scene.environment;
  const int W = w.W;
  const cv::Rect reg = w.reg;
  const bool thermal = w.thermal;
  const PixelParams& P = w.P;
  const FrameSetup& fs = w.fs;
  const float *ray_x = w.ray_x, *ray_y = w.ray_y, *ray_z = w.ray_z;
  const double k_tex = 1.0 / env.texture_scale_rad;
  const double k_gtex = 1.0 / env.ground_texture_scale_rad;
  const auto& tstat = texture_stats();
  // 1. Which texture nodes any pixel of the region uses: a pixel reads the four nodes of its
  // 4 x 4 cell, the sky texture only if it sees sky (ground coverage < 1), the ground texture
  // and transmittance only if it sees ground (or cloud, whose texture is the ground field).
  // Unused nodes hold 0 and are only ever multiplied by an exact 0, so the pixels do not depend
  // on which nodes a window computes.
  const int gi0 = w.gi0 = reg.x / kNodeStep, gi1 = (reg.x + reg.width - 1) / kNodeStep + 1;
  const int gj0 = w.gj0 = reg.y / kNodeStep, gj1 = (reg.y + reg.height - 1) / kNodeStep + 1;
  const int gw = w.gw = gi1 - gi0 + 1, gh = gj1 - gj0 + 1;
  const int cw = gw - 1, ch = gh - 1;  // cells
  Scratch& S = scratch();
  const size_t nodes = static_cast<size_t>(gw) * gh;
  const bool partial_cloud = w.partial_cloud = env.cloud_cover > 0 && env.cloud_cover < 1;
  const size_t node_plane = static_cast<size_t>(nodes_x_) * nodes_y_;
  // The fields of the frame before are kept (NodeCache): with the same attitude and environment
  // (straight flight; the noise, the intruders and the height still change) a field is reused
  // where the same nodes are needed, the same numbers; the ground transmittance also needs the
  // same height.
  const NodeKey nkey = node_key(scene, reg, P.sun);
  std::shared_ptr<NodeFields> made = node_cache_->recycle();
  const bool same_view = made->valid && made->key == nkey;
  made->valid = false;  // until written below
  made->key = nkey;
  // Every node of the region is written below (glare only with the sun, read only then).
  for (auto* v : {&made->sky, &made->cloud, &made->ground, &made->gtrans, &made->glare}) v->resize(nodes);
  unsigned char* cell_sky = Scratch::sized(S.cell_sky, static_cast<size_t>(cw) * ch);
  unsigned char* cell_ground = Scratch::sized(S.cell_ground, static_cast<size_t>(cw) * ch);
  // A cell's flags come from the angle above the horizon at the corner pixels of its part of
  // the region, widened by 2 px (the angle is smooth: over 3 px it departs from its corner range
  // by far less than that). Flags may only err towards computing a node no pixel needs.
  const float flag_margin = 2.0f / P.inv_ifov;
  const float half_px = 0.5f / P.inv_ifov;
  cv::parallel_for_(cv::Range(0, ch), [&](const cv::Range& cells) {
    for (int cj = cells.start; cj < cells.end; ++cj) {
      const int v0 = std::max(reg.y, (gj0 + cj) * kNodeStep), v1 = std::min(reg.y + reg.height, (gj0 + cj + 1) * kNodeStep) - 1;
      for (int ci = 0; ci < cw; ++ci) {
        const int u0 = std::max(reg.x, (gi0 + ci) * kNodeStep), u1 = std::min(reg.x + reg.width, (gi0 + ci + 1) * kNodeStep) - 1;
        float lo = 1e30f, hi = -1e30f;
        for (const int v : {v0, v1})
          for (const int u : {u0, u1}) {
            const size_t o = static_cast<size_t>(v) * W + u;
            float above;
            ground_coverage(P, P.m20 * ray_x[o] + P.m21 * ray_y[o] + P.m22 * ray_z[o], above);
            lo = std::min(lo, above);
            hi = std::max(hi, above);
          }
        const size_t c = static_cast<size_t>(cj) * cw + ci;
        cell_sky[c] = hi > -half_px - flag_margin;    // some pixel may have ground coverage < 1
        cell_ground[c] = lo < half_px + flag_margin;  // some pixel may have ground coverage > 0
      }
    }
  });
  float* f_sky = made->sky.data();
  float* f_cloud = made->cloud.data();
  float* f_ground = made->ground.data();
  float* f_gtrans = made->gtrans.data();
  unsigned char* node_sky = Scratch::sized(S.node_sky, nodes);
  unsigned char* node_ground = Scratch::sized(S.node_ground, nodes);
  unsigned char* node_gtrans = Scratch::sized(S.node_gtrans, nodes);
  auto spread = [&](const unsigned char* cell, unsigned char* node) {
    std::fill(node, node + nodes, 0);
    for (int cj = 0; cj < ch; ++cj)
      for (int ci = 0; ci < cw; ++ci)
        if (cell[static_cast<size_t>(cj) * cw + ci]) {
          const size_t k = static_cast<size_t>(cj) * gw + ci;
          node[k] = node[k + 1] = node[k + gw] = node[k + gw + 1] = 1;
        }
  };
  spread(cell_sky, node_sky);
  spread(cell_ground, node_gtrans);
  // Aerial perspective (Koschmieder): the ground seen at slant distance d keeps C_R(d) of its
  // contrast and takes (1 - C_R) of the horizon sky's luminance. Rays that miss the ground
  // (the one-pixel horizon transition) use the distance to the geometric horizon.
  const double horizon_distance_m =
      std::sqrt(scene.pose.height_agl_m * (2 * kEarthRadiusM + scene.pose.height_agl_m));
  const HazePath ground_path = env.haze.path(scene.pose.height_agl_m, 0.0);
  auto ground_transmittance = [&](const Vec3& d) {
    double dist = ground_intersection_sin_m(scene.pose.height_agl_m, std::clamp(-d.z(), -1.0, 1.0));
    if (!(dist >= 0)) dist = horizon_distance_m;
    const double c = ground_path.transmittance(dist);
    return thermal ? std::pow(c, env.thermal.haze_factor) : c;
  };
  auto node_dir = [&](int j, int i) {
    const size_t k = static_cast<size_t>(j) * nodes_x_ + i;
    return Vec3(fs.r_nc * Vec3(node_rays_[k], node_rays_[node_plane + k], node_rays_[2 * node_plane + k]));
  };
  const auto same_nodes = [&](const std::vector<unsigned char>& kept, const unsigned char* now) {
    return same_view && kept.size() == nodes && std::equal(kept.begin(), kept.end(), now);
  };
  // 2a. Sky and cloud fields where sky is seen.
  if (!same_nodes(made->node_sky, node_sky))
  cv::parallel_for_(cv::Range(gj0, gj1 + 1), [&](const cv::Range& rows) {
    LatticeCache sky_cache[kTextureOctaves], cloud_cache[kCloudOctaves];
    for (int j = rows.start; j < rows.end; ++j) {
      auto node = [&](int i) {
        const size_t k = static_cast<size_t>(j - gj0) * gw + (i - gi0);
        f_sky[k] = f_cloud[k] = 0.f;
        if (!node_sky[k]) return;
        const Vec3 d = node_dir(j, i);
        f_sky[k] = static_cast<float>((fbm3(env.seed ^ kSkySalt, d.x() * k_tex, d.y() * k_tex, d.z() * k_tex,
                                            kTextureOctaves, sky_cache) -
                                       tstat.mean) /
                                      tstat.stdev);
        if (partial_cloud) f_cloud[k] = static_cast<float>(w.cloud_field(d.x(), d.y(), d.z(), cloud_cache));
      };
      for_each_node(gi0, gi1, node);
    }
  });
  // Cells where cloud may show need the ground field too (cloud texture). A cell's cloud
  // alpha is > 0 only where the interpolated field exceeds the lower edge; the margin covers
  // rounding of the interpolation.
  if (env.cloud_cover >= 1) {
    for (int c = 0; c < cw * ch; ++c) cell_ground[c] |= cell_sky[c];
  } else if (partial_cloud) {
    const float e0 = P.cloud_e0 - 1e-3f;
    for (int cj = 0; cj < ch; ++cj)
      for (int ci = 0; ci < cw; ++ci) {
        const size_t c = static_cast<size_t>(cj) * cw + ci, k = static_cast<size_t>(cj) * gw + ci;
        if (cell_sky[c] && std::max({f_cloud[k], f_cloud[k + 1], f_cloud[k + gw], f_cloud[k + gw + 1]}) > e0)
          cell_ground[c] = 1;
      }
  }
  spread(cell_ground, node_ground);
  // 2b. Ground texture and transmittance.
  const bool ground_kept = same_nodes(made->node_ground, node_ground);
  const bool gtrans_kept = same_nodes(made->node_gtrans, node_gtrans) && made->height == scene.pose.height_agl_m;
  if (!ground_kept || !gtrans_kept)
  cv::parallel_for_(cv::Range(gj0, gj1 + 1), [&](const cv::Range& rows) {
    LatticeCache ground_cache[kTextureOctaves];
    for (int j = rows.start; j < rows.end; ++j) {
      auto node = [&](int i) {
        const size_t k = static_cast<size_t>(j - gj0) * gw + (i - gi0);
        const bool g = !ground_kept, t = !gtrans_kept;
        if (g) f_ground[k] = 0.f;
        if (t) f_gtrans[k] = 0.f;
        if (!(g && node_ground[k]) && !(t && node_gtrans[k])) return;
        const Vec3 d = node_dir(j, i);
        if (g && node_ground[k])
          f_ground[k] = static_cast<float>((fbm3(env.seed ^ kGroundSalt, d.x() * k_gtex, d.y() * k_gtex,
                                                 d.z() * k_gtex, kTextureOctaves, ground_cache) -
                                            tstat.mean) /
                                           tstat.stdev);
        if (t && node_gtrans[k]) f_gtrans[k] = static_cast<float>(ground_transmittance(d));
      };
      for_each_node(gi0, gi1, node);
    }
  });

  // 2c. Far from the sun the glare (r_sat / theta)^2 is smooth: in rows whose pixels all lie more
  // than kGlareFarRad from it, it is interpolated from the nodes like the textures (error below
  // 0.003 DN or 0.006 counts: a quarter of the node step squared times its second derivative)
  // and the per-pixel angle to the sun, half of the background's work, is skipped. The sun disk
  // is 0 there either way. A node row is far when all its nodes are farther than that plus a
  // cell diagonal (8 px).
  constexpr float kGlareFarRad = 0.5f;
  float* f_glare = made->glare.data();
  if (!same_view) made->glare_far.assign(static_cast<size_t>(gh), 0);
  unsigned char* glare_far = made->glare_far.data();
  if (P.sun && !same_view) {
    // Whole node rows, whatever the region: a window decides as the full frame does.
    float* theta = Scratch::sized(S.node_theta, 2 * static_cast<size_t>(nodes_x_));
    float* glare_line = theta + nodes_x_;
    const float margin = 8.0f / P.inv_ifov;
    for (int j = gj0; j <= gj1; ++j) {
      const size_t k0 = static_cast<size_t>(j) * nodes_x_;
      glare_nodes(P, nodes_x_, node_rays_.data() + k0, node_rays_.data() + node_plane + k0,
                  node_rays_.data() + 2 * node_plane + k0, theta, glare_line);
      glare_far[j - gj0] = *std::min_element(theta, theta + nodes_x_) > kGlareFarRad + margin;
      std::copy(glare_line + gi0, glare_line + gi0 + gw, f_glare + static_cast<size_t>(j - gj0) * gw);
    }
  }
  made->node_sky.assign(node_sky, node_sky + nodes);
  made->node_ground.assign(node_ground, node_ground + nodes);
  made->node_gtrans.assign(node_gtrans, node_gtrans + nodes);
  made->height = scene.pose.height_agl_m;
  made->valid = true;
  w.fields = made;  // keeps the fields read by the rows alive
  node_cache_->store(std::move(made));

}

void Renderer::background_rows(Window& w) const {
  const int W = w.W;
  const cv::Rect roi = w.roi, reg = w.reg;
  const int r = w.r;
  const bool thermal = w.thermal, colour = w.colour;
  const int nch = w.nch;
  const PixelParams& P = w.P;
  const float *ray_x = w.ray_x, *ray_y = w.ray_y, *ray_z = w.ray_z;
  const int gi0 = w.gi0, gj0 = w.gj0, gw = w.gw;
  const bool partial_cloud = w.partial_cloud;
  const float *f_sky = w.fields->sky.data(), *f_cloud = w.fields->cloud.data(), *f_ground = w.fields->ground.data();
  const float *f_gtrans = w.fields->gtrans.data(), *f_glare = w.fields->glare.data();
  const unsigned char* glare_far = w.fields->glare_far.data();
  const std::vector<Layer>& layers = w.layers;
  // 3. Per row of the region: background, intruders (far to near), glare, then the PSF along
  // the row (reflect-101 at the image border, not at the region border) into `tmp`.
  const int taps = 2 * r + 1;
  const float* kern = kernel_.data();
  float* tmp = w.tmp = Scratch::sized(scratch().tmp, static_cast<size_t>(reg.height) * roi.width * nch);
  const size_t tmp_plane = w.tmp_plane = static_cast<size_t>(reg.height) * roi.width;
  // Interior output columns read reg columns u - r .. u + r directly.
  const int in0 = std::max(roi.x, r), in1 = std::min(roi.x + roi.width, W - r);  // [in0, in1)
  const int line = 4 * (gw - 1);  // pixels covered by node_row output
  cv::parallel_for_(cv::Range(reg.y, reg.y + reg.height), [&](const cv::Range& rows) {
    const size_t n = static_cast<size_t>(reg.width);
    float* base = row_buffers().get(static_cast<size_t>(gw) + 5 * static_cast<size_t>(line) + (nch + 1) * n);
    float* col = base;
    float* zs = col + gw;
    float* zg = zs + line;
    float* zc = zg + line;
    float* gt = zc + line;
    float* zgl = gt + line;
    float* rad[3] = {zgl + line, nullptr, nullptr};
    for (int c = 1; c < nch; ++c) rad[c] = rad[c - 1] + n;
    float* glare = rad[nch - 1] + n;
    for (int v = rows.start; v < rows.end; ++v) {
      const int j = v / kNodeStep - gj0;
      const float fy = static_cast<float>(v % kNodeStep) / kNodeStep;
      node_row(f_sky, gw, j, fy, col, zs);
      node_row(f_ground, gw, j, fy, col, zg);
      if (partial_cloud) node_row(f_cloud, gw, j, fy, col, zc);
      node_row(f_gtrans, gw, j, fy, col, gt);
      const int off = reg.x - gi0 * kNodeStep;  // first region pixel in the node_row output
      const bool far = glare_far[j] && glare_far[j + 1];
      if (far) node_row(f_glare, gw, j, fy, col, zgl);
      const bool sun = P.sun && !far;
      const size_t o = static_cast<size_t>(v) * W + reg.x;
      const float* rx = ray_x + o;
      const float* ry = ray_y + o;
      const float* rz = ray_z + o;
      if (thermal)
        background_row_for<Modality::kThermal>(P, sun, reg.width, rx, ry, rz, zs + off, zg + off, zc + off, gt + off, rad[0],
                                           rad[1], rad[2], glare);
      else if (colour)
        background_row_for<Modality::kColor>(P, sun, reg.width, rx, ry, rz, zs + off, zg + off, zc + off, gt + off, rad[0],
                                         rad[1], rad[2], glare);
      else
        background_row_for<Modality::kPanchromatic>(P, sun, reg.width, rx, ry, rz, zs + off, zg + off, zc + off, gt + off,
                                                rad[0], rad[1], rad[2], glare);
      for (const Layer& L : layers) {
        if (!L.drawn || v < L.box.y || v >= L.box.y + L.box.height) continue;
        const int u0 = std::max(L.box.x, reg.x), u1 = std::min(L.box.x + L.box.width, reg.x + reg.width);
        for (int u = u0; u < u1; ++u) {
          double ca, ce, cr;
          L.coverage(u, v, ca, ce, cr);
          if (ca + ce + cr <= 0) continue;
          for (int c = 0; c < nch; ++c) {
            double x = rad[c][u - reg.x];
            if (L.relative)
              x += L.transmittance * ((ca + kRotorAlpha * cr) * L.airframe_value + ce * L.engine_value);
            else
              x += L.transmittance * (ca * (L.airframe_value - x) + ce * (L.engine_value - x) +
                                      kRotorAlpha * cr * (L.airframe_value - x));
            rad[c][u - reg.x] = static_cast<float>(x);
          }
        }
      }
      const float* gl = far ? zgl + off : glare;
      for (int c = 0; c < nch; ++c) {
        float* x = rad[c];
        for (size_t k = 0; k < n; ++k) x[k] += gl[k];
        float* dst = tmp + c * tmp_plane + static_cast<size_t>(v - reg.y) * roi.width;
        if (in1 > in0) convolve_row(in1 - in0, x + (in0 - r - reg.x), kern, taps, dst + (in0 - roi.x));
        for (int u = roi.x; u < roi.x + roi.width; ++u) {
          if (u >= in0 && u < in1) {
            u = in1 - 1;
            continue;
          }
          float s = 0;
          for (int k = 0; k < taps; ++k) s += kern[k] * x[reflect101(u + k - r, W) - reg.x];
          dst[u - roi.x] = s;
        }
      }
    }
  });

}

void Renderer::sensor_columns(Window& w, uint64_t frame_index) const {
  const Scene& scene = w.scene;
  const auto& env = scene.environment;
  const int W = w.W, H = w.H;
  const cv::Rect roi = w.roi, reg = w.reg;
  const int r = w.r;
  const bool thermal = w.thermal, colour = w.colour;
  const PixelParams& P = w.P;
  RenderResult& out = w.out;
  const int taps = 2 * r + 1;
  const float* kern = kernel_.data();
  const float* tmp = w.tmp;
  const size_t tmp_plane = w.tmp_plane;
  // 4. PSF along the columns, the Bayer channel, sensor noise, quantisation.
  out.image = cv::Mat(roi.height, roi.width, thermal ? CV_16UC1 : CV_8UC1);
  const fast::NoiseKey key = fast::noise_key(hash64(env.seed, frame_index, kPixelNoiseSalt));
  const float g = static_cast<float>(sensor_.electrons_per_dn);
  const float read2 = static_cast<float>(sensor_.read_noise_e * sensor_.read_noise_e);
  cv::parallel_for_(cv::Range(roi.y, roi.y + roi.height), [&](const cv::Range& rows) {
    const size_t n = static_cast<size_t>(roi.width);
    float* s = row_buffers().get(3 * n + 2);
    float* s2 = s + n;
    float* z = s2 + n + 1;  // z[-1] .. z[n] (gaussian_row)
    std::vector<const float*> src(static_cast<size_t>(taps));
    for (int v = rows.start; v < rows.end; ++v) {
      auto blur_plane = [&](int c, float* dst) {
        for (int k = 0; k < taps; ++k)
          src[k] = tmp + c * tmp_plane + static_cast<size_t>(reflect101(v + k - r, H) - reg.y) * roi.width;
        convolve_rows(roi.width, src.data(), kern, taps, dst);
      };
      if (colour) {
        // RGGB: even rows R G R G ..., odd rows G B G B ... (full-frame parity).
        const int c_even = (v & 1) == 0 ? 0 : 1, c_odd = (v & 1) == 0 ? 1 : 2;
        blur_plane(c_even, s);
        blur_plane(c_odd, s2);
        for (int u = roi.x; u < roi.x + roi.width; ++u)
          if (u & 1) s[u - roi.x] = s2[u - roi.x];
      } else {
        blur_plane(0, s);
      }
      const uint32_t pix0 = static_cast<uint32_t>(static_cast<uint64_t>(v) * W + roi.x);
      if (sensor_.noise) gaussian_row(key, pix0, roi.width, z);
      const float cpk = static_cast<float>(sensor_.counts_per_kelvin), c_air = static_cast<float>(sensor_.counts_at_air);
      const float netd_counts = static_cast<float>(sensor_.netd_k * sensor_.counts_per_kelvin);
      if (thermal)
        (sensor_.noise ? quantise_thermal<true> : quantise_thermal<false>)(roi.width, s, z, c_air, cpk, P.t_air,
                                                                           netd_counts, out.image.ptr<uint16_t>(v - roi.y));
      else
        (sensor_.noise ? quantise_visible<true> : quantise_visible<false>)(roi.width, s, z, g, read2,
                                                                           out.image.ptr<uint8_t>(v - roi.y));
    }
  });
}

RenderSetup render_setup_from_config(const config::Config& c) {
  c.check_keys({"camera", "sensor", "environment"});
  vision::CameraModel camera = vision::CameraModel::from_config(c.child("camera"));
  const SensorModel sensor = sensor_from_config(c.child("sensor"));
  try {
    validate(sensor);
  } catch (const std::invalid_argument& e) {
    c.fail("sensor", e.what());
  }
  const auto env = c.optional_child("environment");
  return RenderSetup{std::move(camera), sensor, env ? environment_from_config(*env) : Environment{}};
}

}  // namespace dsaa::render
