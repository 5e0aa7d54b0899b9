// Verbatim copy of common/render/src/renderer.cpp at commit 5ec03d4 (the renderer before issue
// 18), in namespace dsaa::render::reference, without render_setup_from_config. Test-only.
#include "reference_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <string>

#include "dsaa/render/hash_noise.hpp"

namespace dsaa::render::reference {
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

/// Bayer RGGB: channel of full-frame pixel (u, v).
int bayer_channel(int u, int v) { return (v & 1) == 0 ? ((u & 1) == 0 ? 0 : 1) : ((u & 1) == 0 ? 1 : 2); }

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

Renderer::Renderer(vision::CameraModel camera, SensorModel sensor)
    : camera_(std::move(camera)), sensor_(sensor) {
  validate(sensor_);
  const int w = camera_.width(), h = camera_.height();
  rays_.resize(static_cast<size_t>(w) * h * 3);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v)
      for (int u = 0; u < w; ++u) {
        const Vec3 r = camera_.pixel_to_crf_ray(Eigen::Vector2d(u, v));
        float* p = &rays_[(static_cast<size_t>(v) * w + u) * 3];
        p[0] = static_cast<float>(r.x());
        p[1] = static_cast<float>(r.y());
        p[2] = static_cast<float>(r.z());
      }
  });
  nodes_x_ = (w - 1) / kNodeStep + 2;
  nodes_y_ = (h - 1) / kNodeStep + 2;
  node_rays_.resize(static_cast<size_t>(nodes_x_) * nodes_y_ * 3);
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
      float* p = &node_rays_[(static_cast<size_t>(j) * nodes_x_ + i) * 3];
      p[0] = static_cast<float>(r.x());
      p[1] = static_cast<float>(r.y());
      p[2] = static_cast<float>(r.z());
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

RenderResult Renderer::render_window(const Scene& scene, uint64_t frame_index, cv::Rect roi_in) const {
  validate(scene.pose);
  validate(scene.environment);
  for (const auto& in : scene.intruders) validate(in);
  const int W = camera_.width(), H = camera_.height();
  const cv::Rect roi = roi_in & cv::Rect(0, 0, W, H);
  if (roi.empty())
    throw std::invalid_argument("render_window: roi (" + std::to_string(roi_in.x) + ", " + std::to_string(roi_in.y) +
                                ", " + std::to_string(roi_in.width) + " x " + std::to_string(roi_in.height) +
                                ") does not intersect the image");
  const auto& env = scene.environment;
  const bool thermal = sensor_.modality == Modality::kThermal;
  const bool colour = sensor_.modality == Modality::kColor;
  const int nch = colour ? 3 : 1;

  RenderResult out;
  out.roi = roi;
  FrameSetup fs;
  const Mat3 r_cn = ned_to_crf(scene.pose);
  fs.r_nc = r_cn.transpose();
  fs.dip = horizon_dip_rad(scene.pose.height_agl_m);
  fs.sin_dip = std::sin(fs.dip);
  out.horizon_dip_rad = fs.dip;
  fs.ifov = 1.0 / camera_.intrinsics().fy;
  const double k_tex = 1.0 / env.texture_scale_rad, k_cloud = 1.0 / env.cloud_scale_rad;
  const double k_gtex = 1.0 / env.ground_texture_scale_rad;
  const auto& tstat = texture_stats();
  const auto& cstat = cloud_stats();
  auto cloud_field = [&](double x, double y, double z) {
    return (fbm3(env.seed ^ kCloudSalt, x * k_cloud, y * k_cloud, z * k_cloud, kCloudOctaves) - cstat.mean) / cstat.stdev;
  };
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
  const std::vector<Layer> layers = rasterise(scene, r_cn, truth);
  out.truth = std::move(truth);

  // Region rendered before blurring: roi plus the kernel radius, clipped to the image.
  const int r = static_cast<int>(kernel_.size() / 2);
  const cv::Rect reg = cv::Rect(roi.x - r, roi.y - r, roi.width + 2 * r, roi.height + 2 * r) & cv::Rect(0, 0, W, H);

  // 1. Texture fields on the node lattice covering the region.
  const int gi0 = reg.x / kNodeStep, gi1 = (reg.x + reg.width - 1) / kNodeStep + 1;
  const int gj0 = reg.y / kNodeStep, gj1 = (reg.y + reg.height - 1) / kNodeStep + 1;
  const int gw = gi1 - gi0 + 1, gh = gj1 - gj0 + 1;
  std::vector<float> f_sky(static_cast<size_t>(gw) * gh), f_cloud(f_sky.size()), f_ground(f_sky.size()),
      f_gtrans(f_sky.size());
  // Aerial perspective (Koschmieder): the ground seen at slant distance d keeps C_R(d) of its
  // contrast and takes (1 - C_R) of the horizon sky's luminance. Rays that miss the ground
  // (the one-pixel horizon transition) use the distance to the geometric horizon.
  const double horizon_distance_m =
      std::sqrt(scene.pose.height_agl_m * (2 * kEarthRadiusM + scene.pose.height_agl_m));
  auto ground_transmittance = [&](const Vec3& d) {
    const double el = std::asin(std::clamp(-d.z(), -1.0, 1.0));
    double dist = ground_intersection_m(scene.pose.height_agl_m, el);
    if (!(dist >= 0)) dist = horizon_distance_m;
    const double c = env.haze.transmittance(scene.pose.height_agl_m, 0.0, dist);
    return thermal ? std::pow(c, env.thermal.haze_factor) : c;
  };
  cv::parallel_for_(cv::Range(gj0, gj1 + 1), [&](const cv::Range& rows) {
  for (int j = rows.start; j < rows.end; ++j)
    for (int i = gi0; i <= gi1; ++i) {
      const float* pr = &node_rays_[(static_cast<size_t>(j) * nodes_x_ + i) * 3];
      const Vec3 d = fs.r_nc * Vec3(pr[0], pr[1], pr[2]);
      const size_t k = static_cast<size_t>(j - gj0) * gw + (i - gi0);
      f_sky[k] = static_cast<float>(
          (fbm3(env.seed ^ kSkySalt, d.x() * k_tex, d.y() * k_tex, d.z() * k_tex, kTextureOctaves) - tstat.mean) /
          tstat.stdev);
      f_ground[k] = static_cast<float>(
          (fbm3(env.seed ^ kGroundSalt, d.x() * k_gtex, d.y() * k_gtex, d.z() * k_gtex, kTextureOctaves) - tstat.mean) /
          tstat.stdev);
      f_cloud[k] = env.cloud_cover > 0 && env.cloud_cover < 1 ? static_cast<float>(cloud_field(d.x(), d.y(), d.z())) : 0.f;
      f_gtrans[k] = static_cast<float>(ground_transmittance(d));
    }
  });
  auto node_lerp = [&](const std::vector<float>& f, int u, int v) {
    const int i = u / kNodeStep - gi0, j = v / kNodeStep - gj0;
    const double fx = (u % kNodeStep) / static_cast<double>(kNodeStep), fy = (v % kNodeStep) / static_cast<double>(kNodeStep);
    const size_t k = static_cast<size_t>(j) * gw + i;
    const double top = f[k] + (f[k + 1] - f[k]) * fx;
    const double bot = f[k + gw] + (f[k + gw + 1] - f[k + gw]) * fx;
    return top + (bot - top) * fy;
  };

  // 2. Radiance per pixel of the region: background, intruders, glare.
  const Tint* sky_tint = colour ? &kSkyTint : &kGreyTint;
  const Tint* ground_tint = colour ? &kGroundTint : &kGreyTint;
  const double t_air = env.thermal.air_temperature_k;
  const double sat_value = thermal ? (16383.0 - sensor_.counts_at_air) / sensor_.counts_per_kelvin : 255.0;
  const double glare_radius = thermal ? 0.15 * env.glare_saturation_radius_rad : env.glare_saturation_radius_rad;
  const double cos_dip = std::cos(fs.dip);
  const double horizon_sky_dn = env.sky_mean_dn * (1.0 + 0.5 * env.sky_horizon_gain);
  std::unique_ptr<float[]> rad(new float[static_cast<size_t>(reg.area()) * nch]);
  cv::parallel_for_(cv::Range(reg.y, reg.y + reg.height), [&](const cv::Range& rows) {
  for (int v = rows.start; v < rows.end; ++v)
    for (int u = reg.x; u < reg.x + reg.width; ++u) {
      const float* pr = &rays_[(static_cast<size_t>(v) * W + u) * 3];
      const Vec3 d = fs.r_nc * Vec3(pr[0], pr[1], pr[2]);
      // Angle above the horizon from sines: (sin el + sin beta0) / cos beta0, exact to first
      // order across the one-pixel transition and monotonic everywhere.
      const double sin_el = std::clamp(-d.z(), -1.0, 1.0);
      const double above = (sin_el + fs.sin_dip) / cos_dip;
      const double ground_cov = std::clamp(0.5 - above / fs.ifov, 0.0, 1.0);
      const double z_sky = node_lerp(f_sky, u, v), z_ground = node_lerp(f_ground, u, v);
      const double a_cloud = env.cloud_cover >= 1 ? 1.0 : cloud_alpha(node_lerp(f_cloud, u, v));
      double sky, cloud, gnd, sun_disk = 0, glare = 0;
      const double el_above = std::max(0.0, above);
      if (thermal) {
        sky = sky_brightness_temperature_k(t_air, env.thermal.zenith_emissivity, std::asin(sin_el)) +
              env.thermal.sky_std_k * z_sky;
        cloud = t_air + env.thermal.cloud_delta_k + 0.5 * z_ground;
        gnd = t_air + env.thermal.ground_delta_k + env.thermal.ground_std_k * z_ground;
        if (ground_cov > 0) {
          const double c = node_lerp(f_gtrans, u, v);
          gnd = c * gnd + (1.0 - c) * t_air;  // the horizon sky is at air temperature
        }
      } else {
        sky = env.sky_mean_dn * (1.0 + env.sky_horizon_gain * (std::exp(-el_above / 0.12) - 0.5)) + env.sky_std_dn * z_sky;
        cloud = env.cloud_mean_dn + env.cloud_std_dn * z_ground;
        gnd = env.ground_mean_dn + env.ground_std_dn * z_ground;
        if (ground_cov > 0) {
          const double c = node_lerp(f_gtrans, u, v);
          gnd = c * gnd + (1.0 - c) * horizon_sky_dn;
        }
      }
      if (fs.sun_visibility > 0) {
        const double theta = std::acos(std::clamp(d.dot(fs.sun_ned), -1.0, 1.0));
        sun_disk = std::clamp(0.5 + (kSunRadiusRad - theta) / fs.ifov, 0.0, 1.0) * (1.0 - 0.9 * a_cloud);
        const double q = glare_radius / std::max(theta, kSunRadiusRad);
        glare = fs.sun_visibility * sat_value * q * q;
      }
      const double sun_value = thermal ? t_air + kSunDiskK : kSunDiskDn;
      for (int c = 0; c < nch; ++c) {
        double x = ((1.0 - a_cloud) * sky * (*sky_tint)[c] + a_cloud * cloud);
        x = x * (1.0 - sun_disk) + sun_disk * sun_value;
        x = x * (1.0 - ground_cov) + ground_cov * gnd * (*ground_tint)[c];
        for (const Layer& L : layers) {
          if (!L.drawn) continue;
          double ca, ce, cr;
          L.coverage(u, v, ca, ce, cr);
          if (ca + ce + cr <= 0) continue;
          if (L.relative)
            x += L.transmittance * ((ca + kRotorAlpha * cr) * L.airframe_value + ce * L.engine_value);
          else
            x += L.transmittance * (ca * (L.airframe_value - x) + ce * (L.engine_value - x) +
                                    kRotorAlpha * cr * (L.airframe_value - x));
        }
        x += glare;
        rad[(static_cast<size_t>(v - reg.y) * reg.width + (u - reg.x)) * nch + c] = static_cast<float>(x);
      }
    }
  });

  // 3. PSF: separable Gaussian, reflect-101 at the image border (not at the region border).
  // Tap offsets are tabulated once; the summation order per pixel is fixed (k = -r..r).
  const int kr = r, taps = 2 * r + 1;
  std::vector<int> col_off(static_cast<size_t>(roi.width) * taps), row_off(static_cast<size_t>(roi.height) * taps);
  for (int u = roi.x; u < roi.x + roi.width; ++u)
    for (int k = -kr; k <= kr; ++k) col_off[(u - roi.x) * taps + k + kr] = (reflect101(u + k, W) - reg.x) * nch;
  for (int v = roi.y; v < roi.y + roi.height; ++v)
    for (int k = -kr; k <= kr; ++k)
      row_off[(v - roi.y) * taps + k + kr] = (reflect101(v + k, H) - reg.y) * roi.width * nch;
  std::unique_ptr<float[]> tmp(new float[static_cast<size_t>(reg.height) * roi.width * nch]);
  cv::parallel_for_(cv::Range(reg.y, reg.y + reg.height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const float* src = &rad[static_cast<size_t>(v - reg.y) * reg.width * nch];
      float* dst = &tmp[static_cast<size_t>(v - reg.y) * roi.width * nch];
      for (int u = 0; u < roi.width; ++u) {
        const int* off = &col_off[u * taps];
        for (int c = 0; c < nch; ++c) {
          float s = 0;
          for (int k = 0; k < taps; ++k) s += kernel_[k] * src[off[k] + c];
          dst[u * nch + c] = s;
        }
      }
    }
  });

  // 4. Blur columns, pick the Bayer channel, add noise, quantise. Gaussian noise comes in
  // Box-Muller pairs: full-frame pixels 2m and 2m+1 share the hash of m (cosine and sine).
  out.image = cv::Mat(roi.height, roi.width, thermal ? CV_16UC1 : CV_8UC1);
  const double g = sensor_.electrons_per_dn;
  cv::parallel_for_(cv::Range(roi.y, roi.y + roi.height), [&](const cv::Range& rows) {
    uint64_t cached_pair = UINT64_MAX;
    double pair_r = 0, pair_cos = 0, pair_sin = 0;
    for (int v = rows.start; v < rows.end; ++v) {
      const int* off = &row_off[(v - roi.y) * taps];
      for (int u = roi.x; u < roi.x + roi.width; ++u) {
        const int c = colour ? bayer_channel(u, v) : 0;
        const float* col = &tmp[static_cast<size_t>(u - roi.x) * nch + c];
        float s = 0;
        for (int k = 0; k < taps; ++k) s += kernel_[k] * col[off[k]];
        const uint64_t pix = static_cast<uint64_t>(v) * W + u;
        double n = 0;
        if (sensor_.noise) {
          const uint64_t pair = pix >> 1;
          if (pair != cached_pair) {
            const uint64_t h = hash64(env.seed, frame_index, pair, kPixelNoiseSalt);
            const double u1 = ((h >> 32) + 0.5) * (1.0 / 4294967296.0);
            const double u2 = ((h & 0xFFFFFFFFULL) + 0.5) * (1.0 / 4294967296.0);
            pair_r = std::sqrt(-2.0 * std::log(u1));
            pair_cos = std::cos(6.283185307179586 * u2);
            pair_sin = std::sin(6.283185307179586 * u2);
            cached_pair = pair;
          }
          n = pair_r * ((pix & 1) ? pair_sin : pair_cos);
        }
      if (thermal) {
        const double counts = sensor_.counts_at_air + sensor_.counts_per_kelvin * (s - t_air) +
                              n * sensor_.netd_k * sensor_.counts_per_kelvin;
        out.image.at<uint16_t>(v - roi.y, u - roi.x) =
            static_cast<uint16_t>(std::clamp(std::lround(counts), 0L, 16383L));
      } else {
        const double sig = std::max(0.0, static_cast<double>(s));
        const double dn = s + n * std::sqrt(sig * g + sensor_.read_noise_e * sensor_.read_noise_e) / g;
        out.image.at<uint8_t>(v - roi.y, u - roi.x) = static_cast<uint8_t>(std::clamp(std::lround(dn), 0L, 255L));
      }
      }
    }
  });
  return out;
}


}  // namespace dsaa::render::reference
