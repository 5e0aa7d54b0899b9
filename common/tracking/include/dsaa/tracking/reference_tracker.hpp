// The textbook tracker the DSAA radar-only track is measured against (docs/fusion.md,
// "Against a textbook tracker"): what a new user builds from Stone Soup's standard parts on the
// same radar plots. Each role is the Stone Soup component named:
//
//   transition    ConstantVelocity on each NED axis of the intruder's absolute state
//                 x = [p_ned(3), v_ned(3)], Q = q [dt^3/3, dt^2/2; dt^2/2, dt], q = 1 m^2/s^3
//   measurement   CartesianToElevationBearingRange with the own-ship position (navigation) as
//                 translation offset and its attitude as rotation offset: (range, az, el) in
//                 BRF, R = diag of the plot's sigmas (no attitude term)
//   predictor /   ExtendedKalmanPredictor, ExtendedKalmanUpdater (P - K S K^T); a detection is
//   updater       compared with the prediction to its own sample time
//   hypothesiser  DistanceHypothesiser, Mahalanobis distance, missed_distance sqrt(chi2(0.99, 3))
//   associator    GNNWith2DAssignment: minimum total distance, a track left without a plot
//                 costing missed_distance (so a pair beyond it is never chosen)
//   initiator     MultiMeasurementInitiator(min_points 3) over SimpleMeasurementInitiator: a plot
//                 no track took starts a holding track (position from the plot, P = J R J^T;
//                 velocity prior 0 with init_velocity_sigma_mps); the holding tracks are
//                 associated with the plots left over, and one with 3 updates (its first plot
//                 counts) becomes a track
//   deleter       UpdateTimeStepsDeleter(4): a track (holding or confirmed) without an update in
//                 its last 4 scans is deleted
//
// A scan without a plot for a track appends the prediction to the scan time (Stone Soup's
// missed-detection hypothesis). Reports give the relative state (intruder minus own-ship, both
// from navigation) in the layout of the DSAA Tracker, with a zero acceleration block, so the
// same evaluation scores both. Radar only: EO answers are refused and no cue is made.
#pragma once

#include "dsaa/tracking/nav_history.hpp"
#include "dsaa/tracking/tracker.hpp"

#include <vector>

namespace dsaa::tracking {

struct ReferenceTrackerConfig {
  double process_noise_m2ps3 = 1.0;      // ConstantVelocity noise diffusion coefficient q
  double gate_probability = 0.99;        // missed_distance = sqrt(chi2_quantile(p, 3))
  int min_points = 3;                    // MultiMeasurementInitiator min_points
  int max_missed_scans = 4;              // UpdateTimeStepsDeleter time_steps_since_update
  double init_velocity_sigma_mps = 50.0; // SimpleMeasurementInitiator prior on each velocity axis (as DSAA's deploy prior)
  double nav_history_s = 10.0;
  double nav_max_extrapolation_s = 0.25;
  double min_range_m = 1.0, max_range_m = 20000.0;  // plot validation

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

class ReferenceTracker final : public MultiTargetTracker {
 public:
  explicit ReferenceTracker(const ReferenceTrackerConfig& cfg = {});

  /// Needs the own-ship position and velocity (NavSample::position_ned_m, velocity_ned_mps).
  Status add_nav(const NavSample& s) override;
  ScanResult process_scan(const RadarScanInput& scan) override;
  /// Refused: the reference tracker is radar only.
  Status process_eo(const EoAnswerInput& eo) override;
  std::vector<TrackReport> report(int64_t t_ns) override;
  /// None: radar only.
  std::vector<EoCue> eo_cues(int64_t) override { return {}; }
  const TrackerCounters& counters() const override { return counters_; }
  const ReferenceTrackerConfig& config() const { return cfg_; }
  std::size_t track_count() const { return tracks_.size() + holding_.size(); }

  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;

 private:
  struct Track {
    uint32_t id = 0;
    Vec6 x = Vec6::Zero();  // absolute NED position and velocity
    Mat6 P = Mat6::Identity();
    int64_t t_ns = 0;
    int misses = 0;         // consecutive scans without an update
    uint32_t updates = 0;   // plots fused (the initiating one included)
    int64_t created_ns = 0, last_radar_ns = 0;
  };
  /// A plot ready to be compared with tracks: the detection, the attitude and own-ship
  /// position at its time.
  struct Plot {
    Detection d;
    AttitudeFrame frame;
    Vec3 own_p;
  };
  struct Hypothesis {
    bool valid = false;
    Vec6 x;
    Mat6 P;            // prediction to the plot time
    MeasVec nu;
    MeasMat S;
    MeasJac3 hp;       // d h / d p
    double d2 = 0;
  };

  void predict(Track& t, int64_t t_ns) const;
  Hypothesis hypothesise(const Track& t, const Plot& p) const;
  /// GNN of `tracks` against the plots not yet used; fuses the associations, predicts the
  /// misses to the scan time and marks used plots. Returns the number associated.
  std::size_t associate_and_update(std::vector<Track>& tracks, const std::vector<Plot>& plots,
                                   std::vector<char>& used, int64_t scan_ns);
  TrackReport make_report(const Track& t, int64_t t_ns, TrackStatus status) const;

  ReferenceTrackerConfig cfg_;
  NavHistory nav_;
  double missed_distance_;
  std::vector<Track> tracks_;   // confirmed
  std::vector<Track> holding_;  // MultiMeasurementInitiator's holding tracks
  std::vector<TrackReport> deleted_;
  uint32_t next_id_ = 1;
  int64_t last_scan_ns_ = 0;
  TrackerCounters counters_;
};

}  // namespace dsaa::tracking
