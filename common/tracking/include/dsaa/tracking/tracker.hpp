// The multi-sensor tracker of the real-time tracking computer (thesis 2.2.1, 3.3).
// One radar scan is one cycle: validate -> predict and gate -> associate (GNN) -> update, score,
// confirm -> delete -> initiate (Tracker::process_scan, one private step each).
// EO answers are fused one by one into the track that cued them, if they pass its gate; a
// track without EO lock first needs two consecutive answers that agree (EO acquisition).
// Confirmation needs M of N hits and a track score (log-likelihood ratio) above a threshold.
#pragma once

#include "dsaa/tracking/assignment.hpp"
#include "dsaa/tracking/ekf.hpp"
#include "dsaa/tracking/track_filter.hpp"
#include "dsaa/tracking/tracker_config.hpp"
#include "dsaa/tracking/validation.hpp"

#include <dsaa/core/stats.hpp>

#include <map>
#include <memory>
#include <vector>

namespace dsaa::tracking {

/// Track snapshot for output, predicted to the report time.
struct TrackReport {
  uint32_t id = 0;
  TrackStatus status = TrackStatus::Tentative;
  uint8_t sensors = 0;     // bits of Sensor that contributed
  GaussianState state;     // at the report time
  double range_m = 0, azimuth_rad = 0, elevation_rad = 0;  // BRF at the report time
  double range_rate_mps = 0;                                // positive opening
  double range_sigma_m = 0, azimuth_sigma_rad = 0, elevation_sigma_rad = 0;
  int64_t last_radar_ns = 0, last_eo_ns = 0, created_ns = 0;
  uint32_t radar_updates = 0, eo_updates = 0, consecutive_misses = 0;
  double score = 0;        // track score (log-likelihood ratio) [nats]
  bool eo_locked = false;  // EO answers are fused at once (see TrackerConfig::eo_acquisition)
  std::vector<double> mode_probability;  // IMM mode probabilities at the report time ({1}: one model)
};

/// Fills the report's BRF line of sight (range, azimuth, elevation, range rate) and its 1-sigma
/// from r.state (relative position and velocity, covariance) at the attitude f; the attitude's
/// own sigma (f.att.sigma_rad) adds its term to the angles' sigma.
void set_line_of_sight(TrackReport& r, const AttitudeFrame& f);

/// A cue for the EO system (one EoRequest).
struct EoCue {
  uint64_t request_id = 0;
  uint32_t track_id = 0;
  int64_t t_ns = 0;  // time the prediction refers to
  double range_m = 0, azimuth_rad = 0, elevation_rad = 0;
  double range_sigma_m = 0, azimuth_sigma_rad = 0, elevation_sigma_rad = 0;
};

/// Residual radar-to-AHRS angular bias estimated from radar-minus-EO residuals.
struct BiasEstimate {
  bool valid = false;           // enough samples
  std::size_t samples = 0;
  double azimuth_rad = 0, elevation_rad = 0;              // radar minus truth (EO-referenced)
  double azimuth_sigma_rad = 0, elevation_sigma_rad = 0;  // standard error of the mean
};

struct ScanResult {
  Status status;                     // the scan as a whole (e.g. older than the previous one)
  std::size_t plots_valid = 0, plots_rejected = 0, associated = 0, initiated = 0;
  std::size_t confirmed = 0, deleted = 0;
  std::size_t candidates = 0;  // track-plot pairs left by the range band and cone pre-gates
  std::size_t gated = 0;       // pairs inside the chi-square gate
};

struct TrackerCounters {
  uint64_t scans = 0, plots = 0, plots_associated = 0;
  uint64_t eo_received = 0, eo_fused = 0, eo_outside_gate = 0;
  uint64_t eo_held = 0;           // held for corroboration (track without EO lock)
  uint64_t eo_corroborated = 0;   // pairs of answers that agreed and were fused
  uint64_t eo_uncorroborated = 0; // held answers dropped: next answer disagreed, or none came in time
  uint64_t eo_lock_dropped = 0;   // locks dropped because radar plots fell outside the gate
  uint64_t confirm_deferred = 0;  // scans a tentative track had M of N but too low a score
  uint64_t confirm_implausible = 0;  // scans a tentative track had M of N but an implausible velocity
  uint64_t plots_released = 0;    // plots of tentative tracks deleted in that scan, re-used to initiate
  double clutter_density = 0;     // current estimate [plots / (m rad^2) per scan]
  uint64_t tracks_initiated = 0, tracks_confirmed = 0, tracks_deleted = 0;
  uint64_t time_jumps = 0;        // time base discontinuities: tracks and navigation dropped (add_nav)
  double last_time_jump_s = 0;    // the last one's size [s] (negative: back)
  std::map<std::string, uint64_t> rejected;  // reason class -> count
};

/// What a runner (the batch chain) needs of a multi-target tracker: the DSAA Tracker below, or
/// the textbook ReferenceTracker it is compared with (reference_tracker.hpp).
class MultiTargetTracker {
 public:
  virtual ~MultiTargetTracker() = default;
  virtual Status add_nav(const NavSample& s) = 0;
  virtual ScanResult process_scan(const RadarScanInput& scan) = 0;
  virtual Status process_eo(const EoAnswerInput& eo) = 0;
  virtual std::vector<TrackReport> report(int64_t t_ns) = 0;
  virtual std::vector<EoCue> eo_cues(int64_t t_ns) = 0;
  virtual const TrackerCounters& counters() const = 0;
};

class Tracker final : public MultiTargetTracker {
 public:
  explicit Tracker(const TrackerConfig& cfg);

  const TrackerConfig& config() const { return cfg_; }

  /// Own-ship navigation sample (50 Hz in flight). Must precede the measurements it serves.
  /// A sample more than time_jump_back_s older than the newest, or time_jump_forward_s newer,
  /// is a step of the time base: every track is reported deleted (once), the navigation
  /// history and the radar bias estimate are dropped, and the sample starts the new history;
  /// the status is ok with a reason starting "time base jumped" (counters().time_jumps).
  /// Without this a clock stepped back would have every later sample refused as old.
  Status add_nav(const NavSample& s) override;

  /// One radar scan: every plot of the scan (a scan without a plot for a track is a miss).
  ScanResult process_scan(const RadarScanInput& scan) override;

  /// One EO answer with a detection, for the track that cued it. Late answers are fused in
  /// time order (TrackFilter). Rejected with a reason when invalid, unknown or outside the gate.
  /// For a track without EO lock (TrackerConfig::eo_acquisition) an answer inside the gate is
  /// held until the next answer corroborates it: the status is then ok with a reason starting
  /// "eo: held"; counters() tell held, corroborated, fused and dropped answers apart.
  Status process_eo(const EoAnswerInput& eo) override;

  /// All live tracks (and, once, the ones deleted since the last call), predicted to t.
  std::vector<TrackReport> report(int64_t t_ns) override;

  /// EO cues due at t for firm (and coasting) tracks, at the configured rate per track.
  std::vector<EoCue> eo_cues(int64_t t_ns) override;

  BiasEstimate radar_bias() const;
  const TrackerCounters& counters() const override { return counters_; }
  std::size_t track_count() const { return tracks_.size(); }
  std::size_t firm_count() const;

 private:
  struct TrackData {
    uint32_t id;
    TrackStatus status = TrackStatus::Tentative;
    TrackFilter filter;
    std::deque<bool> window;  // hits of the last N scans
    int64_t created_ns = 0, last_radar_ns = 0, last_eo_ns = 0, last_cue_ns = 0;
    uint32_t radar_updates = 0, eo_updates = 0, consecutive_misses = 0;
    double score = 0;                 // log-likelihood ratio, target versus clutter
    bool held_valid = false;          // an EO answer held for corroboration
    Detection held{};
    bool eo_blocked = false;          // radar disagreed with the EO lock: EO refused until a radar hit
    uint32_t radar_outside_scans = 0; // consecutive scans with a nearby plot outside the gate
    int64_t eo_fused_since_scan = 0;  // an EO answer was fused since the previous scan (time)
  };

  // The steps of process_scan (Stone Soup's roles), in their order.
  struct ScanPlots {                  // the scan's valid plots
    std::vector<Detection> dets;
    std::vector<AttitudeFrame> frames;  // one DCM per plot, shared by every track it is gated with
    std::vector<Vec3> los;              // each plot's line of sight, NED unit vector
    double max_dt_s = 0;                // largest |plot time - scan time|
    double max_ang_var = 0;             // largest angular noise of a plot: az^2 + el^2 + attitude (rad^2)
    BiasEstimate bias;                  // the radar bias estimate at the scan ...
    bool bias_corrected = false;        // ... and whether it was subtracted from the plots
  };
  struct Gating {                     // every track predicted to the scan, its gated plots
    std::vector<GaussianState> predicted;  // per track
    std::vector<GatedPair> pairs;
    std::vector<Innovation> innovations;   // parallel to pairs
    std::vector<char> near_outside;        // per track: a candidate plot failed the chi-square gate
  };
  struct Association {
    std::vector<int> plot_of;  // per track: its plot or -1
    std::vector<int> pair_of;  // per track: the gated pair behind it or -1
  };
  struct ScoreTerms {
    double hit0 = 0;  // hit: hit0 - d2 / 2 - ln det S / 2
    double miss = 0;
  };
  ScanPlots validate_plots(const RadarScanInput& scan, ScanResult& res);
  Gating predict_and_gate(const ScanPlots& plots, int64_t scan_ns, ScanResult& res) const;
  Association associate(const Gating& g, std::size_t n_plots) const;
  ScoreTerms score_terms(const Association& a, std::size_t n_plots);  // updates the clutter density
  bool update_track(TrackData& t, std::size_t i, const ScanPlots& plots, const Gating& g, const Association& a,
                    const ScoreTerms& terms, ScanResult& res);  // true: a hit
  void check_eo_against_radar(TrackData& t, bool hit, bool near_outside);
  void confirm(TrackData& t, bool hit, ScanResult& res);
  void delete_tracks(const std::vector<GaussianState>& predicted, const std::vector<int>& took,
                     std::vector<char>& used, int64_t scan_ns, ScanResult& res);
  void initiate_tracks(const ScanPlots& plots, const std::vector<char>& used, ScanResult& res);

  void reject(const std::string& cls) { ++counters_.rejected[cls]; }
  bool plausible(const TrackData& t) const;  // the confirmation velocity gate
  bool eo_locked(const TrackData& t, int64_t t_ns, const GaussianState& prior, const AttitudeFrame& f) const;
  void expire_held(TrackData& t, int64_t t_ns);
  struct GatedEo {
    const GaussianState& prior;  // the prior at the answer's time
    const Innovation& inn;       // its innovation, inside the gate
  };
  Status fuse_eo_detection(TrackData& t, const Detection& d, const GatedEo* gated = nullptr);
  TrackReport make_report(const TrackData& t, int64_t t_ns, const AttitudeFrame* frame_at_t = nullptr) const;
  void frame_at(int64_t t_ns, AttitudeFrame& f) const;  // attitude at t (or the newest)
  void split_attitude_sigma(NavHistory& nav) const;     // heading_white_sigma_deg into the history
  void initiate(const Detection& d, const Attitude& att);
  TrackData* find(uint32_t id);

  TrackerConfig cfg_;
  std::vector<std::unique_ptr<MotionModel>> models_;
  Imm imm_;  // over models_: the predictor and updater of every track
  ChiSquareGate gate_;
  NavHistory nav_;
  std::vector<TrackData> tracks_;
  std::vector<TrackReport> deleted_;
  uint32_t next_id_ = 1;
  uint64_t next_request_ = 1;
  int64_t last_scan_ns_ = 0;
  core::RunningStats bias_az_, bias_el_;
  double clutter_density_ = 0;  // [1 / (m rad^2)] per scan, 0 until the first scan
  TrackerCounters counters_;
};

}  // namespace dsaa::tracking
