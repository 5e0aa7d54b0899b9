// Radar model: plots from truth, after the Ka-band pulsed radar of thesis 2.2.2 and the
// requirements of table 1.1 (docs/radar.md explains every figure and its config key).
//
//  - field of regard +-110 deg azimuth, +-15 deg elevation, in BRF (NED -> BRF by core::m321)
//  - the beam sweeps the azimuth span once per scan period (default 1 s), so a target gives
//    at most one plot per scan: useful detections at most ~1 Hz per target
//  - range measured in 20 m range cells (plus Gaussian noise), angles with ~1.7 deg sigma,
//    range rate with Gaussian noise; two targets in the same range cell closer in angle than
//    the beamwidth are not resolved (one plot, the stronger echo)
//  - detection by a square-law detector on a Swerling I target: with mean SNR s and
//    threshold T = -ln(Pfa), Pd = exp(-T / (1 + s)); s follows the radar equation,
//    s = s50 * (rcs / rcs_ref) * (R50 / R)^4, with s50 chosen so that a reference-RCS target
//    (a VLA) has Pd = 0.5 at R50 (~5 km)
//  - ground clutter: a Poisson number of false plots per scan, with a mean that decays with
//    height above ground, placed on the ground where the field of regard sees it
// Seeded: the same seed and the same inputs give the same plots.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "dsaa/core/frames.hpp"
#include "dsaa/radar/protocol.hpp"

namespace dsaa::config {
class Config;
}

namespace dsaa::radar {

struct RadarModelConfig {
  // Field of regard, BRF.
  double azimuth_limit_rad = 110.0 * 3.14159265358979323846 / 180.0;    // azimuth_limit_deg
  double elevation_limit_rad = 15.0 * 3.14159265358979323846 / 180.0;   // elevation_limit_deg
  double min_range_m = 50.0;           // pulsed radar blind range
  double max_range_m = 10000.0;        // instrumented range
  double scan_period_s = 1.0;          // one azimuth sweep
  // Measurement errors.
  double range_cell_m = 20.0;          // range resolution (cell size); quantisation error
  double range_noise_sigma_m = 5.0;    // Gaussian range noise before quantisation
  double azimuth_sigma_rad = 1.7 * 3.14159265358979323846 / 180.0;     // azimuth_sigma_deg
  double elevation_sigma_rad = 1.7 * 3.14159265358979323846 / 180.0;   // elevation_sigma_deg
  double range_rate_sigma_mps = 1.0;
  double beamwidth_rad = 3.0 * 3.14159265358979323846 / 180.0;         // beamwidth_deg
  // Detection.
  double false_alarm_probability = 1e-6;  // per cell; sets the threshold T = -ln(Pfa)
  double pd50_range_m = 5000.0;           // Pd = 0.5 for a reference-RCS target
  double reference_rcs_m2 = 1.0;          // a VLA at Ka band
  // Clutter.
  double clutter_plots_per_scan = 2.0;    // Poisson mean at zero height above ground
  double clutter_scale_height_m = 300.0;  // mean decays as exp(-h / H)
  double clutter_max_range_m = 3000.0;    // ground patches farther than this give no plots
  double clutter_snr_mean_db = 10.0;      // reported SNR of clutter plots (mean, dB)
  double clutter_snr_sigma_db = 3.0;

  /// Reads the keys documented in docs/radar.md from a config node (all optional, validated;
  /// unknown keys rejected).
  static RadarModelConfig from_config(const config::Config& c);
  /// Empty when valid, else the reason (checked by the constructor too).
  std::string validate() const;
  /// Declared 1-sigma range error: sqrt(noise^2 + cell^2 / 12).
  double range_sigma_m() const;
};

/// Own-ship pose: NED position and velocity (scenario NED), attitude, height above ground.
struct Ownship {
  core::Vec3 position_ned_m = core::Vec3::Zero();
  core::Vec3 velocity_ned_mps = core::Vec3::Zero();
  double heading_rad = 0, pitch_rad = 0, roll_rad = 0;
  double height_agl_m = 1000.0;  // [m] height above the (flat) ground
};

struct Target {
  uint32_t id = 0;
  core::Vec3 position_ned_m = core::Vec3::Zero();
  core::Vec3 velocity_ned_mps = core::Vec3::Zero();
  double rcs_m2 = 1.0;  // [m^2] radar cross section
};

/// Truth at one instant.
struct Scene {
  int64_t time_ns = 0;
  Ownship ownship;
  std::vector<Target> targets;
};

/// A plot with what produced it (kept out of the wire protocol: for tests and evaluation).
struct TruthTag {
  bool clutter = false;
  uint32_t target_id = 0;  // valid when !clutter
};

class RadarModel {
 public:
  RadarModel(const RadarModelConfig& cfg, uint64_t seed);

  const RadarModelConfig& config() const { return cfg_; }

  /// Mean SNR (linear) of a target of `rcs_m2` at `range_m` by the radar equation.
  double mean_snr(double range_m, double rcs_m2) const;
  /// Detection probability, Swerling I square-law: exp(-T / (1 + snr)); 0 outside
  /// [min_range_m, max_range_m].
  double detection_probability(double range_m, double rcs_m2) const;
  bool in_field_of_regard(double azimuth_rad, double elevation_rad) const;

  /// True relative geometry of a target in BRF (range, azimuth, elevation, range rate).
  struct Geometry {
    core::Rae rae;
    double range_rate_mps = 0;
  };
  static Geometry geometry(const Ownship& own, const Target& t);

  /// One detection attempt on a target at time t_ns: nothing when outside the field of
  /// regard or range limits, or when the detector misses it.
  std::optional<Plot> observe(const Ownship& own, const Target& t, int64_t t_ns);

  /// The clutter plots of one scan, at time t_ns (Poisson count, see the file comment).
  std::vector<Plot> clutter(const Ownship& own, int64_t t_ns);
  /// Poisson mean of clutter plots per scan at this height above ground.
  double clutter_mean(double height_agl_m) const;

  /// Feeds truth in time order. The beam sweeps from -azimuth_limit to +azimuth_limit each
  /// scan period, starting at the first scene's time; a target is tried once per scan, when
  /// the beam crosses its azimuth. Returns the scan's batch when a scan ends. A scene
  /// older than the last one is ignored (returns nothing).
  std::optional<PlotBatch> update(const Scene& scene);
  /// Truth tags of the plots of the batch update() returned last, in the same order.
  const std::vector<TruthTag>& last_tags() const { return last_tags_; }

  /// A whole scan from one instant (all targets and clutter at t): for tests and batch runs.
  PlotBatch snapshot_scan(const Scene& scene);

 private:
  double beam_azimuth(int64_t t_ns) const;  // beam azimuth within the current scan
  void merge_unresolved(std::vector<Plot>& plots, std::vector<TruthTag>& tags) const;
  PlotBatch finish_scan(int64_t end_ns);
  void add_clutter(const Ownship& own, int64_t t_ns);

  RadarModelConfig cfg_;
  std::mt19937_64 rng_;
  double threshold_;  // -ln(Pfa)
  double snr50_;      // mean SNR giving Pd = 0.5
  uint32_t next_plot_id_ = 1;
  uint32_t scan_id_ = 0;
  // Scan in progress.
  bool started_ = false;
  int64_t scan_start_ns_ = 0;
  int64_t last_time_ns_ = 0;
  double last_beam_az_ = 0;
  bool clutter_done_ = false;
  std::vector<uint32_t> tried_;  // target ids tried this scan
  std::vector<Plot> pending_;
  std::vector<TruthTag> pending_tags_;
  std::vector<TruthTag> last_tags_;
};

}  // namespace dsaa::radar
