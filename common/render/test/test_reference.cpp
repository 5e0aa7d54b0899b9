// The fast renderer against the renderer it replaced (issue 18): reference_renderer.cpp is the
// old implementation, verbatim. Scenes: clear and cloudy sky with the horizon in frame, overcast,
// sky only with the sun in view and a near intruder, ground-heavy view with a far intruder,
// colour, thermal. Per region (sky, ground, horizon band, intruder, sun) of every scene:
//  - without sensor noise the two renders agree pixel by pixel (max |difference|, mean
//    difference): the same physics, evaluated in single instead of double precision;
//  - with noise the difference to the old noise-free render has the old noise's mean, spread and
//    extremes (the random numbers differ: a 32-bit hash instead of SplitMix64).
// Tolerances are the documented ones (docs/renderer.md, "Fast path and the reference").
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <string>

#include "dsaa/core/units.hpp"
#include "dsaa/render/renderer.hpp"
#include "reference_renderer.hpp"

using namespace dsaa::render;
using dsaa::core::deg_to_rad;
using dsaa::core::Vec3;
using dsaa::vision::CameraModel;

namespace {

struct Case {
  std::string name;
  CameraModel camera;
  Modality modality;
  Scene scene;
};

Scene encounter(double cloud_cover) {
  Scene s;
  s.pose.height_agl_m = 1000;
  s.pose.pitch_rad = deg_to_rad(1.5);
  s.environment.cloud_cover = cloud_cover;
  s.environment.sun.azimuth_ned_rad = deg_to_rad(140);
  s.environment.sun.elevation_rad = deg_to_rad(35);
  Intruder near, far;
  near.position_ned_m = Vec3(1200, 60, -40);
  near.velocity_ned_mps = Vec3(-50, 0, 0);
  far.type = AircraftType::kB737_800;
  far.position_ned_m = Vec3(5000, -900, -350);
  far.velocity_ned_mps = Vec3(20, 150, 0);
  s.intruders = {near, far};
  return s;
}

std::vector<Case> cases() {
  const CameraModel pan = CameraModel::panchromatic_default();
  const CameraModel ir = CameraModel::from_fov(320, 240, deg_to_rad(24), deg_to_rad(18));
  std::vector<Case> c;
  c.push_back({"pan clear, horizon, near and far intruder", pan, Modality::kPanchromatic, encounter(0)});
  c.push_back({"pan 50 % cloud", pan, Modality::kPanchromatic, encounter(0.5)});
  c.push_back({"pan overcast", pan, Modality::kPanchromatic, encounter(1.0)});
  {
    Scene s = encounter(0.3);  // sky only, sun in view, intruder 600 m ahead
    s.pose.pitch_rad = deg_to_rad(22);
    s.pose.roll_rad = deg_to_rad(-6);
    s.environment.sun.azimuth_ned_rad = deg_to_rad(12);
    s.environment.sun.elevation_rad = deg_to_rad(30);
    s.intruders[0].position_ned_m = Vec3(600, -20, -230);
    c.push_back({"pan sky, sun in view, near intruder", pan, Modality::kPanchromatic, s});
  }
  {
    Scene s = encounter(0);  // mostly ground, rolled; far intruder below the horizon
    s.pose.height_agl_m = 600;
    s.pose.pitch_rad = deg_to_rad(-9);
    s.pose.roll_rad = deg_to_rad(18);
    s.pose.heading_rad = deg_to_rad(30);
    s.intruders[1].position_ned_m = Vec3(2600, 1500, 150);
    c.push_back({"pan ground, rolled, far intruder", pan, Modality::kPanchromatic, s});
  }
  c.push_back({"colour 50 % cloud", pan, Modality::kColor, encounter(0.5)});
  c.push_back({"IR 50 % cloud", ir, Modality::kThermal, encounter(0.5)});
  {
    Scene s = encounter(0);
    s.pose.pitch_rad = deg_to_rad(-3);
    s.intruders[0].position_ned_m = Vec3(500, 10, -5);
    c.push_back({"IR clear, near intruder", ir, Modality::kThermal, s});
  }
  return c;
}

enum Region { kSky, kGround, kHorizon, kIntruder, kSun, kRegions };
const char* kRegionName[kRegions] = {"sky", "ground", "horizon band", "intruder", "sun"};

/// Region of every pixel from the geometry (not from either render): the angle above the
/// horizon in pixels (band: within 4 px), the intruders' bounding boxes grown by 4 px, the sun
/// disk grown by 5 px.
cv::Mat regions(const Case& c, const RenderResult& ref) {
  const auto& cam = c.camera;
  const reference::Renderer geometry(cam, SensorModel{});
  const dsaa::core::Mat3 r_nc = geometry.ned_to_crf(c.scene.pose).transpose();
  const double ifov = 1.0 / cam.intrinsics().fy, dip = ref.horizon_dip_rad;
  const auto& sun = c.scene.environment.sun;
  const Vec3 sun_ned = dsaa::core::los_unit(sun.azimuth_ned_rad, sun.elevation_rad);
  cv::Mat reg(cam.height(), cam.width(), CV_8UC1);
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u) {
      const Vec3 d = r_nc * cam.pixel_to_crf_ray(Eigen::Vector2d(u, v));
      const double above_px = (-d.z() + std::sin(dip)) / std::cos(dip) / ifov;
      const double sun_px = std::acos(std::clamp(d.dot(sun_ned), -1.0, 1.0)) / ifov;
      reg.at<uint8_t>(v, u) = sun_px < 0.004654 / ifov + 5 ? kSun
                              : above_px > 4                ? kSky
                              : above_px < -4               ? kGround
                                                            : kHorizon;
    }
  for (const auto& t : ref.truth)
    if (t.area_px > 0) {
      const cv::Rect box(t.bbox.x - 4, t.bbox.y - 4, t.bbox.width + 8, t.bbox.height + 8);
      reg(box & cv::Rect(0, 0, reg.cols, reg.rows)).setTo(kIntruder);
    }
  return reg;
}

struct Stats {
  long n = 0;
  double sum = 0, sum2 = 0, max_abs = 0;
  void add(double d) {
    ++n;
    sum += d;
    sum2 += d * d;
    max_abs = std::max(max_abs, std::abs(d));
  }
  double mean() const { return n ? sum / n : 0; }
  double stdev() const { return n > 1 ? std::sqrt(std::max(0.0, sum2 / n - mean() * mean())) : 0; }
};

/// Per-region statistics of a - b; pixels where both are saturated (0 or full scale) are left out.
std::array<Stats, kRegions> compare(const cv::Mat& a, const cv::Mat& b, const cv::Mat& reg, double full) {
  std::array<Stats, kRegions> s;
  for (int v = 0; v < a.rows; ++v)
    for (int u = 0; u < a.cols; ++u) {
      const double x = a.depth() == CV_16U ? a.at<uint16_t>(v, u) : a.at<uint8_t>(v, u);
      const double y = b.depth() == CV_16U ? b.at<uint16_t>(v, u) : b.at<uint8_t>(v, u);
      if ((x >= full && y >= full) || (x <= 0 && y <= 0)) continue;
      s[reg.at<uint8_t>(v, u)].add(x - y);
    }
  return s;
}

/// Noise sigma [DN or counts] of the sensor at a signal level (docs/renderer.md, Sensor).
double noise_sigma(const SensorModel& s, double signal) {
  if (s.modality == Modality::kThermal) return s.netd_k * s.counts_per_kelvin;
  return std::sqrt(std::max(0.0, signal) * s.electrons_per_dn + s.read_noise_e * s.read_noise_e) / s.electrons_per_dn;
}

}  // namespace

TEST(RendererReference, NoiseFreeRendersMatchTheOldRendererPixelWise) {
  for (const Case& c : cases()) {
    SensorModel s;
    s.modality = c.modality;
    s.noise = false;
    const Renderer fast(c.camera, s);
    const reference::Renderer old(c.camera, s);
    const RenderResult a = fast.render(c.scene, 3), b = old.render(c.scene, 3);
    ASSERT_EQ(a.image.type(), b.image.type());
    ASSERT_EQ(a.truth.size(), b.truth.size());
    for (size_t k = 0; k < a.truth.size(); ++k) {  // the truth is untouched by the speed work
      EXPECT_EQ(a.truth[k].bbox, b.truth[k].bbox);
      EXPECT_EQ(a.truth[k].area_px, b.truth[k].area_px);
      EXPECT_EQ(a.truth[k].visible, b.truth[k].visible);
    }
    const cv::Mat reg = regions(c, b);
    const double full = c.modality == Modality::kThermal ? 16383 : 255;
    const auto st = compare(a.image, b.image, reg, full);
    for (int k = 0; k < kRegions; ++k) {
      if (st[k].n == 0) continue;
      std::printf("%-44s %-13s clean  n %8ld  mean %+.4f  max |d| %.0f\n", c.name.c_str(), kRegionName[k], st[k].n,
                  st[k].mean(), st[k].max_abs);
      // Single precision moves a pixel across a rounding boundary, never further (sun: the
      // disk edge is 20 x full scale, so 1e-7 rad of angle is a few DN there).
      EXPECT_LE(st[k].max_abs, k == kSun ? 8 : 1) << c.name << ", " << kRegionName[k];
      EXPECT_LE(std::abs(st[k].mean()), k == kSun ? 0.5 : 0.01) << c.name << ", " << kRegionName[k];
    }
  }
}

TEST(RendererReference, NoisyRendersHaveTheOldNoise) {
  for (const Case& c : cases()) {
    SensorModel s;
    s.modality = c.modality;
    SensorModel clean = s;
    clean.noise = false;
    const Renderer fast(c.camera, s);
    const reference::Renderer old(c.camera, s), old_clean(c.camera, clean);
    const RenderResult ref_clean = old_clean.render(c.scene, 4);
    const RenderResult a = fast.render(c.scene, 4), b = old.render(c.scene, 4);
    const cv::Mat reg = regions(c, ref_clean);
    const double full = c.modality == Modality::kThermal ? 16383 : 255;
    const auto new_noise = compare(a.image, ref_clean.image, reg, full);
    const auto old_noise = compare(b.image, ref_clean.image, reg, full);
    const auto new_old = compare(a.image, b.image, reg, full);
    for (int k = 0; k < kRegions; ++k) {
      if (new_noise[k].n < 200 || k == kSun) continue;
      const Stats& nn = new_noise[k];
      const Stats& on = old_noise[k];
      const double se = on.stdev() / std::sqrt(static_cast<double>(nn.n));
      std::printf("%-44s %-13s noisy  n %8ld  mean new %+.4f old %+.4f  std new %.4f old %.4f  max |d| new %.0f old %.0f  "
                  "new-old mean %+.4f\n",
                  c.name.c_str(), kRegionName[k], nn.n, nn.mean(), on.mean(), nn.stdev(), on.stdev(), nn.max_abs,
                  on.max_abs, new_old[k].mean());
      EXPECT_LE(std::abs(nn.mean() - on.mean()), 6 * se + 0.01) << c.name << ", " << kRegionName[k];
      EXPECT_NEAR(nn.stdev() / on.stdev(), 1.0, 0.03 + 3.0 / std::sqrt(static_cast<double>(nn.n)))
          << c.name << ", " << kRegionName[k];
      EXPECT_LE(std::abs(new_old[k].mean()), 6 * std::sqrt(2.0) * se + 0.01) << c.name << ", " << kRegionName[k];
      // Extremes: both within 6.7 sigma of the noise model (+1 for rounding), and the new one
      // not far from the old one's (a Gaussian's maximum over n samples).
      const double sigma_max = noise_sigma(s, 255.0);  // brightest unsaturated signal
      EXPECT_LE(nn.max_abs, 6.7 * sigma_max + 1) << c.name << ", " << kRegionName[k];
      EXPECT_NEAR(nn.max_abs, on.max_abs, 0.35 * on.max_abs + 1) << c.name << ", " << kRegionName[k];
    }
  }
}
