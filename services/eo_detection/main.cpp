// eo_detection — radar-cued EO detection (thesis 6.1, issue 3). Subscribes to EO requests and to
// every configured camera's images and info; answers each request exactly once on
// dsaa/eo/measurements with the frame nearest the request's sample time (never one farther than
// eo_detection.max_frame_age_s), from the first camera whose field of view holds the cue
// (panchromatic by day; IR when the visible window is too dark). Publishes the window crop on
// dsaa/eo/windows. README.md in this folder.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa/tracking/nav_history.hpp"
#include "dsaa/vision/detector.hpp"
#include "dsaa/vision/frame_store.hpp"
#include "dsaa/vision/horizon.hpp"
#include "dsaa_msgs/Camera.h"
#include "dsaa_msgs/CameraPubSubTypes.h"
#include "dsaa_msgs/Eo.h"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/EoPubSubTypes.h"

using namespace dsaa;

namespace {

template <size_t N>
std::string str(const std::array<char, N>& a) {
  return std::string(a.data(), strnlen(a.data(), N));
}

struct Camera {
  std::string id;
  bool thermal = false;
  std::unique_ptr<vision::Detector> detector;
  vision::FrameStore frames;
  mutable std::mutex m;
  std::shared_ptr<const vision::CameraModel> model;
  std::string last_frame_error;
  std::shared_ptr<void> image_reader, info_reader;
  explicit Camera(size_t history) : frames(history) {}
  std::shared_ptr<const vision::CameraModel> get_model() const {
    std::lock_guard<std::mutex> l(m);
    return model;
  }
};

// An answer slower than this is logged with where its time went, and counted (slow_answers).
constexpr double kSlowAnswerMs = 10.0;

msg::EoStatus to_msg(vision::DetectionStatus s) {
  using S = vision::DetectionStatus;
  switch (s) {
    case S::Detected: return msg::EO_DETECTED;
    case S::NoDetection: return msg::EO_NO_DETECTION;
    case S::SunGlare: return msg::EO_SUN_GLARE;
    case S::ExtentTooSmall:
    case S::ExtentTooLarge:
    case S::ComparableSegment:
    case S::BorderClutter: return msg::EO_HORIZON_CLUTTER;
    case S::OutOfImage: return msg::EO_OUT_OF_FOV;
    case S::BadInput: return msg::EO_BAD_REQUEST;
  }
  return msg::EO_BAD_REQUEST;
}

msg::EoTechnique to_msg(vision::Technique t) {
  using T = vision::Technique;
  switch (t) {
    case T::EdgeLabeling: return msg::EO_TECH_EDGE_LABELING;
    case T::EdgeLabelingRayleigh: return msg::EO_TECH_EDGE_LABELING_RAYLEIGH;
    case T::Binarization: return msg::EO_TECH_BINARIZATION;
    case T::Canny: return msg::EO_TECH_CANNY;
    case T::Morphological: return msg::EO_TECH_MORPHOLOGICAL;
  }
  return msg::EO_TECH_EDGE_LABELING;
}

/// Image message -> owned frame; a reason when the image does not fit the camera.
template <typename Img>
std::optional<std::string> to_frame(const Img& img, const vision::CameraModel& cam, bool thermal,
                                    const vision::DetectorParams& p, vision::Frame& out) {
  std::ostringstream why;
  if (img.width() != cam.width() || img.height() != cam.height()) {
    why << "image " << img.width() << "x" << img.height() << " but camera is " << cam.width() << "x" << cam.height();
    return why.str();
  }
  const uint32_t fmt = img.pixel_format();
  const bool ok_format = thermal ? fmt == msg::PIXEL_MONO16 : (fmt == msg::PIXEL_MONO8 || fmt == msg::PIXEL_BAYER_RG8);
  if (!ok_format) {
    why << "pixel format " << fmt << " not accepted on a " << (thermal ? "thermal" : "visible") << " camera";
    return why.str();
  }
  const size_t bpp = thermal ? 2 : 1;
  if (img.step() < img.width() * bpp || size_t(img.step()) * img.height() > img.data().size()) {
    why << "row step " << img.step() << " does not fit width " << img.width();
    return why.str();
  }
  const cv::Mat view(img.height(), img.width(), thermal ? CV_16UC1 : CV_8UC1,
                     const_cast<uint8_t*>(img.data().data()), img.step());
  if (fmt == msg::PIXEL_BAYER_RG8) cv::cvtColor(view, out.image, cv::COLOR_BayerRG2GRAY);
  else out.image = view.clone();
  out.sample_time_ns = img.header().sample_time_ns();
  out.saturated_fraction =
      vision::saturated_fraction(out.image, thermal ? p.saturation_level_16bit : p.saturation_level_8bit);
  return std::nullopt;
}

std::shared_ptr<const vision::CameraModel> model_from_info(const msg::CameraInfo& i) {
  core::Mat3 r;
  for (int k = 0; k < 9; ++k) r(k / 3, k % 3) = i.alignment_brf_to_crf()[k];
  return std::make_shared<vision::CameraModel>(i.width(), i.height(),
                                               vision::Intrinsics{i.fx(), i.fy(), i.cx(), i.cy(), i.skew()},
                                               vision::Distortion{i.k1(), i.k2(), i.p1(), i.p2(), i.k3()}, r);
}

std::string check_request(const msg::EoRequest& q) {
  if (!std::isfinite(q.range_m()) || q.range_m() < 1 || q.range_m() > 20000) return "range_m not finite or outside [1, 20000]";
  if (!std::isfinite(q.azimuth_rad()) || std::abs(q.azimuth_rad()) > core::kPi) return "azimuth_rad not finite or outside [-pi, pi]";
  if (!std::isfinite(q.elevation_rad()) || std::abs(q.elevation_rad()) > core::kPi / 2)
    return "elevation_rad not finite or outside [-pi/2, pi/2]";
  if (!(q.range_sigma_m() >= 0 && q.range_sigma_m() <= 5000)) return "range_sigma_m NaN or outside [0, 5000]";
  if (!(q.azimuth_sigma_rad() >= 0 && q.azimuth_sigma_rad() <= 0.5)) return "azimuth_sigma_rad NaN or outside [0, 0.5]";
  if (!(q.elevation_sigma_rad() >= 0 && q.elevation_sigma_rad() <= 0.5)) return "elevation_sigma_rad NaN or outside [0, 0.5]";
  if (q.header().sample_time_ns() <= 0) return "header.sample_time_ns missing";
  return "";
}

class EoDetection {
 public:
  explicit EoDetection(runtime::Service& svc) : svc_(svc) {
    const auto& c = svc.config();
    c.check_keys({"service", "log", "dds", "health", "topics", "eo_detection", "cameras", "detector", "detector_thermal"});
    const auto e = c.child("eo_detection");
    e.check_keys({"max_frame_age_s", "frame_history", "publish_windows", "dark_window_mean", "target_altitude_m",
                  "ground_elevation_m", "horizon_band_px", "motion_compensation"});
    motion_compensation_ = e.get<bool>("motion_compensation", true);
    max_age_ns_ = core::s_to_ns(e.get_range("max_frame_age_s", 0.001, 10, 0.25));
    const size_t history = static_cast<size_t>(e.get_range("frame_history", 1, 64, 4));
    publish_windows_ = e.get<bool>("publish_windows", true);
    dark_mean_ = e.get_range("dark_window_mean", 0, 255, 25);
    target_alt_m_ = e.get_range("target_altitude_m", -500, 20000, 1000);
    ground_elevation_m_ = e.get_range("ground_elevation_m", -500, 9000, 0);
    horizon_band_px_ = e.get_range("horizon_band_px", 0, 50, 3);
    vision::DetectorParams vis = c.has("detector") ? vision::detector_params_from_config(c.child("detector")) : vision::DetectorParams{};
    vision::DetectorParams ir = vis;
    if (c.has("detector_thermal")) ir = vision::detector_params_from_config(c.child("detector_thermal"), vis);

    for (const auto& cc : c.list("cameras")) {
      cc.check_keys({"id", "modality", "model", "detector", "image_topic", "info_topic"});
      auto cam = std::make_unique<Camera>(history);
      cam->id = cc.get<std::string>("id");
      if (cam->id.empty() || cam->id.size() > 15) cc.fail("id", "must have 1 to 15 characters");
      const std::string modality = cc.get_enum("modality", {"panchromatic", "color", "thermal_ir"});
      cam->thermal = modality == "thermal_ir";
      cam->model = std::make_shared<vision::CameraModel>(vision::CameraModel::from_config(cc.child("model")));
      vision::DetectorParams p = cam->thermal ? ir : vis;
      if (cc.has("detector")) p = vision::detector_params_from_config(cc.child("detector"), p);
      cam->detector = std::make_unique<vision::Detector>(p);
      const std::string image_topic = cc.get<std::string>("image_topic", "dsaa/camera/" + cam->id + "/image");
      const std::string info_topic = cc.get<std::string>("info_topic", "dsaa/camera/" + cam->id + "/info");
      Camera* raw = cam.get();
      if (cam->thermal) {
        cam->image_reader = svc.reader<msg::ImageThermalPubSubType>(
            image_topic, "image", [this, raw](const msg::ImageThermal& m, const runtime::SampleMeta&) { on_image(*raw, m); });
      } else {
        cam->image_reader = svc.reader<msg::ImageVisiblePubSubType>(
            image_topic, "image", [this, raw](const msg::ImageVisible& m, const runtime::SampleMeta&) { on_image(*raw, m); });
      }
      cam->info_reader = svc.reader<msg::CameraInfoPubSubType>(
          info_topic, "latched", [this, raw](const msg::CameraInfo& m, const runtime::SampleMeta&) { on_info(*raw, m); });
      cameras_.push_back(std::move(cam));
    }
    if (cameras_.empty()) c.fail("cameras", "needs at least one camera");
    measurements_ = svc.writer<msg::EoMeasurementPubSubType>(svc.topic("measurements", "dsaa/eo/measurements"), "event_reliable");
    if (publish_windows_) windows_ = svc.writer<msg::EoWindowPubSubType>(svc.topic("windows", "dsaa/eo/windows"), "image");
    if (motion_compensation_)
      nav_reader_ = svc.reader<msg::NavStatePubSubType>(
          svc.topic("nav", "dsaa/nav/state"), "sensor_fast", [this](const msg::NavState& n, const runtime::SampleMeta&) {
            if (!n.valid()) return;
            tracking::NavSample s;  // attitude only: the IP side needs no own-ship dynamics
            s.t_ns = n.header().sample_time_ns();
            s.attitude.heading_rad = n.heading_rad();
            s.attitude.pitch_rad = n.pitch_rad();
            s.attitude.roll_rad = n.roll_rad();
            std::lock_guard<std::mutex> l(attitude_m_);
            if (s.t_ns == attitudes_.newest_ns()) return;  // a repeated sample
            if (!attitudes_.add(s)) svc_.counters().add("err.nav");
          });
    requests_ = svc.reader<msg::EoRequestPubSubType>(
        svc.topic("requests", "dsaa/eo/requests"), "event_reliable",
        [this](const msg::EoRequest& q, const runtime::SampleMeta& meta) { on_request(q, meta); });
  }

 private:
  template <typename Img>
  void on_image(Camera& cam, const Img& img) {
    const auto model = cam.get_model();
    vision::Frame f;
    if (auto why = to_frame(img, *model, cam.thermal, cam.detector->params(), f)) {
      svc_.counters().add("err.image." + cam.id);
      std::lock_guard<std::mutex> l(cam.m);
      if (cam.last_frame_error != *why) svc_.log().warn("camera {}: rejected image: {}", cam.id, *why);
      cam.last_frame_error = *why;
      return;
    }
    {
      std::lock_guard<std::mutex> l(cam.m);
      cam.last_frame_error.clear();
    }
    cam.frames.push(std::move(f));
  }

  void on_info(Camera& cam, const msg::CameraInfo& info) {
    try {
      auto m = model_from_info(info);
      std::lock_guard<std::mutex> l(cam.m);
      cam.model = std::move(m);
      svc_.log().info("camera {}: model from camera info ({}x{}, fx {:.2f})", cam.id, info.width(), info.height(), info.fx());
    } catch (const std::invalid_argument& e) {
      svc_.counters().add("err.info." + cam.id);
      svc_.log().warn("camera {}: camera info rejected: {}", cam.id, e.what());
    }
  }

  void on_request(const msg::EoRequest& q, const runtime::SampleMeta& meta) {
    const auto t0 = std::chrono::steady_clock::now();
    msg::EoMeasurement out;
    out.request_id(q.request_id());
    out.track_id(q.track_id());
    out.request_received_ns(meta.reception_timestamp_ns);
    out.azimuth_rad(core::kNaN);
    out.elevation_rad(core::kNaN);
    out.covariance_rad2({core::kNaN, core::kNaN, core::kNaN, core::kNaN});
    out.centroid_u_px(core::kNaN);
    out.centroid_v_px(core::kNaN);
    out.header().sample_time_ns(q.header().sample_time_ns());
    out.technique(to_msg(cameras_.front()->detector->technique()));
    // Where the time of a slow answer went (a request should take well under a millisecond):
    // frame selection, detection, then the publication. Stamps not reached stay at t0 (0 ms).
    auto t_selected = t0, t_detected = t0;
    auto answer = [&](msg::EoStatus s, const std::string& reason) {
      out.status(s);
      out.reason(reason.substr(0, 95));
      const auto t_answer = std::chrono::steady_clock::now();
      out.processing_time_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(t_answer - t0).count());
      measurements_->publish(out);
      svc_.counters().add(std::string("status.") + std::to_string(static_cast<int>(s)));
      const auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
      const auto t_published = std::chrono::steady_clock::now();
      if (ms(t0, t_published) > kSlowAnswerMs) {
        svc_.counters().add("slow_answers");
        svc_.log().warn("request {}: answered in {:.1f} ms (frame selection {:.1f}, detection {:.1f}, publication {:.1f})",
                        q.request_id(), ms(t0, t_published), ms(t0, t_selected), ms(t_selected, t_detected),
                        ms(t_answer, t_published));
      }
    };
    if (const std::string bad = check_request(q); !bad.empty()) return answer(msg::EO_BAD_REQUEST, bad);
    const std::string hint = q.camera_hint().to_string();
    std::vector<Camera*> candidates;
    for (auto& c : cameras_)
      if (hint.empty() || c->id == hint) candidates.push_back(c.get());
    if (candidates.empty()) return answer(msg::EO_BAD_REQUEST, "unknown camera '" + hint + "'");

    const core::Vec3 los = core::los_unit(q.azimuth_rad(), q.elevation_rad());
    // The own-ship attitude at the cue's time and at each frame's: the window goes where the
    // cue lies in the frame's BRF (core::rebase_brf).
    auto attitude_at = [&](int64_t t) -> std::optional<tracking::Attitude> {
      if (!motion_compensation_) return std::nullopt;
      tracking::Attitude a;
      std::lock_guard<std::mutex> l(attitude_m_);
      if (!attitudes_.attitude_at(t, a)) return std::nullopt;
      return a;
    };
    auto dcm = [](const tracking::Attitude& a) { return core::m321(a.heading_rad, a.pitch_rad, a.roll_rad); };
    const auto att_q = attitude_at(q.header().sample_time_ns());
    bool any_fov = false;
    std::string stale;
    struct Pending {
      Camera* cam;
      std::shared_ptr<const vision::CameraModel> model;
      vision::Frame frame;
      Eigen::Vector2d uv;
      std::optional<tracking::Attitude> att;  // the own-ship attitude at the frame's time
    };
    std::optional<Pending> chosen, dark_fallback;
    for (Camera* c : candidates) {
      const auto model = c->get_model();
      if (!model->in_fov_brf(q.azimuth_rad(), q.elevation_rad())) continue;
      any_fov = true;
      auto frame = c->frames.nearest(q.header().sample_time_ns(), max_age_ns_);
      if (!frame) {
        std::lock_guard<std::mutex> l(c->m);
        stale += (stale.empty() ? "" : ", ") + c->id + (c->last_frame_error.empty() ? "" : " (" + c->last_frame_error + ")");
        continue;
      }
      std::optional<tracking::Attitude> att_f;
      core::Vec3 los_f = los;
      if (att_q && (att_f = attitude_at(frame->sample_time_ns))) los_f = core::rebase_brf(los, dcm(*att_q), dcm(*att_f));
      const auto uv = model->project_brf(los_f);
      if (!uv) continue;  // the own-ship turned the cue out of this camera by the frame's time
      Pending p{c, model, std::move(*frame), *uv, att_f};
      if (!c->thermal && dark_mean_ > 0) {
        const auto& dp = c->detector->params();
        const vision::Window w = vision::search_window(dp.window, p.uv, q.range_m(), model->width(), model->height());
        if (!w.empty() && cv::mean(p.frame.image(cv::Rect(w.x, w.y, w.width, w.height)))[0] < dark_mean_) {
          if (!dark_fallback) dark_fallback = std::move(p);
          continue;  // too dark for the visible camera: hand over to IR (thesis 3.3)
        }
      }
      chosen = std::move(p);
      break;
    }
    if (!chosen) chosen = std::move(dark_fallback);
    if (!chosen) {
      if (!any_fov) return answer(msg::EO_OUT_OF_FOV, "no camera's field of view holds the cue");
      return answer(msg::EO_NO_FRESH_FRAME, "no frame within max_frame_age_s: " + stale);
    }
    Camera& cam = *chosen->cam;
    t_selected = std::chrono::steady_clock::now();
    if (att_q && chosen->att) svc_.counters().add("eo.motion_compensated");
    out.camera_id(cam.id);
    out.frame_time_ns(chosen->frame.sample_time_ns);
    out.header().sample_time_ns(chosen->frame.sample_time_ns);
    out.technique(to_msg(cam.detector->technique()));
    const vision::Detection d = cam.detector->detect(chosen->frame.image, *chosen->model,
                                                     {chosen->uv, q.range_m(), target_alt_m_},
                                                     chosen->frame.saturated_fraction);
    t_detected = std::chrono::steady_clock::now();
    out.window_x(d.window.x);
    out.window_y(d.window.y);
    out.window_width(d.window.width);
    out.window_height(d.window.height);
    out.blob_pixels(static_cast<uint32_t>(d.blob_pixels));
    out.blob_extent_px(d.blob_extent_px);
    out.blob_count(static_cast<uint32_t>(d.blob_count));
    out.threshold(d.threshold);
    msg::EoStatus status = to_msg(d.status);
    std::string reason = d.status == vision::DetectionStatus::Detected ? "" : std::string(vision::to_string(d.status)) + ": " + d.reason;
    if (d.status == vision::DetectionStatus::Detected) {
      // The horizon as the frame saw it: the frame-time attitude when known, else the cue's.
      const vision::HorizonGeometry hg{chosen->att ? chosen->att->pitch_rad : q.ownship_pitch_rad(),
                                       chosen->att ? chosen->att->roll_rad : q.ownship_roll_rad(),
                                       q.ownship_alt_m() - ground_elevation_m_};
      if (const auto off = vision::on_horizon(*chosen->model, hg, d.centroid_px, horizon_band_px_)) {
        char why[64];
        std::snprintf(why, sizeof why, "on the horizon: centroid %.1f px from it", *off);
        status = msg::EO_HORIZON_CLUTTER;
        reason = why;
      } else {
        out.azimuth_rad(d.azimuth_rad);
        out.elevation_rad(d.elevation_rad);
        out.covariance_rad2({d.covariance_rad2(0, 0), d.covariance_rad2(0, 1), d.covariance_rad2(1, 0), d.covariance_rad2(1, 1)});
      }
    }
    if (d.status != vision::DetectionStatus::SunGlare && d.status != vision::DetectionStatus::BadInput &&
        d.status != vision::DetectionStatus::OutOfImage) {
      out.centroid_u_px(d.centroid_px.x());
      out.centroid_v_px(d.centroid_px.y());
    }
    answer(status, reason);
    if (windows_ && !d.window.empty()) publish_window(q, cam, chosen->frame, d);
  }

  void publish_window(const msg::EoRequest& q, const Camera& cam, const vision::Frame& f, const vision::Detection& d) {
    cv::Mat crop = f.image(cv::Rect(d.window.x, d.window.y, d.window.width, d.window.height));
    cv::Mat c8;
    if (crop.depth() == CV_16U) crop.convertTo(c8, CV_8U, cam.detector->params().intensity_scale_16bit);
    else c8 = crop;
    double scale = 1.0;
    if (c8.total() > 65536) {  // near-range windows: shrink to the message's 64 KiB
      scale = std::sqrt(65536.0 / c8.total()) * 0.999;
      cv::resize(c8, c8, cv::Size(), scale, scale, cv::INTER_AREA);
    }
    if (!c8.isContinuous()) c8 = c8.clone();
    msg::EoWindow w;
    w.header().sample_time_ns(f.sample_time_ns);
    w.request_id(q.request_id());
    w.track_id(q.track_id());
    w.camera_id(cam.id);
    w.status(to_msg(d.status));
    w.window_x(d.window.x);
    w.window_y(d.window.y);
    w.width(static_cast<uint16_t>(c8.cols));
    w.height(static_cast<uint16_t>(c8.rows));
    w.centroid_u_px(d.status == vision::DetectionStatus::Detected ? (d.centroid_px.x() - d.window.x) * scale : core::kNaN);
    w.centroid_v_px(d.status == vision::DetectionStatus::Detected ? (d.centroid_px.y() - d.window.y) * scale : core::kNaN);
    w.pixels().assign(c8.data, c8.data + c8.total());
    windows_->publish(w);
  }

  runtime::Service& svc_;
  int64_t max_age_ns_ = 0;
  bool publish_windows_ = true;
  double dark_mean_ = 25;
  double target_alt_m_ = 1000;
  double ground_elevation_m_ = 0;  // flat ground for the horizon filter [m WGS84]
  double horizon_band_px_ = 3;     // detections this close to the true horizon are clutter; 0 = off
  bool motion_compensation_ = true;
  std::mutex attitude_m_;
  tracking::NavHistory attitudes_{5.0, 0.1};
  std::shared_ptr<void> nav_reader_;
  std::vector<std::unique_ptr<Camera>> cameras_;
  std::shared_ptr<runtime::Writer<msg::EoMeasurement>> measurements_;
  std::shared_ptr<runtime::Writer<msg::EoWindow>> windows_;
  std::shared_ptr<runtime::Reader<msg::EoRequest>> requests_;
};

}  // namespace

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "eo_detection", [](runtime::Service& svc) {
    EoDetection node(svc);
    svc.set_state(runtime::State::Running);
    svc.log().info("eo_detection running");
    svc.wait();
  });
}
