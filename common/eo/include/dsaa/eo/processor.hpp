// The EO answer to a radar cue (thesis 3.3, 6.1-6.2; issue 13), one DDS-free class that both
// runners call: the eo_detection service (frames from its frame store) and dsaa-batch (frames
// rendered for the search region only). Given a request it
//   1. checks the request,
//   2. picks the camera: the first (configured order) whose field of view holds the cue and that
//      has a frame within max_frame_age_s; a visible window darker than dark_window_mean hands
//      over to the next camera (thermal IR, thesis 3.3) and is kept as the fallback,
//   3. rotates the cue from the request's BRF into the frame's (own-ship attitude at both times:
//      motion compensation),
//   4. sizes the search region from the cue's uncertainty (vision::search_region), or uses the
//      thesis window,
//   5. for the small-target stage, gathers the older frames of the integration window, each
//      shifted by where the cued line of sight lies in it (own-ship rotation; the line of
//      sight's own rate once two EO fixes of the track exist),
//   6. runs the detector (vision::Detector) with the cue's pixel covariance,
//   7. has the detector drop the horizon's fragments (a segment close to the true horizon AND
//      long along it; a compact one there is an aircraft): vision::horizon_fragment,
//   8. returns the answer with the angles in the request's frame convention (BRF at the frame's
//      time) and their covariance.
#pragma once

#include <atomic>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include "dsaa/config/config.hpp"
#include "dsaa/tracking/nav_history.hpp"
#include "dsaa/tracking/tracker.hpp"
#include "dsaa/vision/camera_model.hpp"
#include "dsaa/vision/detector.hpp"
#include "dsaa/vision/frame_store.hpp"

namespace dsaa::eo {

/// The answer's status, one for one with msg::EoStatus (idl/Eo.idl).
enum class Status { Detected, NoDetection, OutOfFov, SunGlare, HorizonClutter, NoFreshFrame, BadRequest };
const char* to_string(Status s);

enum class Modality { Panchromatic, Color, ThermalIr };

struct CameraConfig {
  std::string id;
  Modality modality = Modality::Panchromatic;
  bool thermal() const { return modality == Modality::ThermalIr; }
  vision::CameraModel model = vision::CameraModel::panchromatic_default();  // until the camera's info arrives
  vision::DetectorParams detector;
  std::string image_topic, info_topic;  // the service's topics (defaults dsaa/camera/<id>/image, /info)
};

struct EoConfig {
  int64_t max_frame_age_ns = 250'000'000;  // [ns] frames farther from the request time are not used
  std::size_t frame_history = 4;           // frames kept per camera (the service's store)
  bool publish_windows = true;             // the service's window crops
  double dark_window_mean = 25;            // [-] 8-bit mean of a visible window handing over to IR
  double target_altitude_m = 1000;         // [m] intruder altitude for the haze attenuation
  bool motion_compensation = true;         // rotate the cue into the frame's BRF
  double cue_floor_sigma_rad = 0;          // [rad] added in quadrature to the cue's angle sigmas
                                           //       (AHRS, alignment and time-tag errors)
  // The line of sight's own rate for the multi-frame shifts: the least-squares slope of the
  // track's recent cues (in NED), from the cues at most rate_max_cue_sigma_rad uncertain (an
  // EO-aided track's cues are smooth; a radar-only track's jump by degrees at each scan: rate 0,
  // the collision course's constant bearing).
  double rate_memory_s = 2.0;              // [s] cues this recent
  double rate_max_cue_sigma_rad = 0.00873; // [rad] 0.5 deg
  double rate_min_span_s = 0.6;            // [s] the cues used must span this long
  vision::HorizonParams horizon;           // the horizon test (vision/horizon.hpp)
  std::vector<CameraConfig> cameras;       // in order of preference
};

/// The eo_detection config file's sections `eo_detection`, `cameras`, `detector`,
/// `detector_thermal` (deploy/config/eo_detection.yaml; keys in docs/eo_detection.md). Every key
/// is validated; throws config::ConfigError naming file and key.
EoConfig load_eo_config(const config::Config& root);

/// One EoRequest in plain types.
struct Request {
  uint64_t request_id = 0;
  uint32_t track_id = 0;
  int64_t t_ns = 0;                      // [ns] the time the cue refers to
  double range_m = 0, azimuth_rad = 0, elevation_rad = 0;              // BRF at t_ns
  double range_sigma_m = 0, azimuth_sigma_rad = 0, elevation_sigma_rad = 0;
  std::string camera_hint;               // "" lets the processor choose
  double ownship_alt_m = std::numeric_limits<double>::quiet_NaN();     // the request's geometry
  double ownship_pitch_rad = std::numeric_limits<double>::quiet_NaN();
  double ownship_roll_rad = std::numeric_limits<double>::quiet_NaN();
};

/// The request for a tracker's cue, with the own-ship geometry of the navigation solution the
/// cue was computed with (WGS84 altitude, pitch, roll): what the fusion service publishes.
Request request_from_cue(const tracking::EoCue& cue, double ownship_alt_m, double ownship_pitch_rad,
                         double ownship_roll_rad);

/// "" when the request is usable, else what is wrong with it.
std::string check_request(const Request& q);

struct Answer {
  Status status = Status::BadRequest;
  std::string reason;                    // "" when detected
  int camera = -1;                       // index into EoConfig::cameras, -1: none
  std::string camera_id;
  vision::Technique technique = vision::Technique::EdgeLabeling;
  bool small_target = false;             // the small-target stage answered
  int64_t frame_time_ns = 0;             // [ns] the reference frame's time, 0: none
  double azimuth_rad = std::numeric_limits<double>::quiet_NaN();    // BRF at frame_time_ns
  double elevation_rad = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix2d covariance_rad2 = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  vision::Detection detection;           // the detector's result (window = the search region)
  Eigen::Vector2d cue_px = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());  // cue in the frame
  Eigen::Matrix2d cue_cov_px = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool motion_compensated = false;       // the attitude was known at both times
  bool ground_unknown = false;           // no ground height yet: the horizon placed over sea level
  vision::Frame frame;                   // the reference frame (its pixels cover the region)
};

/// Where the processor's frames come from: the service's frame store, the batch's renderer.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Sample times of the frames camera `i` can give with |t - t_ns| <= max_age_ns, any order.
  virtual std::vector<int64_t> frame_times(std::size_t i, int64_t t_ns, int64_t max_age_ns) = 0;
  /// Camera i's frame at `sample_time_ns` (one of frame_times); its pixels must cover `roi`
  /// (full-frame coordinates, clipped to the image) and may be only that part (Frame::origin).
  virtual std::optional<vision::Frame> frame(std::size_t i, int64_t sample_time_ns, const cv::Rect& roi) = 0;
  /// Why camera i has no usable frame ("" when nothing is known): for the answer's reason.
  virtual std::string no_frame_reason(std::size_t /*i*/) const { return {}; }
};

/// The service's source: one frame store per camera, with the last reason a frame was refused.
class StoreFrameSource : public FrameSource {
 public:
  explicit StoreFrameSource(std::size_t cameras, std::size_t history);
  void push(std::size_t i, vision::Frame f);
  void set_error(std::size_t i, const std::string& why);  // "" clears
  std::string error(std::size_t i) const;
  std::vector<int64_t> frame_times(std::size_t i, int64_t t_ns, int64_t max_age_ns) override;
  std::optional<vision::Frame> frame(std::size_t i, int64_t sample_time_ns, const cv::Rect& roi) override;
  std::string no_frame_reason(std::size_t i) const override { return error(i); }

 private:
  std::vector<std::unique_ptr<vision::FrameStore>> stores_;
  mutable std::mutex m_;
  std::vector<std::string> errors_;
};

class Processor {
 public:
  explicit Processor(EoConfig cfg);
  const EoConfig& config() const { return cfg_; }
  std::size_t camera_count() const { return cfg_.cameras.size(); }
  /// Index of the camera with this id, -1 if none.
  int camera_index(const std::string& id) const;

  /// Camera i's model (its info replaces the configured one). Thread-safe.
  void set_model(std::size_t i, std::shared_ptr<const vision::CameraModel> m);
  std::shared_ptr<const vision::CameraModel> model(std::size_t i) const;

  /// Own-ship attitude for motion compensation (navigation samples, any thread). False when
  /// refused (non-finite, older than the newest); a repeated time is ignored (true).
  bool add_attitude(int64_t t_ns, double heading_rad, double pitch_rad, double roll_rad);
  /// The ground under the own-ship (WGS84 height, the navigation state's ground_alt_m; any
  /// thread): it places the true horizon. NaN (unknown): the horizon is computed over sea level
  /// (each such answer counted). False when out of [-500, 9000] m (refused, the last kept).
  bool set_ground_alt_m(double ground_alt_m);

  /// The answer to one request (one thread at a time: the per-track memory is not locked).
  Answer answer(const Request& q, FrameSource& frames);

  /// Answers that used a multi-frame integration, requests answered, per-track memories held.
  struct Counters {
    uint64_t answered = 0, motion_compensated = 0, multi_frame = 0, horizon_fragments = 0;
    uint64_t ground_unknown = 0;  // answers whose horizon was placed over sea level (no ground height)
  };
  const Counters& counters() const { return counters_; }

 private:
  struct Pending;
  std::optional<tracking::Attitude> attitude_at(int64_t t_ns) const;
  void remember_cue(uint32_t track, int64_t t_ns, const core::Vec3& los_ned, double sigma_rad);
  std::optional<core::Vec3> los_rate_ned(uint32_t track, int64_t t_ns) const;

  EoConfig cfg_;
  std::vector<std::unique_ptr<vision::Detector>> detectors_;
  mutable std::mutex models_m_;
  std::vector<std::shared_ptr<const vision::CameraModel>> models_;
  mutable std::mutex attitude_m_;
  std::atomic<double> ground_alt_m_{std::numeric_limits<double>::quiet_NaN()};
  tracking::NavHistory attitudes_{5.0, 0.1};
  struct CueSample {
    int64_t t_ns;
    core::Vec3 los_ned;
    double sigma_rad;
  };
  std::map<uint32_t, std::vector<CueSample>> cues_;  // recent cues per track (LOS rate)
  Counters counters_;
};

}  // namespace dsaa::eo
