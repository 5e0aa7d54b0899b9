// Evaluation metrics of a run (thesis tables 5.2, 6.1, 6.2; figures 5.9, 5.10, 6.10, 6.11) from
// decoded samples, in plain types (no DDS). Times are sample times in seconds on the run's
// time base (scenario time in simulation). Angles in radians, BRF; positions in metres, NED.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dsaa/core/frames.hpp"

namespace dsaa::evaluation {

struct Kinematics {
  core::Vec3 position_ned_m = core::Vec3::Zero();
  core::Vec3 velocity_ned_mps = core::Vec3::Zero();
  double heading_rad = 0, pitch_rad = 0, roll_rad = 0;
};

/// One truth sample: own-ship and intruders (by id).
struct TruthFrame {
  double t_s = 0;
  Kinematics ownship;
  std::map<uint32_t, Kinematics> intruders;
};

/// Truth line of sight of one intruder from the own-ship, in BRF.
struct Los {
  double range_m = 0, azimuth_rad = 0, elevation_rad = 0;
  core::Vec3 rel_position_ned_m = core::Vec3::Zero();  // intruder - own-ship
  core::Vec3 rel_velocity_ned_mps = core::Vec3::Zero();
};

/// Truth over a run, with interpolation between samples.
class TruthTrack {
 public:
  /// Frames in any order (sorted here); frames with non-finite values are skipped.
  explicit TruthTrack(std::vector<TruthFrame> frames);
  bool empty() const { return frames_.empty(); }
  double t_begin() const;
  double t_end() const;
  /// Intruder ids seen.
  std::vector<uint32_t> intruder_ids() const;
  /// Truth LOS of `id` at `t_s` (linear interpolation of positions, velocities and attitude
  /// between the bracketing samples); nullopt outside the span or when the intruder is absent.
  std::optional<Los> los(uint32_t id, double t_s) const;
  /// The intruder whose truth LOS at t_s is angularly nearest to (az, el), with that distance.
  std::optional<std::pair<uint32_t, double>> nearest_intruder(double t_s, double azimuth_rad, double elevation_rad) const;
  const std::vector<TruthFrame>& frames() const { return frames_; }

 private:
  std::vector<TruthFrame> frames_;
};

/// Angle between two lines of sight given by azimuth/elevation [rad].
double angular_distance(double az1, double el1, double az2, double el2);

/// Mean and sample standard deviation; n == 0 means no data.
struct ErrorStats {
  size_t n = 0;
  double mean = 0, std = 0, rms = 0, max_abs = 0;
};
ErrorStats error_stats(const std::vector<double>& errors);

/// An angle measurement paired with truth.
struct AngleSample {
  double t_s = 0;
  double azimuth_rad = 0, elevation_rad = 0;
  double truth_azimuth_rad = 0, truth_elevation_rad = 0;
  double truth_range_m = 0;
  double range_m = std::numeric_limits<double>::quiet_NaN();  // measured range, when the sensor has one
};
struct AngleErrors {
  ErrorStats azimuth, elevation;  // measured - truth, wrapped to [-pi, pi]
};
AngleErrors angle_errors(const std::vector<AngleSample>& s);

// ------------------------------------------------------------------------------------ EO

enum class EoOutcome { Correct, Missed, FalseAlarm, NotScored, Unanswered };
const char* to_string(EoOutcome o);

struct EoRequestSample {
  uint64_t request_id = 0;
  uint32_t track_id = 0;
  double t_s = 0;                 // the time the cue refers to
  double publish_time_s = 0;      // writer wall clock [s]
  double azimuth_rad = 0, elevation_rad = 0;  // cue
};
struct EoAnswerSample {
  uint64_t request_id = 0;
  double t_s = 0;                 // frame time
  double publish_time_s = 0;      // eo_detection wall clock [s]
  double receive_time_s = 0;      // recorder wall clock [s]
  bool detected = false;
  bool scoreable = true;          // false for OUT_OF_FOV / BAD_REQUEST (no camera could see it)
  double azimuth_rad = 0, elevation_rad = 0;
  std::string status;
};

struct EoScoreOptions {
  /// A DETECTED answer is correct when within this angle of the truth LOS of the intruder it was
  /// cued for (docs/evaluation.md: 0.5 deg).
  double tolerance_rad = 0.5 * 3.14159265358979323846 / 180.0;
  /// The cued intruder is the one nearest the cue; a cue farther than this from every intruder
  /// cued nothing real (a clutter track): a detection then is a false alarm, silence is correct.
  double cue_gate_rad = 10.0 * 3.14159265358979323846 / 180.0;
};

struct EoScoredAnswer {
  EoRequestSample request;
  std::optional<EoAnswerSample> answer;
  EoOutcome outcome = EoOutcome::Unanswered;
  std::optional<uint32_t> intruder;
  std::optional<Los> truth;           // of the cued intruder at the answer (or cue) time
  double error_rad = 0;               // angular distance of a detection to that truth [NaN: none]
};

struct EoScore {
  std::vector<EoScoredAnswer> answers;
  size_t correct = 0, missed = 0, false_alarms = 0, not_scored = 0, unanswered = 0;
  double correct_pct() const;
  double missed_pct() const;
  double false_alarm_pct() const;
  std::optional<double> first_detection_range_m;  // truth range at the first correct detection
  std::optional<double> first_detection_time_s;
  std::vector<AngleSample> correct_angles;        // for the error statistics
};
EoScore score_eo(const std::vector<EoRequestSample>& requests, const std::vector<EoAnswerSample>& answers,
                 const TruthTrack& truth, const EoScoreOptions& opts = {});

// ------------------------------------------------------------------------------ latency

struct LatencyStats {
  size_t n = 0;
  double p50 = 0, p90 = 0, p99 = 0, max = 0, mean = 0;  // [s]
};
LatencyStats latency_stats(const std::vector<double>& latencies_s);

struct Histogram {
  double bin_width = 0, lo = 0;
  std::vector<size_t> counts;
};
/// Equal bins of `bin_width` from `lo`; values above the last bin go into the last one.
Histogram histogram(const std::vector<double>& v, double lo, double bin_width, size_t bins);

// ------------------------------------------------------------------------------ served frames

/// One frame a simulated camera device served (dsaa/sim/camera/<id>/truth): the device's frame
/// id and the renderer's frame index of the image it carried.
struct ServedFrame {
  uint64_t frame_id = 0;
  uint64_t render_index = 0;
};
struct ServedFrameStats {
  size_t frames = 0;    // frames served
  size_t repeated = 0;  // frames carrying the same render as the frame before (a stale image)
  size_t skipped = 0;   // device frame ids missing between consecutive served frames
};
/// Frames in the order served.
ServedFrameStats served_frame_stats(const std::vector<ServedFrame>& frames);

// ------------------------------------------------------------------------------ radar

struct RadarPlotSample {
  double t_s = 0;
  double range_m = 0, azimuth_rad = 0, elevation_rad = 0;
};
struct RadarAssociation {
  std::vector<AngleSample> useful;  // plots within the gate of an intruder
  size_t clutter = 0;               // the others
};
/// A plot is useful when its range is within `range_gate_m` and its direction within
/// `angle_gate_rad` of some intruder's truth.
RadarAssociation associate_radar(const std::vector<RadarPlotSample>& plots, const TruthTrack& truth,
                                 double range_gate_m, double angle_gate_rad);

// ------------------------------------------------------------------------------ tracks

struct TrackSample {
  double t_s = 0;
  uint32_t track_id = 0;
  bool firm = false;
  double azimuth_rad = 0, elevation_rad = 0, range_m = 0;
  double state_ned[6] = {0, 0, 0, 0, 0, 0};   // relative pN pE pD vN vE vD
  double covariance_ned[36] = {0};            // row-major 6x6 of that state
  double last_eo_s = std::numeric_limits<double>::quiet_NaN();  // sample time of the last EO update, NaN: none
};
struct TrackAccuracy {
  std::vector<AngleSample> angles;      // firm tracks vs their intruder
  std::vector<AngleSample> eo_aided_angles;  // the subset with an EO update within eo_aided_window_s
  ErrorStats position_error_m;          // |p - p_true|
  ErrorStats velocity_error_mps;        // |v - v_true|
  ErrorStats nees;                      // 6-dof NEES of (p, v)
  double nees_lo = 0, nees_hi = 0;      // 95 % band of the mean NEES for this many samples
  ErrorStats eo_aided_nees;             // the same on the EO-aided samples only
  size_t unassociated = 0;              // firm track samples with no intruder within the gate
};
/// core::nees of a 6-state error against a row-major 6x6 covariance (the samples' layout); NaN
/// if the covariance is not positive definite.
double nees6(const double err[6], const double cov[36]);
/// eo_aided_window_s: a firm sample counts as EO-aided when its track had an EO update at most
/// this long before it (the fused accuracy once the cameras contribute).
TrackAccuracy track_accuracy(const std::vector<TrackSample>& tracks, const TruthTrack& truth, double gate_m,
                             double eo_aided_window_s = 1.0);
/// The EO-aided firm samples of `fused` (an EO update at most eo_aided_window_s before) paired
/// with a firm sample of `radar_only` (the same radar plots tracked without the cameras) following
/// the same intruder at the same time (within 1 ms); where several radar-only tracks follow it, the
/// one closest to the truth (the comparison favours the radar-only track). Errors of the relative
/// position and velocity against the truth, both trackers on the same instants.
struct PairedAccuracy {
  std::size_t pairs = 0;
  ErrorStats fused_position_m, fused_velocity_mps;            // |p - p_true|, |v - v_true|, EO-aided
  ErrorStats radar_only_position_m, radar_only_velocity_mps;  // the radar-only track at those times
};
PairedAccuracy eo_aided_against_radar_only(const std::vector<TrackSample>& fused,
                                           const std::vector<TrackSample>& radar_only, const TruthTrack& truth,
                                           double gate_m, double eo_aided_window_s = 1.0);

/// Gaps in the periodic topics of a recording (issue 14: 56 s without tracks after a fusion
/// crash went unflagged). `times_s` holds each topic's reception times (any order); `end_s` is
/// the end of the recording. A topic is periodic when it has at least min_samples samples and a
/// median interval of at most max_period_s; a gap is an interval (between samples, or from its
/// last sample to end_s) longer than max(factor x its median interval, min_gap_s).
struct TopicGap {
  std::string topic;
  double from_s = 0, to_s = 0;  // the silent interval
  double median_period_s = 0;
  bool until_end = false;       // the topic never came back before the end
};
std::vector<TopicGap> topic_gaps(const std::map<std::string, std::vector<double>>& times_s, double end_s,
                                 double factor = 5, double min_gap_s = 2, double max_period_s = 1.5,
                                 std::size_t min_samples = 10);

/// The intruder a track follows (nearest relative position over its samples); nullopt if none
/// within `gate_m`.
std::map<uint32_t, uint32_t> track_to_intruder(const std::vector<TrackSample>& tracks, const TruthTrack& truth, double gate_m);

// ------------------------------------------------------------------------- threats / CPA

struct ThreatSample {
  double t_s = 0;
  uint32_t track_id = 0;
  int alert_level = 0;
  double tcpa_s = 0, dcpa_m = 0;   // predicted horizontal CPA
};
struct Cpa {
  double t_s = 0;          // time of horizontal CPA
  double hmd_m = 0;        // horizontal miss distance
  double vsep_m = 0;       // vertical separation at that time
  double min_3d_m = 0;     // minimum 3-D separation over the run
};
/// True CPA of an intruder over the truth span (horizontal, by sampling the truth frames).
std::optional<Cpa> true_cpa(const TruthTrack& truth, uint32_t intruder);
struct CpaError {
  size_t n = 0;
  ErrorStats dcpa_error_m;   // predicted dcpa - true hmd (samples before the true CPA)
  ErrorStats tcpa_error_s;   // (t + tcpa) - true CPA time
};
CpaError cpa_error(const std::vector<ThreatSample>& threats, const TruthTrack& truth,
                   const std::map<uint32_t, uint32_t>& track_intruder);

struct AlertStep {
  double t_s = 0;
  int level = 0;
};
/// Changes of the maximum alert level over time (first sample always included).
std::vector<AlertStep> alert_timeline(const std::vector<std::pair<double, int>>& max_level_samples);

}  // namespace dsaa::evaluation
