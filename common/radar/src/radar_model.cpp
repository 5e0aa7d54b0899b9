#include "dsaa/radar/radar_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"

namespace dsaa::radar {

using core::kPi;
using core::Vec3;

RadarModelConfig RadarModelConfig::from_config(const config::Config& c) {
  c.check_keys({"azimuth_limit_deg", "elevation_limit_deg", "min_range_m", "max_range_m", "scan_period_s",
                "range_cell_m", "range_noise_sigma_m", "azimuth_sigma_deg", "elevation_sigma_deg",
                "range_rate_sigma_mps", "beamwidth_deg", "false_alarm_probability", "pd50_range_m",
                "reference_rcs_m2", "clutter_plots_per_scan", "clutter_scale_height_m", "clutter_max_range_m",
                "clutter_snr_mean_db", "clutter_snr_sigma_db"});
  RadarModelConfig d;
  RadarModelConfig r;
  // An angle key (_deg) that must lie in (lo, hi] radians.
  auto angle = [&c](const char* key, double lo, double hi, double fallback) {
    const double v = c.get_angle(key, fallback);
    if (!(v > lo && v <= hi)) {
      c.fail(key, "must be in (" + std::to_string(lo * 180 / kPi) + ", " + std::to_string(hi * 180 / kPi) +
                      "] deg (got " + std::to_string(v * 180 / kPi) + ")");
    }
    return v;
  };
  r.azimuth_limit_rad = angle("azimuth_limit_deg", 0, kPi, d.azimuth_limit_rad);
  r.elevation_limit_rad = angle("elevation_limit_deg", 0, kPi / 2, d.elevation_limit_rad);
  r.min_range_m = c.get_range("min_range_m", 0, 1000, d.min_range_m);
  r.max_range_m = c.get_range("max_range_m", 100, PlotLimits::kMaxRangeM, d.max_range_m);
  if (r.min_range_m >= r.max_range_m) c.fail("min_range_m", "must be below max_range_m");
  r.scan_period_s = c.get_range("scan_period_s", 0.05, 60, d.scan_period_s);
  r.range_cell_m = c.get_range("range_cell_m", 0.1, 500, d.range_cell_m);
  r.range_noise_sigma_m = c.get_range("range_noise_sigma_m", 0, 500, d.range_noise_sigma_m);
  r.azimuth_sigma_rad = angle("azimuth_sigma_deg", 0, PlotLimits::kMaxAngleSigmaRad, d.azimuth_sigma_rad);
  r.elevation_sigma_rad = angle("elevation_sigma_deg", 0, PlotLimits::kMaxAngleSigmaRad, d.elevation_sigma_rad);
  r.range_rate_sigma_mps = c.get_range("range_rate_sigma_mps", 0.001, 100, d.range_rate_sigma_mps);
  r.beamwidth_rad = angle("beamwidth_deg", -1e-12, kPi, d.beamwidth_rad);
  r.false_alarm_probability = c.get_range("false_alarm_probability", 1e-15, 0.1, d.false_alarm_probability);
  r.pd50_range_m = c.get_range("pd50_range_m", 10, PlotLimits::kMaxRangeM, d.pd50_range_m);
  r.reference_rcs_m2 = c.get_positive("reference_rcs_m2", d.reference_rcs_m2);
  r.clutter_plots_per_scan = c.get_range("clutter_plots_per_scan", 0, 100, d.clutter_plots_per_scan);
  r.clutter_scale_height_m = c.get_positive("clutter_scale_height_m", d.clutter_scale_height_m);
  r.clutter_max_range_m = c.get_range("clutter_max_range_m", 0, PlotLimits::kMaxRangeM, d.clutter_max_range_m);
  r.clutter_snr_mean_db = c.get_range("clutter_snr_mean_db", PlotLimits::kMinSnrDb, PlotLimits::kMaxSnrDb,
                                      d.clutter_snr_mean_db);
  r.clutter_snr_sigma_db = c.get_range("clutter_snr_sigma_db", 0, 30, d.clutter_snr_sigma_db);
  // Every single-key rule is checked above with its key; this catches any rule left.
  const std::string why = r.validate();
  if (!why.empty()) c.fail("(radar model)", why);
  return r;
}

std::string RadarModelConfig::validate() const {
  std::ostringstream os;
  auto bad = [&](const char* what, double v) { os << what << " (got " << v << ")"; };
  if (!(azimuth_limit_rad > 0 && azimuth_limit_rad <= kPi)) bad("azimuth limit must be in (0, 180] deg", azimuth_limit_rad);
  else if (!(elevation_limit_rad > 0 && elevation_limit_rad <= kPi / 2)) bad("elevation limit must be in (0, 90] deg", elevation_limit_rad);
  else if (!(min_range_m >= 0 && min_range_m < max_range_m)) bad("min_range_m must be >= 0 and < max_range_m", min_range_m);
  else if (!(max_range_m <= PlotLimits::kMaxRangeM)) bad("max_range_m must be <= 20000", max_range_m);
  else if (!(scan_period_s > 0 && scan_period_s <= 60)) bad("scan_period_s must be in (0, 60]", scan_period_s);
  else if (!(range_cell_m > 0)) bad("range_cell_m must be > 0", range_cell_m);
  else if (!(range_noise_sigma_m >= 0)) bad("range_noise_sigma_m must be >= 0", range_noise_sigma_m);
  else if (!(azimuth_sigma_rad > 0 && azimuth_sigma_rad <= PlotLimits::kMaxAngleSigmaRad)) bad("azimuth sigma must be in (0, 0.5] rad", azimuth_sigma_rad);
  else if (!(elevation_sigma_rad > 0 && elevation_sigma_rad <= PlotLimits::kMaxAngleSigmaRad)) bad("elevation sigma must be in (0, 0.5] rad", elevation_sigma_rad);
  else if (!(range_rate_sigma_mps > 0 && range_rate_sigma_mps <= PlotLimits::kMaxRangeRateSigmaMps)) bad("range_rate_sigma_mps must be in (0, 100]", range_rate_sigma_mps);
  else if (!(beamwidth_rad >= 0)) bad("beamwidth must be >= 0", beamwidth_rad);
  else if (!(false_alarm_probability > 0 && false_alarm_probability < 0.5)) bad("false_alarm_probability must be in (0, 0.5)", false_alarm_probability);
  else if (!(pd50_range_m > 0)) bad("pd50_range_m must be > 0", pd50_range_m);
  else if (!(reference_rcs_m2 > 0)) bad("reference_rcs_m2 must be > 0", reference_rcs_m2);
  else if (!(clutter_plots_per_scan >= 0)) bad("clutter_plots_per_scan must be >= 0", clutter_plots_per_scan);
  else if (!(clutter_scale_height_m > 0)) bad("clutter_scale_height_m must be > 0", clutter_scale_height_m);
  else if (!(clutter_max_range_m >= 0)) bad("clutter_max_range_m must be >= 0", clutter_max_range_m);
  else if (!std::isfinite(clutter_snr_mean_db) || !(clutter_snr_sigma_db >= 0)) bad("clutter SNR must be finite, sigma >= 0", clutter_snr_sigma_db);
  else if (!(range_sigma_m() <= PlotLimits::kMaxRangeSigmaM)) bad("range sigma must be <= 1000 m", range_sigma_m());
  return os.str();
}

double RadarModelConfig::range_sigma_m() const {
  return std::sqrt(range_noise_sigma_m * range_noise_sigma_m + range_cell_m * range_cell_m / 12.0);
}

RadarModel::RadarModel(const RadarModelConfig& cfg, uint64_t seed) : cfg_(cfg), rng_(seed) {
  const std::string why = cfg.validate();
  if (!why.empty()) throw std::invalid_argument("radar model config: " + why);
  threshold_ = -std::log(cfg.false_alarm_probability);
  // Pd = exp(-T / (1 + s)) = 0.5  <=>  s = T / ln 2 - 1.
  snr50_ = threshold_ / std::log(2.0) - 1.0;
}

double RadarModel::mean_snr(double range_m, double rcs_m2) const {
  const double q = cfg_.pd50_range_m / range_m;
  return snr50_ * (rcs_m2 / cfg_.reference_rcs_m2) * q * q * q * q;
}

double RadarModel::detection_probability(double range_m, double rcs_m2) const {
  if (!(range_m >= cfg_.min_range_m && range_m <= cfg_.max_range_m) || !(rcs_m2 > 0)) return 0.0;
  return std::exp(-threshold_ / (1.0 + mean_snr(range_m, rcs_m2)));
}

bool RadarModel::in_field_of_regard(double azimuth_rad, double elevation_rad) const {
  return std::abs(azimuth_rad) <= cfg_.azimuth_limit_rad && std::abs(elevation_rad) <= cfg_.elevation_limit_rad;
}

RadarModel::Geometry RadarModel::geometry(const Ownship& own, const Target& t) {
  const Vec3 rel = t.position_ned_m - own.position_ned_m;
  const Vec3 rel_v = t.velocity_ned_mps - own.velocity_ned_mps;
  const core::Mat3 ned_to_brf = core::m321(own.heading_rad, own.pitch_rad, own.roll_rad);
  Geometry g;
  g.rae = core::cartesian_to_rae(ned_to_brf * rel);
  const double r = rel.norm();
  g.range_rate_mps = r > 0 ? rel.dot(rel_v) / r : 0.0;
  return g;
}

namespace {

Plot noisy_plot(const RadarModelConfig& c, std::mt19937_64& rng, const RadarModel::Geometry& g, int64_t t_ns,
                double snr_db) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Plot p;
  p.sample_time_ns = t_ns;
  const double r_noisy = g.rae.range_m + c.range_noise_sigma_m * n01(rng);
  p.range_m = std::clamp((std::floor(r_noisy / c.range_cell_m) + 0.5) * c.range_cell_m, 0.0, PlotLimits::kMaxRangeM);
  p.azimuth_rad = core::wrap_pi(g.rae.azimuth_rad + c.azimuth_sigma_rad * n01(rng));
  p.elevation_rad = std::clamp(g.rae.elevation_rad + c.elevation_sigma_rad * n01(rng), -kPi / 2, kPi / 2);
  p.range_rate_mps = std::clamp(g.range_rate_mps + c.range_rate_sigma_mps * n01(rng), -PlotLimits::kMaxRangeRateMps,
                                PlotLimits::kMaxRangeRateMps);
  p.snr_db = std::clamp(snr_db, PlotLimits::kMinSnrDb, PlotLimits::kMaxSnrDb);
  p.range_sigma_m = c.range_sigma_m();
  p.azimuth_sigma_rad = c.azimuth_sigma_rad;
  p.elevation_sigma_rad = c.elevation_sigma_rad;
  p.range_rate_sigma_mps = c.range_rate_sigma_mps;
  return p;
}

}  // namespace

std::optional<Plot> RadarModel::observe(const Ownship& own, const Target& t, int64_t t_ns) {
  const Geometry g = geometry(own, t);
  if (!std::isfinite(g.rae.range_m) || !in_field_of_regard(g.rae.azimuth_rad, g.rae.elevation_rad)) return std::nullopt;
  if (g.rae.range_m < cfg_.min_range_m || g.rae.range_m > cfg_.max_range_m || !(t.rcs_m2 > 0)) return std::nullopt;
  // Square-law detector output (signal + noise power over noise) of a Swerling I echo is
  // exponential with mean 1 + snr; it is detected above the threshold T.
  const double snr = mean_snr(g.rae.range_m, t.rcs_m2);
  std::exponential_distribution<double> power(1.0 / (1.0 + snr));
  const double x = power(rng_);
  if (x <= threshold_) return std::nullopt;
  Plot p = noisy_plot(cfg_, rng_, g, t_ns, 10.0 * std::log10(std::max(x - 1.0, 1e-2)));
  p.plot_id = next_plot_id_++;
  return p;
}

double RadarModel::clutter_mean(double height_agl_m) const {
  return cfg_.clutter_plots_per_scan * std::exp(-std::max(height_agl_m, 0.0) / cfg_.clutter_scale_height_m);
}

std::vector<Plot> RadarModel::clutter(const Ownship& own, int64_t t_ns) {
  std::vector<Plot> out;
  const double h = std::max(own.height_agl_m, 0.0);
  const double mean = clutter_mean(h);
  if (!(mean > 0) || cfg_.clutter_max_range_m <= h) return out;
  // Ground visible between the lowest beam elevation (level flight) and the clutter range.
  const double g_min = std::max(h / std::tan(cfg_.elevation_limit_rad), cfg_.min_range_m);
  const double g_max = std::sqrt(cfg_.clutter_max_range_m * cfg_.clutter_max_range_m - h * h);
  if (g_min >= g_max) return out;
  std::poisson_distribution<int> count(mean);
  std::uniform_real_distribution<double> u_az(-cfg_.azimuth_limit_rad, cfg_.azimuth_limit_rad);
  std::uniform_real_distribution<double> u_g(g_min, g_max);
  std::normal_distribution<double> snr_db(cfg_.clutter_snr_mean_db, cfg_.clutter_snr_sigma_db);
  const int n = std::min<int>(count(rng_), static_cast<int>(kMaxPlotsPerBatch));
  for (int i = 0; i < n; ++i) {
    // A ground patch in the field of regard; attitude may tilt some candidates out of it,
    // so draw again a bounded number of times.
    for (int attempt = 0; attempt < 8; ++attempt) {
      const double bearing = own.heading_rad + u_az(rng_);
      const double g = u_g(rng_);
      Target patch;
      patch.position_ned_m = own.position_ned_m + Vec3(g * std::cos(bearing), g * std::sin(bearing), h);
      const Geometry geo = geometry(own, patch);
      if (!in_field_of_regard(geo.rae.azimuth_rad, geo.rae.elevation_rad)) continue;
      Plot p = noisy_plot(cfg_, rng_, geo, t_ns, snr_db(rng_));
      p.plot_id = next_plot_id_++;
      out.push_back(p);
      break;
    }
  }
  return out;
}

double RadarModel::beam_azimuth(int64_t t_ns) const {
  const double frac = static_cast<double>(t_ns - scan_start_ns_) / (cfg_.scan_period_s * 1e9);
  return -cfg_.azimuth_limit_rad + 2.0 * cfg_.azimuth_limit_rad * std::clamp(frac, 0.0, 1.0);
}

void RadarModel::add_clutter(const Ownship& own, int64_t t_ns) {
  if (clutter_done_) return;
  clutter_done_ = true;
  for (Plot& p : clutter(own, t_ns)) {
    // Time stamp each clutter plot when the beam passed its azimuth.
    const double frac = (p.azimuth_rad + cfg_.azimuth_limit_rad) / (2.0 * cfg_.azimuth_limit_rad);
    p.sample_time_ns = scan_start_ns_ + static_cast<int64_t>(std::clamp(frac, 0.0, 1.0) * cfg_.scan_period_s * 1e9);
    pending_.push_back(p);
    pending_tags_.push_back(TruthTag{true, 0});
  }
}

void RadarModel::merge_unresolved(std::vector<Plot>& plots, std::vector<TruthTag>& tags) const {
  std::vector<bool> drop(plots.size(), false);
  for (std::size_t i = 0; i < plots.size(); ++i) {
    for (std::size_t j = i + 1; j < plots.size() && !drop[i]; ++j) {
      if (drop[j]) continue;
      const bool same_cell = std::lround(plots[i].range_m / cfg_.range_cell_m) == std::lround(plots[j].range_m / cfg_.range_cell_m);
      if (!same_cell) continue;
      const double cosang = core::los_unit(plots[i].azimuth_rad, plots[i].elevation_rad)
                                .dot(core::los_unit(plots[j].azimuth_rad, plots[j].elevation_rad));
      if (std::acos(std::clamp(cosang, -1.0, 1.0)) >= cfg_.beamwidth_rad) continue;
      (plots[i].snr_db >= plots[j].snr_db ? drop[j] : drop[i]) = true;
    }
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < plots.size(); ++i) {
    if (drop[i]) continue;
    plots[k] = plots[i];
    tags[k] = tags[i];
    ++k;
  }
  plots.resize(k);
  tags.resize(k);
  // Never more than the protocol carries: keep the strongest.
  if (plots.size() > kMaxPlotsPerBatch) {
    std::vector<std::size_t> idx(plots.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return plots[a].snr_db > plots[b].snr_db; });
    idx.resize(kMaxPlotsPerBatch);
    std::sort(idx.begin(), idx.end());
    std::vector<Plot> p2;
    std::vector<TruthTag> t2;
    for (std::size_t i : idx) {
      p2.push_back(plots[i]);
      t2.push_back(tags[i]);
    }
    plots.swap(p2);
    tags.swap(t2);
  }
}

PlotBatch RadarModel::finish_scan(int64_t end_ns) {
  PlotBatch b;
  b.scan_id = ++scan_id_;
  b.scan_start_ns = scan_start_ns_;
  b.scan_end_ns = end_ns;
  merge_unresolved(pending_, pending_tags_);
  b.plots.swap(pending_);
  last_tags_.swap(pending_tags_);
  pending_.clear();
  pending_tags_.clear();
  tried_.clear();
  clutter_done_ = false;
  return b;
}

std::optional<PlotBatch> RadarModel::update(const Scene& scene) {
  const int64_t t = scene.time_ns;
  if (t < 0) return std::nullopt;
  const int64_t period_ns = core::s_to_ns(cfg_.scan_period_s);
  if (!started_) {
    started_ = true;
    scan_start_ns_ = t;
    last_time_ns_ = t;
    last_beam_az_ = -cfg_.azimuth_limit_rad - 1e-9;
  }
  if (t < last_time_ns_) return std::nullopt;
  last_time_ns_ = t;

  // Tries every target the beam crossed between the previous scene and this one.
  auto sweep = [&](double to_az) {
    for (const Target& tg : scene.targets) {
      if (std::find(tried_.begin(), tried_.end(), tg.id) != tried_.end()) continue;
      const double az = geometry(scene.ownship, tg).rae.azimuth_rad;
      if (!(az > last_beam_az_ && az <= to_az)) continue;
      tried_.push_back(tg.id);
      if (auto p = observe(scene.ownship, tg, t)) {
        pending_.push_back(*p);
        pending_tags_.push_back(TruthTag{false, tg.id});
      }
    }
    last_beam_az_ = to_az;
  };

  std::optional<PlotBatch> done;
  if (t >= scan_start_ns_ + period_ns) {
    sweep(cfg_.azimuth_limit_rad);
    add_clutter(scene.ownship, t);
    done = finish_scan(scan_start_ns_ + period_ns);
    // Next scan starts where this one ended, or now if truth had a gap of a whole scan.
    scan_start_ns_ = (t < scan_start_ns_ + 2 * period_ns) ? scan_start_ns_ + period_ns : t;
    last_beam_az_ = -cfg_.azimuth_limit_rad - 1e-9;
  }
  sweep(beam_azimuth(t));
  return done;
}

PlotBatch RadarModel::snapshot_scan(const Scene& scene) {
  pending_.clear();
  pending_tags_.clear();
  scan_start_ns_ = scene.time_ns;
  for (const Target& tg : scene.targets) {
    if (auto p = observe(scene.ownship, tg, scene.time_ns)) {
      pending_.push_back(*p);
      pending_tags_.push_back(TruthTag{false, tg.id});
    }
  }
  for (Plot& p : clutter(scene.ownship, scene.time_ns)) {
    pending_.push_back(p);
    pending_tags_.push_back(TruthTag{true, 0});
  }
  clutter_done_ = true;
  PlotBatch b = finish_scan(scene.time_ns);
  started_ = false;
  return b;
}

}  // namespace dsaa::radar
