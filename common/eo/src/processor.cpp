#include "dsaa/eo/processor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <opencv2/core.hpp>

#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"

namespace dsaa::eo {

const char* to_string(Status s) {
  switch (s) {
    case Status::Detected: return "detected";
    case Status::NoDetection: return "no_detection";
    case Status::OutOfFov: return "out_of_fov";
    case Status::SunGlare: return "sun_glare";
    case Status::HorizonClutter: return "horizon_clutter";
    case Status::NoFreshFrame: return "no_fresh_frame";
    case Status::BadRequest: return "bad_request";
  }
  return "?";
}

EoConfig load_eo_config(const config::Config& c) {
  EoConfig cfg;
  if (auto e = c.optional_child("eo_detection")) {
    if (e->has("ground_elevation_m"))
      e->fail("ground_elevation_m", "was removed: the ground height comes with the navigation state "
                                    "(NavState.ground_alt_m, docs/topics.md)");
    e->check_keys({"max_frame_age_s", "frame_history", "publish_windows", "dark_window_mean", "target_altitude_m",
                   "horizon", "motion_compensation", "cue_floor_sigma_deg", "rate_memory_s",
                   "rate_max_cue_sigma_deg", "rate_min_span_s"});
    cfg.motion_compensation = e->get<bool>("motion_compensation", cfg.motion_compensation);
    cfg.max_frame_age_ns = core::s_to_ns(e->get_range("max_frame_age_s", 0.001, 10, core::ns_to_s(cfg.max_frame_age_ns)));
    cfg.frame_history = static_cast<std::size_t>(e->get_range("frame_history", 1, 64, static_cast<double>(cfg.frame_history)));
    cfg.publish_windows = e->get<bool>("publish_windows", cfg.publish_windows);
    cfg.dark_window_mean = e->get_range("dark_window_mean", 0, 255, cfg.dark_window_mean);
    cfg.target_altitude_m = e->get_range("target_altitude_m", -500, 20000, cfg.target_altitude_m);
    cfg.cue_floor_sigma_rad = core::deg_to_rad(e->get_range("cue_floor_sigma_deg", 0, 10, core::rad_to_deg(cfg.cue_floor_sigma_rad)));
    cfg.rate_memory_s = e->get_range("rate_memory_s", 0, 60, cfg.rate_memory_s);
    cfg.rate_max_cue_sigma_rad =
        core::deg_to_rad(e->get_range("rate_max_cue_sigma_deg", 0, 30, core::rad_to_deg(cfg.rate_max_cue_sigma_rad)));
    cfg.rate_min_span_s = e->get_range("rate_min_span_s", 0, 60, cfg.rate_min_span_s);
    if (auto h = e->optional_child("horizon")) {
      h->check_keys({"band_px", "min_elongation", "max_angle_deg", "span_elongation"});
      cfg.horizon.band_px = h->get_range("band_px", 0, 100, cfg.horizon.band_px);
      cfg.horizon.min_elongation = h->get_range("min_elongation", -1, 100, cfg.horizon.min_elongation);
      cfg.horizon.span_elongation = h->get_range("span_elongation", 0, 100, cfg.horizon.span_elongation);
      cfg.horizon.max_angle_rad = core::deg_to_rad(h->get_range("max_angle_deg", 0, 90, core::rad_to_deg(cfg.horizon.max_angle_rad)));
    }
  }
  vision::DetectorParams vis = c.has("detector") ? vision::detector_params_from_config(c.child("detector")) : vision::DetectorParams{};
  vision::DetectorParams ir = vis;
  if (c.has("detector_thermal")) ir = vision::detector_params_from_config(c.child("detector_thermal"), vis);
  for (const auto& cc : c.list("cameras")) {
    cc.check_keys({"id", "modality", "model", "detector", "image_topic", "info_topic"});
    CameraConfig cam;
    cam.id = cc.get<std::string>("id");
    if (cam.id.empty() || cam.id.size() > 15) cc.fail("id", "must have 1 to 15 characters");
    for (const auto& other : cfg.cameras)
      if (other.id == cam.id) cc.fail("id", "'" + cam.id + "' is used by two cameras");
    const std::string modality = cc.get_enum("modality", {"panchromatic", "color", "thermal_ir"});
    cam.modality = modality == "thermal_ir" ? Modality::ThermalIr : modality == "color" ? Modality::Color : Modality::Panchromatic;
    cam.model = vision::CameraModel::from_config(cc.child("model"));
    cam.detector = cam.thermal() ? ir : vis;
    if (cc.has("detector")) cam.detector = vision::detector_params_from_config(cc.child("detector"), cam.detector);
    cam.image_topic = cc.get<std::string>("image_topic", "dsaa/camera/" + cam.id + "/image");
    cam.info_topic = cc.get<std::string>("info_topic", "dsaa/camera/" + cam.id + "/info");
    cfg.cameras.push_back(std::move(cam));
  }
  if (cfg.cameras.empty()) c.fail("cameras", "needs at least one camera");
  return cfg;
}

Request request_from_cue(const tracking::EoCue& cue, double ownship_alt_m, double ownship_pitch_rad,
                         double ownship_roll_rad) {
  Request q;
  q.request_id = cue.request_id;
  q.track_id = cue.track_id;
  q.t_ns = cue.t_ns;
  q.range_m = cue.range_m;
  q.azimuth_rad = cue.azimuth_rad;
  q.elevation_rad = cue.elevation_rad;
  q.range_sigma_m = cue.range_sigma_m;
  q.azimuth_sigma_rad = cue.azimuth_sigma_rad;
  q.elevation_sigma_rad = cue.elevation_sigma_rad;
  q.ownship_alt_m = ownship_alt_m;
  q.ownship_pitch_rad = ownship_pitch_rad;
  q.ownship_roll_rad = ownship_roll_rad;
  return q;
}

std::string check_request(const Request& q) {
  if (!std::isfinite(q.range_m) || q.range_m < 1 || q.range_m > 20000) return "range_m not finite or outside [1, 20000]";
  if (!std::isfinite(q.azimuth_rad) || std::abs(q.azimuth_rad) > core::kPi) return "azimuth_rad not finite or outside [-pi, pi]";
  if (!std::isfinite(q.elevation_rad) || std::abs(q.elevation_rad) > core::kPi / 2)
    return "elevation_rad not finite or outside [-pi/2, pi/2]";
  if (!(q.range_sigma_m >= 0 && q.range_sigma_m <= 5000)) return "range_sigma_m NaN or outside [0, 5000]";
  if (!(q.azimuth_sigma_rad >= 0 && q.azimuth_sigma_rad <= 0.5)) return "azimuth_sigma_rad NaN or outside [0, 0.5]";
  if (!(q.elevation_sigma_rad >= 0 && q.elevation_sigma_rad <= 0.5)) return "elevation_sigma_rad NaN or outside [0, 0.5]";
  if (q.t_ns <= 0) return "header.sample_time_ns missing";
  return "";
}

// ------------------------------------------------------------------------------ frame store

StoreFrameSource::StoreFrameSource(std::size_t cameras, std::size_t history) : errors_(cameras) {
  for (std::size_t i = 0; i < cameras; ++i) stores_.push_back(std::make_unique<vision::FrameStore>(history));
}

void StoreFrameSource::push(std::size_t i, vision::Frame f) { stores_.at(i)->push(std::move(f)); }

void StoreFrameSource::set_error(std::size_t i, const std::string& why) {
  std::lock_guard<std::mutex> l(m_);
  errors_.at(i) = why;
}

std::string StoreFrameSource::error(std::size_t i) const {
  std::lock_guard<std::mutex> l(m_);
  return errors_.at(i);
}

std::vector<int64_t> StoreFrameSource::frame_times(std::size_t i, int64_t t_ns, int64_t max_age_ns) {
  return stores_.at(i)->times(t_ns, max_age_ns);
}

std::optional<vision::Frame> StoreFrameSource::frame(std::size_t i, int64_t sample_time_ns, const cv::Rect&) {
  return stores_.at(i)->at(sample_time_ns);  // whole frames: every region is covered
}

// ------------------------------------------------------------------------------ processor

Processor::Processor(EoConfig cfg) : cfg_(std::move(cfg)) {
  for (const auto& c : cfg_.cameras) {
    detectors_.push_back(std::make_unique<vision::Detector>(c.detector));
    models_.push_back(std::make_shared<vision::CameraModel>(c.model));
  }
}

int Processor::camera_index(const std::string& id) const {
  for (std::size_t i = 0; i < cfg_.cameras.size(); ++i)
    if (cfg_.cameras[i].id == id) return static_cast<int>(i);
  return -1;
}

void Processor::set_model(std::size_t i, std::shared_ptr<const vision::CameraModel> m) {
  std::lock_guard<std::mutex> l(models_m_);
  models_.at(i) = std::move(m);
}

std::shared_ptr<const vision::CameraModel> Processor::model(std::size_t i) const {
  std::lock_guard<std::mutex> l(models_m_);
  return models_.at(i);
}

bool Processor::add_attitude(int64_t t_ns, double heading_rad, double pitch_rad, double roll_rad) {
  tracking::NavSample s;  // attitude only: the IP side needs no own-ship dynamics
  s.t_ns = t_ns;
  s.attitude.heading_rad = heading_rad;
  s.attitude.pitch_rad = pitch_rad;
  s.attitude.roll_rad = roll_rad;
  std::lock_guard<std::mutex> l(attitude_m_);
  if (t_ns == attitudes_.newest_ns()) return true;  // a repeated sample
  return static_cast<bool>(attitudes_.add(s));
}

bool Processor::set_ground_alt_m(double ground_alt_m) {
  if (std::isfinite(ground_alt_m) && !(ground_alt_m >= -500 && ground_alt_m <= 9000)) return false;
  ground_alt_m_.store(ground_alt_m, std::memory_order_relaxed);
  return true;
}

std::optional<tracking::Attitude> Processor::attitude_at(int64_t t_ns) const {
  if (!cfg_.motion_compensation) return std::nullopt;
  tracking::Attitude a;
  std::lock_guard<std::mutex> l(attitude_m_);
  if (!attitudes_.attitude_at(t_ns, a)) return std::nullopt;
  return a;
}

void Processor::remember_cue(uint32_t track, int64_t t_ns, const core::Vec3& los_ned, double sigma_rad) {
  auto& v = cues_[track];
  if (!v.empty() && t_ns <= v.back().t_ns) return;  // cues in time order only
  v.push_back({t_ns, los_ned, sigma_rad});
  const int64_t keep = t_ns - core::s_to_ns(cfg_.rate_memory_s);
  while (!v.empty() && v.front().t_ns < keep) v.erase(v.begin());
  // Forget tracks no longer cued (track ids are not reused within a run).
  const int64_t gone = t_ns - core::s_to_ns(10 * std::max(cfg_.rate_memory_s, 1.0));
  for (auto it = cues_.begin(); it != cues_.end();) it = it->second.back().t_ns < gone ? cues_.erase(it) : std::next(it);
}

std::optional<core::Vec3> Processor::los_rate_ned(uint32_t track, int64_t t_ns) const {
  const auto it = cues_.find(track);
  if (it == cues_.end()) return std::nullopt;
  // Least-squares slope of each component over the precise cues of the memory.
  double n = 0, st = 0, stt = 0;
  core::Vec3 sy = core::Vec3::Zero(), sty = core::Vec3::Zero();
  int64_t t0 = 0, t1 = 0;
  for (const CueSample& c : it->second) {
    if (c.sigma_rad > cfg_.rate_max_cue_sigma_rad || t_ns - c.t_ns > core::s_to_ns(cfg_.rate_memory_s)) continue;
    const double t = core::ns_to_s(c.t_ns - t_ns);
    if (n == 0) t0 = c.t_ns;
    t1 = c.t_ns;
    n += 1;
    st += t;
    stt += t * t;
    sy += c.los_ned;
    sty += t * c.los_ned;
  }
  if (n < 3 || core::ns_to_s(t1 - t0) < cfg_.rate_min_span_s) return std::nullopt;
  const double den = n * stt - st * st;
  if (!(den > 0)) return std::nullopt;
  return core::Vec3((n * sty - st * sy) / den);
}

namespace {

Status from_detector(vision::DetectionStatus s) {
  using S = vision::DetectionStatus;
  switch (s) {
    case S::Detected: return Status::Detected;
    case S::NoDetection: return Status::NoDetection;
    case S::SunGlare: return Status::SunGlare;
    case S::ExtentTooSmall:
    case S::ExtentTooLarge:
    case S::ComparableSegment:
    case S::HorizonFragment:
    case S::BorderClutter: return Status::HorizonClutter;
    case S::OutOfImage: return Status::OutOfFov;
    case S::BadInput: return Status::BadRequest;
  }
  return Status::BadRequest;
}

core::Mat3 dcm(const tracking::Attitude& a) { return core::m321(a.heading_rad, a.pitch_rad, a.roll_rad); }

// The pixels the detector reads around a region: the small-target stage's noise square and its
// filters; the edge techniques read inside the region only.
int read_margin(const vision::DetectorParams& p) {
  const auto& s = p.small_target;
  return std::max(s.noise_half_px, vision::rate_bank_margin_px(s)) +
         static_cast<int>(std::ceil(3 * std::max(s.filter_sigma_px, s.background_sigma_px))) + 1;
}

}  // namespace

struct Processor::Pending {
  std::size_t cam;
  std::shared_ptr<const vision::CameraModel> model;
  vision::Frame frame;
  Eigen::Vector2d uv;
  Eigen::Matrix2d cov_px;
  vision::Window region;
  std::optional<tracking::Attitude> att;  // own-ship attitude at the frame's time
};

Answer Processor::answer(const Request& q, FrameSource& src) {
  Answer a;
  ++counters_.answered;
  a.technique = detectors_.front()->technique();
  auto done = [&](Status s, const std::string& why) {
    a.status = s;
    a.reason = why;
    return a;
  };
  if (const std::string bad = check_request(q); !bad.empty()) return done(Status::BadRequest, bad);
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < cfg_.cameras.size(); ++i)
    if (q.camera_hint.empty() || cfg_.cameras[i].id == q.camera_hint) candidates.push_back(i);
  if (candidates.empty()) return done(Status::BadRequest, "unknown camera '" + q.camera_hint + "'");

  const core::Vec3 los = core::los_unit(q.azimuth_rad, q.elevation_rad);
  const auto att_q = attitude_at(q.t_ns);
  std::optional<core::Vec3> rate;
  if (att_q) {
    remember_cue(q.track_id, q.t_ns, dcm(*att_q).transpose() * core::los_unit(q.azimuth_rad, q.elevation_rad),
                 std::max(q.azimuth_sigma_rad, q.elevation_sigma_rad));
    rate = los_rate_ned(q.track_id, q.t_ns);
  }
  // The cued line of sight in the BRF of a frame taken at t (own-ship rotation; the line of
  // sight's own rate once the track has two EO fixes).
  auto los_at = [&](int64_t t, const std::optional<tracking::Attitude>& att_t) -> core::Vec3 {
    if (!att_q || !att_t) return los;
    core::Vec3 ned = dcm(*att_q).transpose() * los;
    if (rate) ned = (ned + *rate * core::ns_to_s(t - q.t_ns)).normalized();
    return dcm(*att_t) * ned;
  };
  const double floor2 = cfg_.cue_floor_sigma_rad * cfg_.cue_floor_sigma_rad;
  const Eigen::Matrix2d cov_angles =
      Eigen::Vector2d(q.azimuth_sigma_rad * q.azimuth_sigma_rad + floor2, q.elevation_sigma_rad * q.elevation_sigma_rad + floor2)
          .asDiagonal();

  bool any_fov = false, turned_out = false;
  std::string stale;
  std::optional<Pending> chosen, dark;
  for (std::size_t i : candidates) {
    const auto model = this->model(i);
    if (!model->in_fov_brf(q.azimuth_rad, q.elevation_rad)) continue;
    any_fov = true;
    const auto note_stale = [&](const std::string& extra) {
      const std::string why = src.no_frame_reason(i);
      stale += (stale.empty() ? "" : ", ") + cfg_.cameras[i].id + (why.empty() ? "" : " (" + why + ")") + extra;
    };
    const std::vector<int64_t> times = src.frame_times(i, q.t_ns, cfg_.max_frame_age_ns);
    if (times.empty()) {
      note_stale("");
      continue;
    }
    int64_t ft = times.front();
    for (int64_t t : times)
      if (std::llabs(t - q.t_ns) < std::llabs(ft - q.t_ns) || (std::llabs(t - q.t_ns) == std::llabs(ft - q.t_ns) && t > ft)) ft = t;
    const auto att_f = att_q ? attitude_at(ft) : std::nullopt;
    const auto uv = model->project_brf(los_at(ft, att_f));
    if (!uv) {  // the own-ship turned the cue out of this camera by the frame's time
      turned_out = true;
      continue;
    }
    const vision::Detector& det = *detectors_[i];
    const auto& dp = det.params();
    const Eigen::Matrix2d jinv = model->angle_jacobian(*uv).inverse();  // d(u, v) / d(az, el)
    const Eigen::Matrix2d cov_px = jinv * cov_angles * jinv.transpose();
    const vision::Window region = vision::search_region(dp.region, dp.window, *uv, cov_px, q.range_m,
                                                        model->intrinsics().fx, model->width(), model->height());
    if (region.empty()) {
      turned_out = true;
      continue;
    }
    const int m = read_margin(dp);
    const cv::Rect roi = cv::Rect(region.x - m, region.y - m, region.width + 2 * m, region.height + 2 * m) &
                         cv::Rect(0, 0, model->width(), model->height());
    auto frame = src.frame(i, ft, roi);
    if (!frame) {
      note_stale(" (frame gone)");
      continue;
    }
    Pending p{i, model, std::move(*frame), *uv, cov_px, region, att_f};
    if (!cfg_.cameras[i].thermal() && cfg_.dark_window_mean > 0) {
      const cv::Rect in_frame = cv::Rect(region.x, region.y, region.width, region.height) - p.frame.origin;
      if (cv::mean(p.frame.image(in_frame))[0] < cfg_.dark_window_mean) {
        if (!dark) dark = std::move(p);
        continue;  // too dark for the visible camera: hand over to IR (thesis 3.3)
      }
    }
    chosen = std::move(p);
    break;
  }
  if (!chosen) chosen = std::move(dark);
  if (!chosen) {
    if (!any_fov) return done(Status::OutOfFov, "no camera's field of view holds the cue");
    if (stale.empty() && turned_out) return done(Status::OutOfFov, "the own-ship turned the cue out of view by the frame's time");
    return done(Status::NoFreshFrame, "no frame within max_frame_age_s: " + stale);
  }

  Pending& c = *chosen;
  const vision::Detector& det = *detectors_[c.cam];
  const auto& dp = det.params();
  a.camera = static_cast<int>(c.cam);
  a.camera_id = cfg_.cameras[c.cam].id;
  a.technique = det.technique();
  a.frame_time_ns = c.frame.sample_time_ns;
  a.cue_px = c.uv;
  a.cue_cov_px = c.cov_px;
  a.motion_compensated = att_q && c.att;
  if (a.motion_compensated) ++counters_.motion_compensated;

  // The frames the small-target stage integrates: the reference, then older ones of the
  // integration window, each shifted to where the cue lies in it.
  std::vector<vision::FrameView> views{vision::FrameView{c.frame.image, c.frame.origin, {0, 0}}};
  if (det.uses_small_target(q.range_m, *c.model) && dp.small_target.max_frames > 1) {
    const int64_t window_ns = core::s_to_ns(dp.small_target.integration_window_s);
    std::vector<int64_t> older;
    for (int64_t t : src.frame_times(c.cam, a.frame_time_ns, window_ns))
      if (t < a.frame_time_ns) older.push_back(t);
    std::sort(older.rbegin(), older.rend());
    const int m = read_margin(dp);
    for (int64_t t : older) {
      if (static_cast<int>(views.size()) >= dp.small_target.max_frames) break;
      const auto att_t = att_q ? attitude_at(t) : std::nullopt;
      if (att_q && !att_t) continue;  // no attitude then: the shift is unknown
      const auto uv_t = c.model->project_brf(los_at(t, att_t));
      if (!uv_t) continue;
      const Eigen::Vector2d d = *uv_t - c.uv;
      const cv::Point shift(static_cast<int>(std::lround(d.x())), static_cast<int>(std::lround(d.y())));
      const cv::Rect roi = cv::Rect(c.region.x - m + shift.x, c.region.y - m + shift.y, c.region.width + 2 * m,
                                    c.region.height + 2 * m) &
                           cv::Rect(0, 0, c.model->width(), c.model->height());
      if (roi.empty()) continue;
      auto f = src.frame(c.cam, t, roi);
      if (!f) continue;
      views.push_back(vision::FrameView{f->image, f->origin, shift, core::ns_to_s(t - a.frame_time_ns)});
    }
    if (views.size() > 1) ++counters_.multi_frame;
  }

  vision::Cue cue;
  cue.uv = c.uv;
  cue.range_m = q.range_m;
  cue.target_altitude_m = cfg_.target_altitude_m;
  cue.region = c.region;
  if (dp.region.mode == vision::RegionMode::Covariance) cue.cov_px = c.cov_px;
  // The horizon as the frame saw it: the frame-time attitude when known, else the request's.
  const double ground_known = ground_alt_m_.load(std::memory_order_relaxed);
  a.ground_unknown = !std::isfinite(ground_known);
  if (a.ground_unknown) ++counters_.ground_unknown;
  const double ground = std::isfinite(ground_known) ? ground_known : 0.0;
  cue.horizon = vision::HorizonTest{{c.att ? c.att->pitch_rad : q.ownship_pitch_rad, c.att ? c.att->roll_rad : q.ownship_roll_rad,
                                     q.ownship_alt_m - ground},
                                    cfg_.horizon};
  a.detection = det.detect_frames(views, *c.model, cue, c.frame.saturated_fraction);
  const vision::Detection& d = a.detection;
  counters_.horizon_fragments += static_cast<uint64_t>(d.horizon_fragments);
  a.small_target = d.small_target;
  a.status = from_detector(d.status);
  a.reason = d.status == vision::DetectionStatus::Detected ? "" : std::string(vision::to_string(d.status)) + ": " + d.reason;
  a.frame = c.frame;  // header copy: the pixels are shared
  if (d.status == vision::DetectionStatus::Detected) {
    a.azimuth_rad = d.azimuth_rad;
    a.elevation_rad = d.elevation_rad;
    a.covariance_rad2 = d.covariance_rad2;
  }
  return a;
}

}  // namespace dsaa::eo
