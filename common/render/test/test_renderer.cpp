// The scene renderer against the camera model, eq. 5.1-5.2, eq. 6.1, the sun detector's 15 %
// (thesis 6.2) and its own determinism contract (window == crop, bit-exact).
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "dsaa/core/units.hpp"
#include "dsaa/render/renderer.hpp"

using namespace dsaa::render;
using dsaa::core::deg_to_rad;
using dsaa::core::Mat3;
using dsaa::core::Vec3;
using dsaa::vision::CameraModel;

namespace {

SensorModel clean(Modality m = Modality::kPanchromatic) {
  SensorModel s;
  s.modality = m;
  s.noise = false;
  return s;
}

/// Flat sky and ground, no clouds, no sun: only geometry remains.
Environment flat_environment() {
  Environment e;
  e.sky_std_dn = 0;
  e.ground_std_dn = 0;
  e.sky_horizon_gain = 0;
  e.sky_mean_dn = 200;
  e.ground_mean_dn = 50;
  e.target_contrast_dn = -45;  // a dark airframe: 155 DN on the 200 DN sky, 5 DN on the 50 DN ground
  e.haze.sea_level_visibility_m = 1e12;  // no aerial perspective: the ground stays at 50 DN
  e.sun.enabled = false;
  e.cloud_cover = 0;
  return e;
}

CameraModel pinhole() {
  return CameraModel(1280, 960, dsaa::vision::Intrinsics{1434.0, 1434.0, 639.5, 479.5, 0.0},
                     dsaa::vision::Distortion{}, Mat3::Identity());
}

Scene scene_with(const Intruder& in) {
  Scene s;
  s.pose.height_agl_m = 1000;
  s.environment = flat_environment();
  s.intruders = {in};
  return s;
}

/// Centroid of |image - background| in a window: what a detector would measure.
Eigen::Vector2d measured_centroid(const cv::Mat& img, const cv::Mat& bg, cv::Rect win) {
  double sw = 0, su = 0, sv = 0;
  win &= cv::Rect(0, 0, img.cols, img.rows);
  for (int v = win.y; v < win.y + win.height; ++v)
    for (int u = win.x; u < win.x + win.width; ++u) {
      const double w = std::abs(double(img.at<uint8_t>(v, u)) - double(bg.at<uint8_t>(v, u)));
      sw += w, su += w * u, sv += w * v;
    }
  return {su / sw, sv / sw};
}

}  // namespace

TEST(Renderer, IntruderCentroidMatchesCameraProjection) {
  // The real lens of thesis table 3.4 (plumb-bob distortion), camera pitched and rolled.
  CameraModel cam(1280, 960, CameraModel::panchromatic_default().intrinsics(),
                  CameraModel::panchromatic_default().distortion(), dsaa::core::camera_alignment(0.02, -0.01, 0.03));
  const Renderer r(cam, clean());
  struct Case {
    AircraftType type;
    Vec3 pos, vel;
  };
  const Case cases[] = {
      {AircraftType::kTecnamP92, {1500, 0, -20}, {-50, 0, 0}},       // head-on near boresight
      {AircraftType::kTecnamP92, {1000, 350, -150}, {0, -45, 0}},    // crossing, upper right
      {AircraftType::kTecnamP92, {900, -380, 260}, {30, 30, -3}},    // lower left corner (distortion)
      {AircraftType::kB737_800, {6000, -1800, -900}, {150, 80, 0}},  // airliner far out
      {AircraftType::kB737_800, {4000, 1500, 300}, {-200, 0, 5}},
      {AircraftType::kBell205, {2000, 200, 50}, {0, 0, 0}},          // hovering helicopter
  };
  for (const Case& c : cases) {
    Intruder in;
    in.type = c.type;
    in.position_ned_m = c.pos;
    in.velocity_ned_mps = c.vel;
    Scene s = scene_with(in);
    s.pose.pitch_rad = deg_to_rad(2);
    s.pose.roll_rad = deg_to_rad(-4);
    const RenderResult res = r.render(s, 3);
    ASSERT_EQ(res.truth.size(), 1u);
    const IntruderTruth& t = res.truth[0];
    // Independent projection: NED -> BRF (M321) -> CRF (alignment) -> pixel.
    const Vec3 p_brf = dsaa::core::m321(0, s.pose.pitch_rad, s.pose.roll_rad) * c.pos;
    const auto uv = cam.project_brf(p_brf);
    ASSERT_TRUE(uv.has_value());
    EXPECT_NEAR((t.projected_px - *uv).norm(), 0.0, 1e-6);
    EXPECT_TRUE(t.visible) << to_string(c.type);
    EXPECT_NEAR(t.range_m, c.pos.norm(), 1e-9);
    // The drawn silhouette's centroid sits on the projection.
    EXPECT_LT((t.centroid_px - *uv).norm(), 0.5) << to_string(c.type) << " at " << c.pos.transpose()
                                                 << ": centroid " << t.centroid_px.transpose() << " vs "
                                                 << uv->transpose();
    // And a centroid measured from the rendered pixels (background subtracted) agrees.
    Scene empty = s;
    empty.intruders.clear();
    const cv::Mat bg = r.render(empty, 3).image;
    const cv::Rect win(t.bbox.x - 3, t.bbox.y - 3, t.bbox.width + 6, t.bbox.height + 6);
    const Eigen::Vector2d m = measured_centroid(res.image, bg, win);
    EXPECT_LT((m - *uv).norm(), 0.5) << to_string(c.type) << ": measured " << m.transpose();
    EXPECT_TRUE(t.bbox.contains(cv::Point(std::lround(uv->x()), std::lround(uv->y()))));
  }
}

TEST(Renderer, TruthFlags) {
  const Renderer r(pinhole(), clean());
  Intruder behind;
  behind.position_ned_m = Vec3(-1000, 0, 0);
  // 150 km out, 50 m above the curved Earth (which has dropped 1766 m below the local
  // horizontal there): beyond the 113 km horizon of 1000 m the line of sight meets the ground.
  Intruder beyond_horizon;
  beyond_horizon.position_ned_m = Vec3(150000, 0, 1000 + 1766 - 50);
  Intruder far_p92;
  far_p92.position_ned_m = Vec3(3000, 0, 0);
  far_p92.velocity_ned_mps = Vec3(0, 50, 0);
  Intruder near_b737 = far_p92;  // same line of sight, nearer and much larger
  near_b737.type = AircraftType::kB737_800;
  near_b737.position_ned_m = Vec3(1500, 0, 0);
  near_b737.velocity_ned_mps = Vec3(0, -100, 0);
  Scene s = scene_with(behind);
  s.intruders = {behind, beyond_horizon, far_p92, near_b737};
  const RenderResult res = r.render(s, 0);
  EXPECT_FALSE(res.truth[0].in_fov);
  EXPECT_FALSE(res.truth[0].visible);
  EXPECT_TRUE(res.truth[1].behind_ground);
  EXPECT_GT(ground_intersection_m(1000, res.truth[1].elevation_brf_rad), 0.0);
  EXPECT_FALSE(res.truth[1].visible);
  EXPECT_LT(res.truth[2].unoccluded_fraction, 0.5);
  EXPECT_FALSE(res.truth[2].visible);
  EXPECT_TRUE(res.truth[2].in_fov);
  EXPECT_TRUE(res.truth[3].visible);
  EXPECT_NEAR(res.truth[3].unoccluded_fraction, 1.0, 1e-12);
  EXPECT_NEAR(res.horizon_dip_rad, horizon_dip_rad(1000), 1e-15);
}

// Horizon row per column from the rendered image: the 50 % crossing between sky and ground.
static double horizon_row(const cv::Mat& img, int u, double sky, double ground) {
  const double mid = 0.5 * (sky + ground);
  for (int v = 0; v + 1 < img.rows; ++v) {
    const double a = img.at<uint8_t>(v, u), b = img.at<uint8_t>(v + 1, u);
    if (a >= mid && b < mid) return v + (a - mid) / (a - b);
  }
  return NAN;
}

TEST(Renderer, HorizonFollowsEquations51And52) {
  // Pinhole camera, boresight on the nose; thesis eq. 5.1-5.2: the horizon's end points
  // (x, y) = (-+a cos(alpha), -(beta0(h) + beta +- a sin(alpha))) in angular image coordinates
  // (y up), i.e. a line through -(beta0 + beta) at the centre with slope tan(alpha).
  SensorModel s = clean();
  s.blur_sigma_px = 0;
  const CameraModel cam = pinhole();
  const Renderer r(cam, s);
  const double f = cam.intrinsics().fy;
  struct Case {
    double h, pitch_deg, roll_deg, tol_px;
  };
  // Zero roll: the equation is exact (angles mapped to pixels by f tan). With roll it is first
  // order in alpha: a roll about the boresight turns the line about the principal point, so the
  // exact centre offset is f tan(beta0 + beta) / cos(alpha); the tolerance allows that term.
  const Case cases[] = {{1000, 0, 0, 0.3},  {100, 3, 0, 0.3},    {3000, -5, 0, 0.3},
                        {1000, 2, 10, 0.3}, {500, -3, -15, 0.3}, {2000, 1, 25, 0.3}};
  for (const Case& c : cases) {
    Scene sc;
    sc.pose.height_agl_m = c.h;
    sc.pose.pitch_rad = deg_to_rad(c.pitch_deg);
    sc.pose.roll_rad = deg_to_rad(c.roll_deg);
    sc.environment = flat_environment();
    const cv::Mat img = r.render(sc, 0).image;
    const double beta0 = horizon_dip_rad(c.h), beta = sc.pose.pitch_rad, alpha = sc.pose.roll_rad;
    int checked = 0;
    // Central +-150 columns: the true horizon is a cone, curved in the image (v ~ 1/cos(az)).
    for (int u = 490; u <= 790; u += 25) {
      const double x_ang = std::atan((u - cam.intrinsics().cx) / f);
      const double y_ang = -(beta0 + beta) + x_ang * std::tan(alpha);  // eq. 5.1-5.2 line
      const double v_expected = cam.intrinsics().cy - f * std::tan(y_ang);
      const double v_measured = horizon_row(img, u, 200, 50);
      ASSERT_TRUE(std::isfinite(v_measured)) << "no horizon in column " << u;
      const double second_order = std::abs(f * std::tan(beta0 + beta)) * (1.0 / std::cos(alpha) - 1.0);
      EXPECT_NEAR(v_measured, v_expected, c.tol_px + second_order) << "h " << c.h << " pitch " << c.pitch_deg << " roll "
                                                    << c.roll_deg << " column " << u;
      ++checked;
    }
    EXPECT_EQ(checked, 13);
  }
}

TEST(Renderer, HorizonIsExactThroughADistortedRotatedCamera) {
  // Against the camera model's projection of the true horizon (points at the dip below the
  // local horizontal), for a distorted lens mounted with yaw, pitch and roll.
  SensorModel s = clean();
  s.blur_sigma_px = 0;
  const CameraModel base = CameraModel::panchromatic_default();
  const CameraModel cam(1280, 960, base.intrinsics(), base.distortion(),
                        dsaa::core::camera_alignment(deg_to_rad(10), deg_to_rad(-3), deg_to_rad(5)));
  const Renderer r(cam, s);
  Scene sc;
  sc.pose.height_agl_m = 1500;
  sc.pose.heading_rad = 0.3;
  sc.pose.pitch_rad = deg_to_rad(4);
  sc.pose.roll_rad = deg_to_rad(8);
  sc.environment = flat_environment();
  const cv::Mat img = r.render(sc, 0).image;
  const double dip = horizon_dip_rad(1500);
  const Mat3 r_cn = cam.alignment() * dsaa::core::m321(sc.pose.heading_rad, sc.pose.pitch_rad, sc.pose.roll_rad);
  int checked = 0;
  for (int k = -300; k <= 300; ++k) {
    const double az = sc.pose.heading_rad + deg_to_rad(10) + deg_to_rad(0.1 * k);
    const Vec3 d(std::cos(dip) * std::cos(az), std::cos(dip) * std::sin(az), std::sin(dip));
    const auto uv = cam.project_crf(r_cn * d);
    if (!uv || !cam.in_image(*uv, 5)) continue;
    const int u = static_cast<int>(std::lround(uv->x()));
    if (std::abs(uv->x() - u) > 0.05) continue;  // only points at a column centre
    const double v_measured = horizon_row(img, u, 200, 50);
    EXPECT_NEAR(v_measured, uv->y(), 0.3) << "column " << u;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(Renderer, SunNearBoresightSaturatesMoreThan15Percent) {
  const Renderer r(CameraModel::panchromatic_default(), SensorModel{});
  Scene sc;
  sc.pose.height_agl_m = 1000;
  sc.pose.heading_rad = deg_to_rad(30);
  sc.pose.pitch_rad = deg_to_rad(5);
  auto saturated = [&](double az_deg, double el_deg) {
    sc.environment.sun.azimuth_ned_rad = deg_to_rad(az_deg);
    sc.environment.sun.elevation_rad = deg_to_rad(el_deg);
    const cv::Mat img = r.render(sc, 1).image;
    return cv::countNonZero(img == 255) / static_cast<double>(img.total());
  };
  EXPECT_GT(saturated(30, 5), 0.15);    // on the boresight
  EXPECT_GT(saturated(36, 9), 0.15);    // near it
  EXPECT_LT(saturated(120, 40), 0.001);  // far outside the field of view
  EXPECT_LT(saturated(30, -10), 0.001);  // below the horizon
  sc.environment.sun.enabled = false;
  EXPECT_EQ(saturated(30, 5), 0.0);
}

TEST(Renderer, SkyAndGroundStatisticsFollowTheEnvironment) {
  SensorModel s = clean();
  s.blur_sigma_px = 0;
  const Renderer r(CameraModel::panchromatic_default(), s);
  Scene sc;
  sc.pose.height_agl_m = 1000;
  sc.environment.sun.enabled = false;
  sc.environment.sky_horizon_gain = 0;
  sc.environment.haze.sea_level_visibility_m = 1e12;  // intrinsic ground statistics
  double sm = 0, ss = 0, gm = 0, gs = 0;
  const int views = 6;
  for (int k = 0; k < views; ++k) {
    sc.pose.heading_rad = k * 1.0;
    sc.pose.pitch_rad = deg_to_rad(35);  // sky only
    cv::Scalar m, d;
    cv::meanStdDev(r.render(sc, 0).image, m, d);
    sm += m[0] / views, ss += d[0] / views;
    sc.pose.pitch_rad = deg_to_rad(-40);  // ground only
    cv::meanStdDev(r.render(sc, 0).image, m, d);
    gm += m[0] / views, gs += d[0] / views;
  }
  const Environment& e = sc.environment;
  EXPECT_NEAR(sm, e.sky_mean_dn, 0.25 * e.sky_std_dn);
  EXPECT_NEAR(ss, e.sky_std_dn, 0.3 * e.sky_std_dn);
  EXPECT_NEAR(gm, e.ground_mean_dn, 0.25 * e.ground_std_dn);
  EXPECT_NEAR(gs, e.ground_std_dn, 0.3 * e.ground_std_dn);
}

TEST(Renderer, GroundFadesToTheHorizonSkyWithDistance) {
  // Koschmieder: ground at slant distance d keeps C_R(d) of its contrast and takes (1 - C_R) of
  // the horizon sky. Look down at 60 deg (d = 1155 m) and at 4 deg (d = 14.3 km).
  SensorModel s = clean();
  s.blur_sigma_px = 0;
  const Renderer r(pinhole(), s);
  Scene sc;
  sc.pose.height_agl_m = 1000;
  sc.environment = flat_environment();
  sc.environment.haze.sea_level_visibility_m = 8000;
  for (double dep_deg : {60.0, 4.0}) {
    sc.pose.pitch_rad = -deg_to_rad(dep_deg);
    const cv::Mat img = r.render(sc, 0).image;
    const double d = ground_intersection_m(1000, -deg_to_rad(dep_deg));
    ASSERT_GT(d, 0);
    // C_R by hand for the exponential profile between 1000 m and the ground.
    const double sigma0 = 3.912 / 8000, hh = 1200;
    const double c = std::exp(-sigma0 * d * hh * (1 - std::exp(-1000 / hh)) / 1000.0);
    const double expected = c * 50 + (1 - c) * 200;
    EXPECT_NEAR(img.at<uint8_t>(479, 639), expected, 1.0) << "depression " << dep_deg << " C_R " << c;
  }
  // A textured ground keeps C_R of its standard deviation.
  sc.environment.ground_std_dn = 20;
  sc.pose.pitch_rad = -deg_to_rad(60);
  cv::Scalar m_far, d_far;
  cv::meanStdDev(r.render(sc, 0).image(cv::Rect(540, 380, 200, 200)), m_far, d_far);
  sc.environment.haze.sea_level_visibility_m = 1e12;
  cv::Scalar m_clear, d_clear;
  cv::meanStdDev(r.render(sc, 0).image(cv::Rect(540, 380, 200, 200)), m_clear, d_clear);
  const double c60 = std::exp(-3.912 / 8000 * 1154.7 * 1200 * (1 - std::exp(-1000 / 1200.0)) / 1000.0);
  EXPECT_NEAR(d_far[0] / d_clear[0], c60, 0.03);
}

TEST(Renderer, AirframeContrastIsRelativeToItsBackground) {
  // The same intruder in front of sky and in front of ground differs from each by C0 C_R.
  SensorModel s = clean();
  s.blur_sigma_px = 0;
  const Renderer r(pinhole(), s);
  Intruder in;
  in.type = AircraftType::kB737_800;
  in.velocity_ned_mps = Vec3(0, 120, 0);
  for (double z : {-40.0, 150.0}) {  // above the horizon (sky) / well below it (ground)
    in.position_ned_m = Vec3(800, 0, z);
    Scene sc = scene_with(in);
    sc.environment.target_contrast_dn = 30;
    sc.pose.pitch_rad = z < 0 ? deg_to_rad(3) : -deg_to_rad(10.6);
    const RenderResult res = r.render(sc, 0);
    const IntruderTruth& t = res.truth[0];
    ASSERT_TRUE(t.visible);
    Scene bare = sc;
    bare.intruders.clear();
    const cv::Mat bg = r.render(bare, 0).image;
    cv::Mat diff;
    cv::subtract(res.image, bg, diff, cv::noArray(), CV_32F);
    double lo, hi;
    cv::minMaxLoc(diff(t.bbox), &lo, &hi);
    EXPECT_NEAR(hi, 30 * t.contrast_transmittance, 0.6) << "z " << z;
    EXPECT_GT(lo, -0.6) << "z " << z;
  }
}

TEST(Renderer, CloudCoverIsTheCloudySkyFraction) {
  SensorModel s = clean();
  s.blur_sigma_px = 0;
  const Renderer r(CameraModel::panchromatic_default(), s);
  Scene sc;
  sc.pose.height_agl_m = 1000;
  sc.pose.pitch_rad = deg_to_rad(40);
  sc.environment = flat_environment();
  sc.environment.sky_mean_dn = 100;
  sc.environment.cloud_mean_dn = 220;
  sc.environment.cloud_std_dn = 0;
  for (double cover : {0.0, 0.3, 0.7, 1.0}) {
    sc.environment.cloud_cover = cover;
    double frac = 0;
    const int views = 12;
    for (int k = 0; k < views; ++k) {
      sc.pose.heading_rad = k * 0.52;
      sc.environment.seed = 100 + k;
      const cv::Mat img = r.render(sc, 0).image;
      frac += cv::countNonZero(img > 160) / static_cast<double>(img.total()) / views;
    }
    EXPECT_NEAR(frac, cover, 0.1) << "cloud_cover " << cover;
  }
}

TEST(Renderer, IntruderContrastIsAttenuatedByEquation61) {
  SensorModel s = clean();
  s.blur_sigma_px = 0;
  const Renderer r(pinhole(), s);
  Intruder in;
  in.type = AircraftType::kB737_800;
  in.velocity_ned_mps = Vec3(0, 120, 0);  // broadside: a long, fully covered fuselage
  for (double range : {800.0, 1500.0, 6000.0}) {
    in.position_ned_m = Vec3(range, 0, -40);
    Scene sc = scene_with(in);
    sc.environment.haze.sea_level_visibility_m = 8000;
    sc.environment.target_contrast_dn = 40 - 200;  // 40 DN on the 200 DN sky without haze
    sc.pose.pitch_rad = deg_to_rad(3);  // sky behind the target
    const RenderResult res = r.render(sc, 0);
    const IntruderTruth& t = res.truth[0];
    // C_R by hand: exp(-sigma0 R H (e^-h1/H - e^-h2/H) / (h2 - h1)), h1 = 1000 m, h2 = 1040 m.
    const double sigma0 = 3.912 / 8000, hh = 1200;
    const double c_r = std::exp(-sigma0 * t.range_m * hh * (std::exp(-1000 / hh) - std::exp(-1040 / hh)) / 40.0);
    EXPECT_NEAR(t.contrast_transmittance, c_r, 1e-9);
    // The darkest pixel of the silhouette: sky + C0 C_R where fully covered (the
    // fuselage is 6.7 px thick at 800 m, 3.6 px at 1500 m), never darker when partly covered
    // (0.9 px at 6 km).
    double darkest;
    cv::minMaxLoc(res.image(t.bbox), &darkest, nullptr);
    const double expected = 200 + (40 - 200) * c_r;
    if (range < 2000) EXPECT_NEAR(darkest, expected, 0.51) << "range " << range;
    else EXPECT_GT(darkest, expected - 0.51) << "range " << range;
    EXPECT_LT(darkest, 200 - 0.3 * (200 - expected)) << "range " << range;
  }
}

TEST(Renderer, DeterministicPerSeedAndFrame) {
  const Renderer r(CameraModel::panchromatic_default(), SensorModel{});
  Scene sc;
  sc.environment.cloud_cover = 0.4;
  Intruder in;
  in.position_ned_m = Vec3(1200, 30, -20);
  sc.intruders = {in};
  const cv::Mat a = r.render(sc, 5).image, b = r.render(sc, 5).image;
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  const cv::Mat c = r.render(sc, 6).image;  // next frame: new sensor noise, same scene
  EXPECT_GT(cv::countNonZero(a != c), static_cast<int>(0.3 * a.total()));
  Scene other = sc;
  other.environment.seed = 2;
  EXPECT_GT(cv::countNonZero(a != r.render(other, 5).image), static_cast<int>(0.3 * a.total()));
  // The thread count does not matter.
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const cv::Mat one = r.render(sc, 5).image;
  cv::setNumThreads(4);
  const cv::Mat four = r.render(sc, 5).image;
  cv::setNumThreads(threads);
  EXPECT_EQ(cv::countNonZero(one != a), 0);
  EXPECT_EQ(cv::countNonZero(four != a), 0);
}

TEST(Renderer, ReusedNodesGiveTheSameFrameAsAFreshRenderer) {
  // A frame with the attitude and environment of the one before reuses its texture fields (the
  // ground transmittance only at the same height); the pixels are those of a renderer that
  // computes them afresh. A change of the attitude or of the environment's textures, clouds,
  // haze or sun computes them again.
  const CameraModel pan = CameraModel::panchromatic_default();
  SensorModel colour;
  colour.modality = Modality::kColor;
  for (const SensorModel& sensor : {SensorModel{}, colour}) {
    const Renderer r(pan, sensor);
    Scene sc;
    sc.environment.cloud_cover = 0.4;
    sc.environment.sun.azimuth_ned_rad = deg_to_rad(20);
    sc.environment.sun.elevation_rad = deg_to_rad(12);  // in view: near and far glare rows
    Intruder in;
    in.position_ned_m = Vec3(1200, 30, -20);
    sc.intruders = {in};
    r.render(sc, 1);
    Scene moved = sc;
    moved.intruders[0].position_ned_m.x() -= 40;  // the intruder moves, the own-ship does not
    const cv::Mat reused = r.render(moved, 2).image;
    EXPECT_EQ(cv::countNonZero(reused != Renderer(pan, sensor).render(moved, 2).image), 0);
    auto fresh_equal = [&](const Scene& next) {
      const cv::Mat a = r.render(next, 3).image;
      return cv::countNonZero(a != Renderer(pan, sensor).render(next, 3).image) == 0 &&
             cv::countNonZero(a != r.render(sc, 3).image) > 0;
    };
    Scene turned = sc;
    turned.pose.heading_rad += 1e-4;
    EXPECT_TRUE(fresh_equal(turned));
    Scene climbed = sc;
    climbed.pose.height_agl_m += 20;
    EXPECT_TRUE(fresh_equal(climbed));
    // The main job's own-ship: straight and level in the scenario's NED plane, its height above
    // the curved Earth growing by micrometres a frame (textures reused, transmittance not).
    r.render(sc, 5);
    Scene crept = sc;
    crept.pose.height_agl_m += 3e-6;
    EXPECT_EQ(cv::countNonZero(r.render(crept, 6).image != Renderer(pan, sensor).render(crept, 6).image), 0);
    Scene sun = sc;
    sun.environment.sun.azimuth_ned_rad += 0.05;
    EXPECT_TRUE(fresh_equal(sun));
    Scene clouds = sc;
    clouds.environment.cloud_cover = 0.5;
    EXPECT_TRUE(fresh_equal(clouds));
    // A window after the full frame: its own nodes, the crop's pixels.
    const cv::Rect roi(600, 400, 150, 100);
    EXPECT_EQ(cv::countNonZero(r.render_window(sc, 4, roi).image != r.render(sc, 4).image(roi)), 0);
  }
}

TEST(Renderer, WindowEqualsCropOfFullFrameBitExact) {
  const CameraModel pan = CameraModel::panchromatic_default();
  Scene sc;
  sc.pose.height_agl_m = 800;
  sc.pose.pitch_rad = deg_to_rad(1);
  sc.pose.roll_rad = deg_to_rad(7);
  sc.environment.cloud_cover = 0.5;
  sc.environment.sun.azimuth_ned_rad = deg_to_rad(15);
  sc.environment.sun.elevation_rad = deg_to_rad(12);
  Intruder a, b;
  a.position_ned_m = Vec3(1100, 40, -10);
  a.velocity_ned_mps = Vec3(-40, 5, 0);
  b.type = AircraftType::kB737_800;
  b.position_ned_m = Vec3(4000, -900, -200);
  b.velocity_ned_mps = Vec3(0, 150, 0);
  sc.intruders = {a, b};
  struct Cam {
    CameraModel model;
    Modality mod;
  };
  const Cam cams[] = {{pan, Modality::kPanchromatic},
                      {pan, Modality::kColor},
                      {CameraModel::from_fov(320, 240, deg_to_rad(24), deg_to_rad(18)), Modality::kThermal}};
  for (const Cam& c : cams) {
    SensorModel s;
    s.modality = c.mod;
    const Renderer r(c.model, s);
    const RenderResult full = r.render(sc, 9);
    const int w = c.model.width(), h = c.model.height();
    const IntruderTruth& t = full.truth[0];
    const cv::Rect rois[] = {cv::Rect(static_cast<int>(t.projected_px.x()) - 75, static_cast<int>(t.projected_px.y()) - 50, 150, 100),
                             cv::Rect(0, 0, 150, 100), cv::Rect(w - 150, h - 100, 150, 100),
                             cv::Rect(w - 37, 5, 37, 61), cv::Rect(101, 77, 1, 1), cv::Rect(-20, -20, 60, 50)};
    for (const cv::Rect& roi : rois) {
      const RenderResult win = r.render_window(sc, 9, roi);
      const cv::Rect clipped = roi & cv::Rect(0, 0, w, h);
      ASSERT_EQ(win.roi, clipped);
      ASSERT_EQ(win.image.size(), clipped.size());
      const cv::Mat diff = win.image != full.image(clipped);
      EXPECT_EQ(cv::countNonZero(diff), 0) << "modality " << static_cast<int>(c.mod) << " roi " << roi;
      for (size_t k = 0; k < full.truth.size(); ++k) {
        const auto& a = win.truth[k].centroid_px;
        const auto& b = full.truth[k].centroid_px;
        EXPECT_TRUE(a == b || (!a.allFinite() && !b.allFinite())) << a.transpose() << " vs " << b.transpose();
        EXPECT_EQ(win.truth[k].bbox, full.truth[k].bbox);
      }
    }
  }
}

TEST(Renderer, ThermalIs14BitWithHotEngineAndColdZenith) {
  const CameraModel ir = CameraModel::from_fov(320, 240, deg_to_rad(24), deg_to_rad(18));
  SensorModel s;
  s.modality = Modality::kThermal;
  const Renderer r(ir, s);
  Scene sc;
  sc.pose.height_agl_m = 1000;
  sc.environment.sun.enabled = false;
  Intruder in;
  in.type = AircraftType::kB737_800;
  in.position_ned_m = Vec3(1500, 0, -60);
  in.velocity_ned_mps = Vec3(0, 150, 0);
  sc.intruders = {in};
  const RenderResult res = r.render(sc, 0);
  ASSERT_EQ(res.image.type(), CV_16UC1);
  double lo, hi;
  cv::minMaxLoc(res.image, &lo, &hi);
  EXPECT_LE(hi, 16383.0);
  EXPECT_GE(lo, 0.0);
  // Sky just above the horizon is near air temperature (counts_at_air); the engines are hotter
  // than the airframe, which is warmer than the sky.
  const IntruderTruth& t = res.truth[0];
  ASSERT_TRUE(t.visible);
  double tgt_max;
  cv::minMaxLoc(res.image(t.bbox), nullptr, &tgt_max);
  const double sky = cv::mean(res.image(cv::Rect(0, 0, 320, 20)))[0];
  EXPECT_GT(tgt_max, sky + 40 * 20);  // engine >= 20 K above the sky after haze
  // Zenith colder than the horizon: look up 80 deg.
  Scene up = sc;
  up.intruders.clear();
  up.pose.pitch_rad = deg_to_rad(80);
  const double zenith = cv::mean(r.render(up, 0).image)[0];
  const double expected_zenith = s.counts_at_air + s.counts_per_kelvin *
                                     (sky_brightness_temperature_k(288.15, 0.75, deg_to_rad(80)) - 288.15);
  EXPECT_NEAR(zenith, expected_zenith, 40 * 1.0);  // within 1 K
  EXPECT_LT(zenith, sky - 40 * 10);
  // The sun disk saturates the 14-bit range.
  up.pose.pitch_rad = deg_to_rad(30);
  up.environment.sun.enabled = true;
  up.environment.sun.azimuth_ned_rad = 0;
  up.environment.sun.elevation_rad = deg_to_rad(30);
  double sun_max;
  cv::minMaxLoc(r.render(up, 0).image, nullptr, &sun_max);
  EXPECT_EQ(sun_max, 16383.0);
}

TEST(Renderer, BadInputIsRejectedWithAReason) {
  const Renderer r(pinhole(), clean());
  Scene sc;
  sc.pose.roll_rad = NAN;
  try {
    r.render(sc, 0);
    FAIL() << "NaN roll accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("roll"), std::string::npos);
  }
  sc.pose.roll_rad = 0;
  EXPECT_THROW(r.render_window(sc, 0, cv::Rect(5000, 0, 10, 10)), std::invalid_argument);
  sc.environment.cloud_cover = 2;
  EXPECT_THROW(r.render(sc, 0), std::invalid_argument);
  SensorModel bad;
  bad.blur_sigma_px = -1;
  EXPECT_THROW(Renderer(pinhole(), bad), std::invalid_argument);
}

TEST(Renderer, CloseAndDegenerateIntrudersStayBounded) {
  const Renderer r(CameraModel::panchromatic_default(), clean());
  Intruder close;  // a B737 30 m ahead fills more than the frame; parts behind the lens are cut
  close.type = AircraftType::kB737_800;
  close.position_ned_m = Vec3(30, 0, 0);
  close.velocity_ned_mps = Vec3(0, 100, 0);
  Intruder coincident;  // at the camera itself
  Scene s = scene_with(close);
  s.intruders.push_back(coincident);
  const RenderResult res = r.render(s, 0);
  ASSERT_EQ(res.truth.size(), 2u);
  EXPECT_TRUE(res.truth[0].in_fov);
  EXPECT_GT(res.truth[0].area_px, 0.2 * 1280 * 960);  // a 180 px tall fuselage across the frame
  EXPECT_FALSE(res.truth[1].in_fov);
  EXPECT_FALSE(res.truth[1].visible);
  EXPECT_EQ(res.truth[1].area_px, 0.0);
  EXPECT_EQ(res.image.size(), cv::Size(1280, 960));
}
