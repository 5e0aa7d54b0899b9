// eo_detection — radar-cued EO detection (thesis 6.1, issue 3), a thin DDS shell over
// eo::Processor (common/eo, the same answer dsaa-batch computes): camera images and infos into
// its frame store and camera models, navigation attitude into its motion compensation, each
// EoRequest answered exactly once on dsaa/eo/measurements, the search region's crop on
// dsaa/eo/windows. README.md in this folder.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa/eo/processor.hpp"
#include "dsaa/vision/detector.hpp"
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

// An answer slower than this is logged with where its time went, and counted (slow_answers).
constexpr double kSlowAnswerMs = 10.0;

msg::EoStatus to_msg(eo::Status s) {
  using S = eo::Status;
  switch (s) {
    case S::Detected: return msg::EO_DETECTED;
    case S::NoDetection: return msg::EO_NO_DETECTION;
    case S::OutOfFov: return msg::EO_OUT_OF_FOV;
    case S::SunGlare: return msg::EO_SUN_GLARE;
    case S::HorizonClutter: return msg::EO_HORIZON_CLUTTER;
    case S::NoFreshFrame: return msg::EO_NO_FRESH_FRAME;
    case S::BadRequest: return msg::EO_BAD_REQUEST;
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

eo::Request from_msg(const msg::EoRequest& q) {
  eo::Request r;
  r.request_id = q.request_id();
  r.track_id = q.track_id();
  r.t_ns = q.header().sample_time_ns();
  r.range_m = q.range_m();
  r.azimuth_rad = q.azimuth_rad();
  r.elevation_rad = q.elevation_rad();
  r.range_sigma_m = q.range_sigma_m();
  r.azimuth_sigma_rad = q.azimuth_sigma_rad();
  r.elevation_sigma_rad = q.elevation_sigma_rad();
  r.camera_hint = q.camera_hint().to_string();
  r.ownship_alt_m = q.ownship_alt_m();
  r.ownship_pitch_rad = q.ownship_pitch_rad();
  r.ownship_roll_rad = q.ownship_roll_rad();
  return r;
}

class EoDetection {
 public:
  explicit EoDetection(runtime::Service& svc)
      : svc_(svc), proc_(load(svc)), frames_(proc_.camera_count(), proc_.config().frame_history) {
    for (std::size_t i = 0; i < proc_.camera_count(); ++i) {
      const eo::CameraConfig& cam = proc_.config().cameras[i];
      if (cam.thermal()) {
        readers_.push_back(svc.reader<msg::ImageThermalPubSubType>(
            cam.image_topic, "image", [this, i](const msg::ImageThermal& m, const runtime::SampleMeta&) { on_image(i, m); }));
      } else {
        readers_.push_back(svc.reader<msg::ImageVisiblePubSubType>(
            cam.image_topic, "image", [this, i](const msg::ImageVisible& m, const runtime::SampleMeta&) { on_image(i, m); }));
      }
      readers_.push_back(svc.reader<msg::CameraInfoPubSubType>(
          cam.info_topic, "latched", [this, i](const msg::CameraInfo& m, const runtime::SampleMeta&) { on_info(i, m); }));
    }
    measurements_ = svc.writer<msg::EoMeasurementPubSubType>(svc.topic("measurements", "dsaa/eo/measurements"), "event_reliable");
    if (proc_.config().publish_windows) windows_ = svc.writer<msg::EoWindowPubSubType>(svc.topic("windows", "dsaa/eo/windows"), "image");
    // Navigation: the attitude for motion compensation and the ground under the own-ship for
    // the horizon test.
    readers_.push_back(svc.reader<msg::NavStatePubSubType>(
        svc.topic("nav", "dsaa/nav/state"), "sensor_fast", [this](const msg::NavState& n, const runtime::SampleMeta&) {
          if (!n.valid()) return;
          if (!proc_.add_attitude(n.header().sample_time_ns(), n.heading_rad(), n.pitch_rad(), n.roll_rad()))
            svc_.counters().add("err.nav");
          if (!proc_.set_ground_alt_m(n.ground_alt_m())) svc_.counters().add("err.nav_ground");
        }));
    // The answers run on the service's own answer thread (the process's scheduling: SCHED_FIFO in
    // the main topology), warmed before the service is RUNNING; the listener only queues.
    std::promise<void> warmed;
    std::future<void> warm_done = warmed.get_future();
    answer_thread_ = std::thread([this, warmed = std::move(warmed)]() mutable {
      warm_up();
      warmed.set_value();
      answer_loop();
    });
    warm_done.wait();
    requests_ = svc.reader<msg::EoRequestPubSubType>(
        svc.topic("requests", "dsaa/eo/requests"), "event_reliable",
        [this](const msg::EoRequest& q, const runtime::SampleMeta& meta) {
          {
            std::lock_guard<std::mutex> l(queue_m_);
            queue_.emplace_back(q, meta);
          }
          queue_cv_.notify_one();
        });
  }

  ~EoDetection() {
    requests_.reset();  // no callback queues any more
    {
      std::lock_guard<std::mutex> l(queue_m_);
      stop_ = true;
    }
    queue_cv_.notify_one();
    answer_thread_.join();
  }

 private:
  void answer_loop() {
    for (;;) {
      std::unique_lock<std::mutex> l(queue_m_);
      queue_cv_.wait(l, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      const auto [q, meta] = std::move(queue_.front());
      queue_.pop_front();
      l.unlock();
      on_request(q, meta);
    }
  }

  // One acquisition cue per camera (a radar-only 2 deg sigma at 1.5 km: the small-target stage,
  // the rate bank and the single-frame look over the largest region) on synthetic sky frames,
  // answered by a throwaway processor of the same config on the answer thread: the first real
  // answers took 5-10 ms (the thread's working buffers allocated and faulted in, code paged in,
  // OpenCV's first calls) against ~1 ms afterwards, which alone made the run's p99.
  void warm_up() {
    const auto t0 = std::chrono::steady_clock::now();
    const eo::EoConfig& cfg = proc_.config();
    eo::Processor warm(cfg);
    eo::StoreFrameSource frames(proc_.camera_count(), cfg.frame_history);
    constexpr int64_t kT0 = 1'000'000'000'000LL, kFrameNs = 100'000'000;
    const auto n = static_cast<int64_t>(cfg.frame_history);
    for (std::size_t i = 0; i < proc_.camera_count(); ++i) {
      const auto model = proc_.model(i);
      const bool thermal = cfg.cameras[i].thermal();
      for (int64_t k = 0; k < n; ++k) {
        vision::Frame f;
        f.image.create(model->height(), model->width(), thermal ? CV_16UC1 : CV_8UC1);
        cv::randn(f.image, thermal ? 8000.0 : 150.0, thermal ? 20.0 : 2.0);
        f.sample_time_ns = kT0 - (n - 1 - k) * kFrameNs;
        frames.push(i, std::move(f));
      }
    }
    for (std::size_t i = 0; i < proc_.camera_count(); ++i) {
      const auto model = proc_.model(i);
      const core::Rae rae = core::cartesian_to_rae(model->pixel_to_brf_ray({model->width() / 2.0, model->height() / 2.0}));
      eo::Request q;
      q.request_id = q.track_id = static_cast<uint32_t>(i + 1);
      q.t_ns = kT0;
      q.range_m = 1500;
      q.azimuth_rad = rae.azimuth_rad;
      q.elevation_rad = rae.elevation_rad;
      q.range_sigma_m = 20;
      q.azimuth_sigma_rad = q.elevation_sigma_rad = core::deg_to_rad(2.0);
      q.camera_hint = cfg.cameras[i].id;
      q.ownship_alt_m = 1000;
      q.ownship_pitch_rad = q.ownship_roll_rad = 0;
      (void)warm.answer(q, frames);
    }
    svc_.log().info("answer thread warmed up in {:.1f} ms ({} camera(s))",
                    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(),
                    proc_.camera_count());
  }

  static eo::EoConfig load(runtime::Service& svc) {
    const auto& c = svc.config();
    c.check_keys({"service", "log", "dds", "health", "topics", "eo_detection", "cameras", "detector", "detector_thermal"});
    return eo::load_eo_config(c);
  }

  template <typename Img>
  void on_image(std::size_t i, const Img& img) {
    const auto model = proc_.model(i);
    const bool thermal = proc_.config().cameras[i].thermal();
    vision::Frame f;
    if (auto why = to_frame(img, *model, thermal, proc_.config().cameras[i].detector, f)) {
      const std::string& id = proc_.config().cameras[i].id;
      svc_.counters().add("err.image." + id);
      if (frames_.error(i) != *why) svc_.log().warn("camera {}: rejected image: {}", id, *why);
      frames_.set_error(i, *why);
      return;
    }
    frames_.set_error(i, "");
    frames_.push(i, std::move(f));
  }

  void on_info(std::size_t i, const msg::CameraInfo& info) {
    const std::string& id = proc_.config().cameras[i].id;
    try {
      proc_.set_model(i, model_from_info(info));
      svc_.log().info("camera {}: model from camera info ({}x{}, fx {:.2f})", id, info.width(), info.height(), info.fx());
    } catch (const std::invalid_argument& e) {
      svc_.counters().add("err.info." + id);
      svc_.log().warn("camera {}: camera info rejected: {}", id, e.what());
    }
  }

  void on_request(const msg::EoRequest& q, const runtime::SampleMeta& meta) {
    const auto t0 = std::chrono::steady_clock::now();
    const eo::Answer a = proc_.answer(from_msg(q), frames_);
    const auto t_answered = std::chrono::steady_clock::now();
    const vision::Detection& d = a.detection;
    msg::EoMeasurement out;
    out.request_id(q.request_id());
    out.track_id(q.track_id());
    out.request_received_ns(meta.reception_timestamp_ns);
    out.header().sample_time_ns(a.frame_time_ns > 0 ? a.frame_time_ns : q.header().sample_time_ns());
    out.frame_time_ns(a.frame_time_ns);
    out.camera_id(a.camera_id);
    out.status(to_msg(a.status));
    out.technique(a.small_target ? msg::EO_TECH_SMALL_TARGET : to_msg(a.technique));
    out.reason(a.reason.substr(0, 95));
    out.azimuth_rad(a.azimuth_rad);
    out.elevation_rad(a.elevation_rad);
    const auto& P = a.covariance_rad2;
    out.covariance_rad2({P(0, 0), P(0, 1), P(1, 0), P(1, 1)});
    const bool has_window = a.camera >= 0 && !d.window.empty();
    out.window_x(has_window ? d.window.x : 0);
    out.window_y(has_window ? d.window.y : 0);
    out.window_width(has_window ? d.window.width : 0);
    out.window_height(has_window ? d.window.height : 0);
    out.blob_pixels(static_cast<uint32_t>(d.blob_pixels));
    out.blob_extent_px(d.blob_extent_px);
    out.blob_count(static_cast<uint32_t>(d.blob_count));
    out.threshold(d.threshold);
    const bool centroid = a.camera >= 0 && d.status != vision::DetectionStatus::SunGlare &&
                          d.status != vision::DetectionStatus::BadInput && d.status != vision::DetectionStatus::OutOfImage;
    out.centroid_u_px(centroid ? d.centroid_px.x() : core::kNaN);
    out.centroid_v_px(centroid ? d.centroid_px.y() : core::kNaN);
    out.processing_time_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(t_answered - t0).count());
    measurements_->publish(out);
    svc_.counters().add(std::string("status.") + std::to_string(static_cast<int>(to_msg(a.status))));
    if (a.motion_compensated) svc_.counters().add("eo.motion_compensated");
    if (a.ground_unknown) svc_.counters().add("eo.ground_unknown");
    if (a.small_target) svc_.counters().add("eo.small_target");
    if (d.frames_used > 1) svc_.counters().add("eo.multi_frame");
    const auto ms = [](auto x, auto y) { return std::chrono::duration<double, std::milli>(y - x).count(); };
    const auto t_published = std::chrono::steady_clock::now();
    if (ms(t0, t_published) > kSlowAnswerMs) {
      svc_.counters().add("slow_answers");
      svc_.log().warn("request {}: answered in {:.1f} ms (processing {:.1f}, publication {:.1f}; {} frames)", q.request_id(),
                      ms(t0, t_published), ms(t0, t_answered), ms(t_answered, t_published), d.frames_used);
    }
    if (windows_ && has_window && !a.frame.image.empty()) publish_window(q, a);
  }

  void publish_window(const msg::EoRequest& q, const eo::Answer& a) {
    const vision::Detection& d = a.detection;
    const cv::Rect r = cv::Rect(d.window.x, d.window.y, d.window.width, d.window.height) - a.frame.origin;
    if ((r & cv::Rect(0, 0, a.frame.image.cols, a.frame.image.rows)) != r) return;
    cv::Mat crop = a.frame.image(r);
    cv::Mat c8;
    if (crop.depth() == CV_16U) crop.convertTo(c8, CV_8U, proc_.config().cameras[a.camera].detector.intensity_scale_16bit);
    else c8 = crop;
    double scale = 1.0;
    if (c8.total() > 65536) {  // near-range windows: shrink to the message's 64 KiB
      scale = std::sqrt(65536.0 / c8.total()) * 0.999;
      cv::resize(c8, c8, cv::Size(), scale, scale, cv::INTER_AREA);
    }
    if (!c8.isContinuous()) c8 = c8.clone();
    msg::EoWindow w;
    w.header().sample_time_ns(a.frame.sample_time_ns);
    w.request_id(q.request_id());
    w.track_id(q.track_id());
    w.camera_id(a.camera_id);
    w.status(to_msg(a.status));
    w.window_x(d.window.x);
    w.window_y(d.window.y);
    w.width(static_cast<uint16_t>(c8.cols));
    w.height(static_cast<uint16_t>(c8.rows));
    const bool det = a.status == eo::Status::Detected;
    w.centroid_u_px(det ? (d.centroid_px.x() - d.window.x) * scale : core::kNaN);
    w.centroid_v_px(det ? (d.centroid_px.y() - d.window.y) * scale : core::kNaN);
    w.pixels().assign(c8.data, c8.data + c8.total());
    windows_->publish(w);
  }

  runtime::Service& svc_;
  eo::Processor proc_;
  eo::StoreFrameSource frames_;
  std::vector<std::shared_ptr<void>> readers_;
  std::shared_ptr<runtime::Writer<msg::EoMeasurement>> measurements_;
  std::shared_ptr<runtime::Writer<msg::EoWindow>> windows_;
  std::mutex queue_m_;
  std::condition_variable queue_cv_;
  std::deque<std::pair<msg::EoRequest, runtime::SampleMeta>> queue_;
  bool stop_ = false;
  std::thread answer_thread_;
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
