#include "dsaa/tracking/reference_tracker.hpp"

#include <dsaa/core/frames.hpp>
#include <dsaa/core/stats.hpp>
#include <dsaa/core/units.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dsaa::tracking {

namespace {
void require(bool ok, const char* field, const char* why) {
  if (!ok) throw std::invalid_argument(std::string("reference tracker config: ") + field + ": " + why);
}
/// The attitude without its uncertainty: the textbook measurement model has no attitude term.
AttitudeFrame frame_without_sigma(Attitude a) {
  a.sigma_rad.setZero();
  return AttitudeFrame(a);
}
/// Removes the elements `leave` returns true for (after it has used them), keeping the order.
template <typename T, typename F>
void remove_tracks(std::vector<T>& v, F leave) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (leave(v[i])) continue;
    if (kept != i) v[kept] = std::move(v[i]);
    ++kept;
  }
  v.resize(kept);
}
}  // namespace

void ReferenceTrackerConfig::validate() const {
  require(process_noise_m2ps3 > 0 && std::isfinite(process_noise_m2ps3), "process_noise_m2ps3", "must be > 0");
  require(gate_probability > 0.5 && gate_probability < 1, "gate_probability", "must be in (0.5, 1)");
  require(min_points >= 1 && min_points <= 100, "min_points", "must be in [1, 100]");
  require(max_missed_scans >= 1 && max_missed_scans <= 100, "max_missed_scans", "must be in [1, 100]");
  require(init_velocity_sigma_mps > 0 && std::isfinite(init_velocity_sigma_mps), "init_velocity_sigma_mps", "must be > 0");
  require(nav_history_s > 0, "nav_history_s", "must be > 0");
  require(nav_max_extrapolation_s >= 0, "nav_max_extrapolation_s", "must be >= 0");
  require(min_range_m > 0 && max_range_m > min_range_m, "min_range_m/max_range_m", "need 0 < min < max");
}

ReferenceTracker::ReferenceTracker(const ReferenceTrackerConfig& cfg)
    : cfg_((cfg.validate(), cfg)),
      nav_(cfg_.nav_history_s, cfg_.nav_max_extrapolation_s),
      missed_distance_(std::sqrt(core::chi2_quantile(cfg_.gate_probability, 3))) {}

Status ReferenceTracker::add_nav(const NavSample& s) {
  if (!s.position_ned_m.allFinite() || !s.velocity_ned_mps.allFinite()) {
    ++counters_.rejected["nav"];
    return Status::bad("nav: the reference tracker needs the own-ship position and velocity");
  }
  Status st = nav_.add(s);
  if (!st) ++counters_.rejected["nav"];
  return st;
}

void ReferenceTracker::predict(Track& t, int64_t t_ns) const {
  if (t_ns <= t.t_ns) return;
  // ConstantVelocity per axis: F = [1 dt; 0 1], Q = q [dt^3/3 dt^2/2; dt^2/2 dt].
  const double dt = core::ns_to_s(t_ns - t.t_ns), q = cfg_.process_noise_m2ps3;
  Mat6 f = Mat6::Identity();
  f.topRightCorner<3, 3>() = Mat3::Identity() * dt;
  Mat6 qm = Mat6::Zero();
  qm.topLeftCorner<3, 3>() = Mat3::Identity() * (q * dt * dt * dt / 3);
  qm.topRightCorner<3, 3>() = qm.bottomLeftCorner<3, 3>() = Mat3::Identity() * (q * dt * dt / 2);
  qm.bottomRightCorner<3, 3>() = Mat3::Identity() * (q * dt);
  t.x = f * t.x;
  t.P = f * t.P * f.transpose() + qm;
  t.P = 0.5 * (t.P + t.P.transpose());
  t.t_ns = t_ns;
}

ReferenceTracker::Hypothesis ReferenceTracker::hypothesise(const Track& t, const Plot& p) const {
  Hypothesis h;
  if (p.d.t_ns < t.t_ns) return h;  // a plot older than the track's state: no hypothesis
  Track pr = t;
  predict(pr, p.d.t_ns);
  const Vec3 rel = pr.x.head<3>() - p.own_p;
  if (!(rel.norm() > 1e-3)) return h;
  MeasVec zhat;
  MeasMat r;
  radar_model().linearise(rel, p.frame, p.d.R, zhat, h.hp, r);
  h.nu = radar_model().residual(p.d.z, zhat);
  h.S = h.hp * pr.P.topLeftCorner<3, 3>() * h.hp.transpose() + r;
  const Eigen::LLT<MeasMat> llt(h.S);
  if (llt.info() != Eigen::Success) return h;
  h.d2 = h.nu.dot(llt.solve(h.nu));
  h.x = pr.x;
  h.P = pr.P;
  h.valid = std::isfinite(h.d2);
  return h;
}

std::size_t ReferenceTracker::associate_and_update(std::vector<Track>& tracks, const std::vector<Plot>& plots,
                                                   std::vector<char>& used, int64_t scan_ns) {
  // GNNWith2DAssignment: columns are the plots, then one missed-detection column per track
  // (cost missed_distance, forbidden to the other tracks). Every track is assigned, so the
  // solution is the minimum total Mahalanobis distance, and a pair farther than the missed
  // distance is never chosen.
  const std::size_t n = tracks.size(), m = plots.size();
  if (n == 0) return 0;
  const double forbidden = std::numeric_limits<double>::max();
  std::vector<double> cost(n * (m + n), forbidden);
  std::vector<Hypothesis> hyp(n * m);
  for (std::size_t i = 0; i < n; ++i) {
    cost[i * (m + n) + m + i] = missed_distance_;
    for (std::size_t j = 0; j < m; ++j) {
      if (used[j]) continue;
      Hypothesis h = hypothesise(tracks[i], plots[j]);
      if (!h.valid) continue;
      const double dist = std::sqrt(h.d2);
      if (dist < missed_distance_) cost[i * (m + n) + j] = dist;
      hyp[i * m + j] = std::move(h);
    }
  }
  const std::vector<int> assign = solve_assignment(cost, n, m + n, forbidden);
  std::size_t associated = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Track& t = tracks[i];
    const int j = assign[i];
    if (j >= 0 && std::size_t(j) < m) {
      // ExtendedKalmanUpdater: K = P H^T S^-1, x += K nu, P -= K S K^T (H = [Hp 0]).
      const Hypothesis& h = hyp[i * m + std::size_t(j)];
      const Mat3 s = h.S, hp = h.hp;
      const Eigen::Matrix<double, 6, 3> pht = h.P.leftCols<3>() * hp.transpose();
      const Eigen::Matrix<double, 6, 3> k = s.llt().solve(pht.transpose()).transpose();
      const Vec3 nu = h.nu;
      t.x = h.x + k * nu;
      t.P = h.P - k * s * k.transpose();
      t.P = 0.5 * (t.P + t.P.transpose());
      t.t_ns = plots[std::size_t(j)].d.t_ns;
      t.misses = 0;
      ++t.updates;
      t.last_radar_ns = std::max(t.last_radar_ns, t.t_ns);
      used[std::size_t(j)] = 1;
      ++associated;
    } else {
      predict(t, scan_ns);  // the missed-detection hypothesis: the prediction to the scan time
      ++t.misses;
    }
  }
  return associated;
}

ScanResult ReferenceTracker::process_scan(const RadarScanInput& scan) {
  ScanResult res;
  if (scan.t_ns <= 0 || scan.t_ns <= last_scan_ns_) {
    res.status = Status::bad("radar scan not newer than the previous scan");
    ++counters_.rejected["scan_order"];
    return res;
  }
  last_scan_ns_ = scan.t_ns;
  ++counters_.scans;
  counters_.plots += scan.plots.size();
  std::vector<Plot> plots;
  plots.reserve(scan.plots.size());
  for (const RadarPlotInput& p : scan.plots) {
    std::string cls;
    Attitude att;
    Vec3 own_p, own_v;
    if (!validate_plot(p, cfg_.min_range_m, cfg_.max_range_m, &cls)) {
      ++counters_.rejected["plot_" + cls];
      ++res.plots_rejected;
      continue;
    }
    if (!nav_.attitude_at(p.t_ns, att) || !nav_.ownship_at(p.t_ns, own_p, own_v)) {
      ++counters_.rejected["plot_no_nav"];
      ++res.plots_rejected;
      continue;
    }
    plots.push_back({make_radar_detection(p.t_ns, p.range_m, p.azimuth_rad, p.elevation_rad, p.range_sigma_m,
                                          p.azimuth_sigma_rad, p.elevation_sigma_rad, p.plot_id),
                     frame_without_sigma(att), own_p});
  }
  res.plots_valid = plots.size();
  std::vector<char> used(plots.size(), 0);

  // MultiTargetTracker: associate and update the tracks, delete, then initiate on the rest.
  res.associated = associate_and_update(tracks_, plots, used, scan.t_ns);
  counters_.plots_associated += res.associated;
  // UpdateTimeStepsDeleter: a confirmed track without an update in its last scans is reported
  // deleted; a holding track just disappears.
  auto stale = [&](const Track& t) { return t.misses >= cfg_.max_missed_scans; };
  remove_tracks(tracks_, [&](Track& t) {
    if (!stale(t)) return false;
    deleted_.push_back(make_report(t, std::max(scan.t_ns, t.t_ns), TrackStatus::Deleted));
    ++counters_.tracks_deleted;
    ++res.deleted;
    return true;
  });

  // MultiMeasurementInitiator: the holding tracks take the plots left, in the same way; one
  // with min_points updates becomes a track.
  associate_and_update(holding_, plots, used, scan.t_ns);
  remove_tracks(holding_, [&](Track& t) {
    if (int(t.updates) < cfg_.min_points) return stale(t);
    tracks_.push_back(std::move(t));
    ++counters_.tracks_confirmed;
    ++res.confirmed;
    return true;
  });
  // SimpleMeasurementInitiator on the plots no track took: position from the plot with
  // P = J R J^T, velocity from the prior.
  for (std::size_t j = 0; j < plots.size(); ++j) {
    if (used[j]) continue;
    Vec3 p;
    Mat3 pp;
    radar_to_ned(plots[j].d, plots[j].frame.att, p, pp);
    Track t;
    t.id = next_id_++;
    t.x.head<3>() = plots[j].own_p + p;
    t.x.tail<3>().setZero();
    t.P.setZero();
    t.P.topLeftCorner<3, 3>() = pp;
    t.P.bottomRightCorner<3, 3>() = Mat3::Identity() * (cfg_.init_velocity_sigma_mps * cfg_.init_velocity_sigma_mps);
    t.t_ns = t.created_ns = t.last_radar_ns = plots[j].d.t_ns;
    t.updates = 1;
    if (cfg_.min_points <= 1) {
      tracks_.push_back(t);
      ++counters_.tracks_confirmed;
      ++res.confirmed;
    } else {
      holding_.push_back(t);
    }
    ++counters_.tracks_initiated;
    ++res.initiated;
  }
  return res;
}

Status ReferenceTracker::process_eo(const EoAnswerInput&) {
  ++counters_.eo_received;
  ++counters_.rejected["eo_disabled"];
  return Status::bad("eo: the reference tracker is radar only");
}

TrackReport ReferenceTracker::make_report(const Track& t, int64_t t_ns, TrackStatus status) const {
  Track p = t;
  predict(p, t_ns);
  TrackReport r;
  r.id = t.id;
  r.status = status;
  r.sensors = uint8_t(Sensor::Radar);
  r.state.t_ns = p.t_ns;
  Attitude att;
  Vec3 own_p = Vec3::Zero(), own_v = Vec3::Zero();
  if (!nav_.empty()) {
    const int64_t tn = nav_.attitude_at(p.t_ns, att) ? p.t_ns : nav_.newest_ns();
    nav_.attitude_at(tn, att);
    nav_.ownship_at(tn, own_p, own_v);
  }
  r.state.x.setZero();
  r.state.x.segment<3>(0) = p.x.head<3>() - own_p;
  r.state.x.segment<3>(3) = p.x.tail<3>() - own_v;
  r.state.P.setZero();
  r.state.P.topLeftCorner<6, 6>() = p.P;
  set_line_of_sight(r, frame_without_sigma(att));
  r.last_radar_ns = t.last_radar_ns;
  r.created_ns = t.created_ns;
  r.radar_updates = t.updates;
  r.consecutive_misses = uint32_t(t.misses);
  return r;
}

std::vector<TrackReport> ReferenceTracker::report(int64_t t_ns) {
  std::vector<TrackReport> out;
  out.reserve(tracks_.size() + holding_.size() + deleted_.size());
  for (const Track& t : tracks_)
    out.push_back(make_report(t, std::max(t_ns, t.t_ns), t.misses == 0 ? TrackStatus::Firm : TrackStatus::Coasting));
  for (const Track& t : holding_) out.push_back(make_report(t, std::max(t_ns, t.t_ns), TrackStatus::Tentative));
  for (auto& d : deleted_) out.push_back(std::move(d));
  deleted_.clear();
  return out;
}

}  // namespace dsaa::tracking
