#include "dsaa/tracking/tracker.hpp"

#include <dsaa/core/frames.hpp>
#include <dsaa/core/units.hpp>

#include <algorithm>
#include <limits>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

namespace dsaa::tracking {

const char* to_string(TrackStatus s) {
  switch (s) {
    case TrackStatus::Tentative: return "tentative";
    case TrackStatus::Firm: return "firm";
    case TrackStatus::Coasting: return "coasting";
    case TrackStatus::Deleted: return "deleted";
  }
  return "?";
}

void set_line_of_sight(TrackReport& r, const AttitudeFrame& f) {
  const Vec3 p = r.state.position();
  MeasVec z;
  MeasJac3 h;
  MeasMat c;
  radar_model().linearise(p, f, MeasMat::Zero(3, 3), z, h, c);
  r.range_m = z(0);
  r.azimuth_rad = z(1);
  r.elevation_rad = z(2);
  r.range_rate_mps = p.norm() > 0 ? p.dot(r.state.velocity()) / p.norm() : 0.0;
  c += h * r.state.P.topLeftCorner<3, 3>() * h.transpose();
  r.range_sigma_m = std::sqrt(c(0, 0));
  r.azimuth_sigma_rad = std::sqrt(c(1, 1));
  r.elevation_sigma_rad = std::sqrt(c(2, 2));
}

Tracker::Tracker(const TrackerConfig& cfg)
    : cfg_((cfg.validate(), cfg)),
      models_(cfg_.make_motion_models()),
      imm_(cfg_.make_imm(models_)),
      gate_(cfg_.gate_probability),
      nav_(cfg_.nav_history_s, cfg_.nav_max_extrapolation_s),
      next_id_(cfg_.first_track_id == 0 ? 1 : cfg_.first_track_id) {
  split_attitude_sigma(nav_);
}

void Tracker::split_attitude_sigma(NavHistory& nav) const {
  if (cfg_.heading_white_sigma_deg >= 0) nav.set_white_heading_sigma(core::deg_to_rad(cfg_.heading_white_sigma_deg));
}

Status Tracker::add_nav(const NavSample& s) {
  const int64_t newest = nav_.newest_ns();
  const double step_s = core::ns_to_s(s.t_ns - newest);
  const bool jumped = !nav_.empty() && s.t_ns > 0 && (step_s < -cfg_.time_jump_back_s || step_s > cfg_.time_jump_forward_s);
  if (jumped) {
    // Times before and after a step are not comparable: nothing measured before it can be
    // predicted after it. Each live track leaves as deleted, stamped at the old time base.
    for (const TrackData& t : tracks_) {
      TrackReport r = make_report(t, std::max(newest, t.filter.state().t_ns));
      r.status = TrackStatus::Deleted;
      deleted_.push_back(r);
      ++counters_.tracks_deleted;
    }
    tracks_.clear();
    nav_ = NavHistory(cfg_.nav_history_s, cfg_.nav_max_extrapolation_s);
    split_attitude_sigma(nav_);
    last_scan_ns_ = 0;
    bias_az_ = core::RunningStats();
    bias_el_ = core::RunningStats();
    ++counters_.time_jumps;
    counters_.last_time_jump_s = step_s;
  }
  Status st = nav_.add(s);
  if (!st) {
    reject("nav");
    return st;
  }
  if (jumped) {
    char why[96];
    std::snprintf(why, sizeof why, "time base jumped %+.3f s: tracks and navigation history dropped", step_s);
    return Status{true, why};
  }
  return st;
}

std::size_t Tracker::firm_count() const {
  return std::size_t(std::count_if(tracks_.begin(), tracks_.end(), [](const TrackData& t) {
    return t.status == TrackStatus::Firm || t.status == TrackStatus::Coasting;
  }));
}

Tracker::TrackData* Tracker::find(uint32_t id) {
  for (auto& t : tracks_)
    if (t.id == id) return &t;
  return nullptr;
}

void Tracker::initiate(const Detection& d, const Attitude& att) {
  Vec3 p;
  Mat3 pp;
  radar_to_ned(d, att, p, pp);
  GaussianState s;
  s.t_ns = d.t_ns;
  s.x.setZero();
  s.x.segment<3>(0) = p;
  s.P.setZero();
  s.P.topLeftCorner<3, 3>() = pp;
  const double sh = cfg_.init_velocity_sigma_mps, sv = cfg_.init_vertical_velocity_sigma_mps;
  Vec3 own_p, own_v;
  if (cfg_.init_velocity_prior == "intruder" && nav_.ownship_at(d.t_ns, own_p, own_v)) {
    // Prior on the intruder's own velocity, zero mean: v_rel = v_int - v_own.
    s.x.segment<3>(3) = -own_v;
    s.P.block<3, 3>(3, 3) = Vec3(sh * sh, sh * sh, sv * sv).asDiagonal();
  } else {
    s.P.block<3, 3>(3, 3) = Vec3(sh * sh, sh * sh, sv * sv).asDiagonal();
  }
  s.P.block<3, 3>(6, 6) = Mat3::Identity() * (cfg_.init_accel_sigma_mps2 * cfg_.init_accel_sigma_mps2);
  // The plot's range rate sets the velocity along the line of sight (no gate: the prior is vague).
  if (d.has_range_rate())
    Updater::update_range_rate(s, d.range_rate_mps, d.range_rate_var, std::numeric_limits<double>::infinity());
  const uint32_t id = next_id_;
  next_id_ = next_id_ == UINT32_MAX ? 1 : next_id_ + 1;  // 0 is never a track id
  TrackData t{id, TrackStatus::Tentative,
              TrackFilter(s, imm_, cfg_.oosm_window_s, std::size_t(cfg_.oosm_max_entries)), {}};
  t.window.push_back(true);
  t.created_ns = t.last_radar_ns = d.t_ns;
  t.radar_updates = 1;
  tracks_.push_back(std::move(t));
  ++counters_.tracks_initiated;
}

// One radar scan in Stone Soup's roles, each a step below: validate the plots, predict and
// gate, associate, then per track update / score / confirm, delete, initiate.
ScanResult Tracker::process_scan(const RadarScanInput& scan) {
  ScanResult res;
  if (scan.t_ns <= 0 || scan.t_ns <= last_scan_ns_) {
    res.status = Status::bad("radar scan not newer than the previous scan");
    reject("scan_order");
    return res;
  }
  last_scan_ns_ = scan.t_ns;
  ++counters_.scans;
  counters_.plots += scan.plots.size();

  const ScanPlots plots = validate_plots(scan, res);
  const Gating gating = predict_and_gate(plots, scan.t_ns, res);
  const Association assoc = associate(gating, plots.dets.size());
  const ScoreTerms terms = score_terms(assoc, plots.dets.size());
  std::vector<char> used(plots.dets.size(), 0);   // plots a track took
  std::vector<int> took(tracks_.size(), -1);     // the plot each track fused this scan
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    TrackData& t = tracks_[i];
    const bool hit = update_track(t, i, plots, gating, assoc, terms, res);
    if (hit) {
      used[std::size_t(assoc.plot_of[i])] = 1;
      took[i] = assoc.plot_of[i];
    }
    check_eo_against_radar(t, hit, gating.near_outside[i] != 0);
    expire_held(t, scan.t_ns);
    confirm(t, hit, res);
  }
  delete_tracks(gating.predicted, took, used, scan.t_ns, res);
  initiate_tracks(plots, used, res);
  return res;
}

Tracker::ScanPlots Tracker::validate_plots(const RadarScanInput& scan, ScanResult& res) {
  // Validate plots, attach the attitude at their sample time, correct the estimated bias.
  ScanPlots out;
  out.bias = radar_bias();
  out.bias_corrected = cfg_.correct_radar_bias && out.bias.valid;
  const bool correct = out.bias_corrected;
  const BiasEstimate& bias = out.bias;
  out.dets.reserve(scan.plots.size());
  out.frames.reserve(scan.plots.size());
  out.los.reserve(scan.plots.size());
  int64_t max_dt = 0;
  for (const RadarPlotInput& p : scan.plots) {
    std::string cls;
    if (Status s = validate_plot(p, cfg_.min_range_m, cfg_.max_range_m, &cls); !s) {
      reject("plot_" + cls);
      ++res.plots_rejected;
      continue;
    }
    Attitude att;
    if (!nav_.attitude_at(p.t_ns, att)) {
      reject("plot_no_nav");
      ++res.plots_rejected;
      continue;
    }
    const double az = correct ? core::wrap_pi(p.azimuth_rad - bias.azimuth_rad) : p.azimuth_rad;
    const double el = correct ? p.elevation_rad - bias.elevation_rad : p.elevation_rad;
    out.dets.push_back(make_radar_detection(p.t_ns, p.range_m, az, el, p.range_sigma_m, p.azimuth_sigma_rad,
                                            p.elevation_sigma_rad, p.plot_id));
    if (cfg_.fuse_range_rate && std::isfinite(p.range_rate_mps)) {
      out.dets.back().range_rate_mps = p.range_rate_mps;
      out.dets.back().range_rate_var = p.range_rate_sigma_mps * p.range_rate_sigma_mps;
    }
    out.frames.emplace_back(att);
    out.los.push_back(out.frames.back().c.transpose() * core::los_unit(az, el));
    max_dt = std::max<int64_t>(max_dt, std::abs(p.t_ns - scan.t_ns));
    out.max_ang_var = std::max(out.max_ang_var, p.azimuth_sigma_rad * p.azimuth_sigma_rad +
                                                    p.elevation_sigma_rad * p.elevation_sigma_rad +
                                                    att.sigma_rad.squaredNorm());
  }
  out.max_dt_s = core::ns_to_s(max_dt);
  res.plots_valid = out.dets.size();
  return out;
}

Tracker::Gating Tracker::predict_and_gate(const ScanPlots& plots, int64_t scan_ns, ScanResult& res) const {
  // Two cheap conservative pre-gates from the prediction at the scan time select the
  // candidates: a range band over the range-sorted plots, then a cone about the predicted
  // line of sight; only the candidates get the exact chi-square gate at their own time.
  // Cone: any sub-vector of the innovation obeys nu_s^T S_s^-1 nu_s <= d2 <= gamma, so the
  // tangent-plane angle w = (d_az cos el, d_el) satisfies |w|^2 <= gamma tr(D S D) <=
  // gamma (tr P_pos / r^2 + sigma_az^2 + sigma_el^2 + |sigma_att|^2) (a rotation by delta
  // moves a line of sight by at most |delta|). The cone uses 1.5 times that angle, plus the
  // motion over the plots' time spread, so it never refuses a pair the gate would take.
  const std::vector<Detection>& dets = plots.dets;
  std::vector<int> by_range(dets.size());
  std::iota(by_range.begin(), by_range.end(), 0);
  std::sort(by_range.begin(), by_range.end(), [&](int a, int b) { return dets[std::size_t(a)].z(0) < dets[std::size_t(b)].z(0); });
  std::vector<double> sorted_range(dets.size());
  double max_rr = 0;
  for (std::size_t k = 0; k < by_range.size(); ++k) {
    sorted_range[k] = dets[std::size_t(by_range[k])].z(0);
    max_rr = std::max(max_rr, dets[std::size_t(by_range[k])].R(0, 0));
  }
  const double gamma = gate_.threshold(3), k_gate = std::sqrt(gamma);
  Gating g;
  g.pairs.reserve(2 * tracks_.size());
  g.innovations.reserve(2 * tracks_.size());
  g.predicted.resize(tracks_.size());
  g.near_outside.assign(tracks_.size(), 0);
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const TrackData& t = tracks_[i];
    const GaussianState& s = t.filter.state();
    const GaussianState& ps = g.predicted[i] = t.filter.predicted(scan_ns, imm_, nav_);
    const Vec3 p = ps.position();
    const double r = p.norm();
    if (!(r > 0)) continue;
    const Vec3 u = p / r;
    const Mat3 ppos = ps.P.topLeftCorner<3, 3>();
    const double var_r = u.dot(ppos * u) + max_rr;
    const double speed = ps.velocity().norm() + 3.0 * std::sqrt(ps.P.block<3, 3>(3, 3).trace());
    const double motion = speed * plots.max_dt_s + 1.0;
    const double band = k_gate * std::sqrt(var_r) + motion;
    const double cone = r > 2 * motion
                            ? 1.5 * std::sqrt(gamma * (ppos.trace() / (r * r) + plots.max_ang_var)) + motion / (r - motion)
                            : core::kPi;
    const double cos_cone = cone < core::kPi ? std::cos(cone) : -2.0;
    auto lo = std::lower_bound(sorted_range.begin(), sorted_range.end(), r - band);
    auto hi = std::upper_bound(sorted_range.begin(), sorted_range.end(), r + band);
    for (auto it = lo; it != hi; ++it) {
      const int j = by_range[std::size_t(it - sorted_range.begin())];
      if (plots.los[std::size_t(j)].dot(u) < cos_cone) continue;
      ++res.candidates;
      const Detection& d = dets[std::size_t(j)];
      Innovation inn = (d.t_ns == ps.t_ns && d.t_ns >= s.t_ns)
                           ? Updater::innovate(ps, d, plots.frames[std::size_t(j)])
                           : t.filter.innovate(d, imm_, nav_, plots.frames[std::size_t(j)]);
      if (!gate_.accepts(inn)) {
        g.near_outside[i] = 1;
        continue;
      }
      const double logdet = std::log(inn.S.determinant());
      g.pairs.push_back({int(i), j, inn.d2 + logdet});
      g.innovations.push_back(std::move(inn));
    }
  }
  res.gated = g.pairs.size();
  return g;
}

Tracker::Association Tracker::associate(const Gating& g, std::size_t n_plots) const {
  // Global nearest neighbour over the gated pairs.
  Association a;
  a.plot_of = associate_gnn(g.pairs, int(tracks_.size()), int(n_plots));
  a.pair_of.assign(tracks_.size(), -1);
  for (std::size_t k = 0; k < g.pairs.size(); ++k)
    if (a.plot_of[std::size_t(g.pairs[k].track)] == g.pairs[k].plot) a.pair_of[std::size_t(g.pairs[k].track)] = int(k);
  return a;
}

Tracker::ScoreTerms Tracker::score_terms(const Association& a, std::size_t n_plots) {
  // Clutter density for the track score: the plots no firm track took, over the surveillance
  // volume in radar measurement space (range x azimuth x elevation), averaged over scans.
  const double volume = (cfg_.max_range_m - cfg_.min_range_m) * 2 * core::deg_to_rad(cfg_.surveillance_azimuth_deg) *
                        2 * core::deg_to_rad(cfg_.surveillance_elevation_deg);
  std::size_t taken = 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (a.plot_of[i] >= 0 && tracks_[i].status != TrackStatus::Tentative) ++taken;
  const double lambda_scan = double(n_plots - std::min(taken, n_plots)) / volume;
  clutter_density_ = counters_.scans <= 1 ? lambda_scan
                                          : clutter_density_ + (lambda_scan - clutter_density_) / cfg_.clutter_smoothing_scans;
  const double lambda = std::max(clutter_density_, cfg_.clutter_min_plots_per_scan / volume);
  counters_.clutter_density = lambda;
  const double pd = cfg_.detection_probability;
  ScoreTerms s;
  s.miss = std::log(1 - pd * gate_.probability());
  s.hit0 = std::log(pd) - std::log(lambda) - 1.5 * std::log(2 * core::kPi);
  return s;
}

bool Tracker::update_track(TrackData& t, std::size_t i, const ScanPlots& plots, const Gating& g,
                           const Association& a, const ScoreTerms& terms, ScanResult& res) {
  // Update with the assigned plot (if the filter takes it), score the hit or the miss, and
  // feed the radar-minus-EO residual to the bias estimate.
  const int j = a.plot_of[i];
  if (j < 0) {
    t.score += terms.miss;
    return false;
  }
  const Detection& d = plots.dets[std::size_t(j)];
  const Innovation& inn = g.innovations[std::size_t(a.pair_of[i])];
  if (!t.filter.fuse_gated(d, inn, g.predicted[i], imm_, nav_)) {
    t.score += terms.miss;
    return false;
  }
  ++res.associated;
  ++counters_.plots_associated;
  ++t.radar_updates;
  t.last_radar_ns = std::max(t.last_radar_ns, d.t_ns);
  t.score += terms.hit0 - 0.5 * inn.d2 - 0.5 * std::log(inn.S.determinant());
  // Radar-minus-EO residual: the prediction of a track fused with recent EO answers
  // carries the EO angles; the raw plot angles differ from it by the radar bias.
  if (cfg_.estimate_radar_bias && t.eo_updates >= uint32_t(cfg_.bias_min_eo_updates) && t.last_eo_ns > 0 &&
      std::abs(d.t_ns - t.last_eo_ns) <= core::s_to_ns(cfg_.bias_max_eo_age_s)) {
    const bool c = plots.bias_corrected;
    bias_az_.add(inn.nu(1) + (c ? plots.bias.azimuth_rad : 0.0));
    bias_el_.add(inn.nu(2) + (c ? plots.bias.elevation_rad : 0.0));
  }
  return true;
}

void Tracker::check_eo_against_radar(TrackData& t, bool hit, bool near_outside) {
  // Reverse EO check: radar plots near a track fused with EO keep falling outside its gate.
  if (hit) {
    t.radar_outside_scans = 0;
    t.eo_blocked = false;
  } else if (near_outside && t.eo_fused_since_scan) {
    ++t.radar_outside_scans;
  }
  if (cfg_.eo_unlock_radar_scans > 0 && int(t.radar_outside_scans) >= cfg_.eo_unlock_radar_scans && !t.eo_blocked) {
    t.eo_blocked = true;
    t.held_valid = false;
    ++counters_.eo_lock_dropped;
  }
  t.eo_fused_since_scan = 0;
}

void Tracker::confirm(TrackData& t, bool hit, ScanResult& res) {
  // The M-of-N window; tentative -> firm at M hits with a plausible velocity and the score;
  // firm <-> coasting by this scan's hit.
  t.window.push_back(hit);
  while (int(t.window.size()) > cfg_.confirm_window_scans) t.window.pop_front();
  t.consecutive_misses = hit ? 0 : t.consecutive_misses + 1;
  const int hits = int(std::count(t.window.begin(), t.window.end(), true));
  if (t.status == TrackStatus::Tentative && hits >= cfg_.confirm_hits) {
    if (!plausible(t)) {
      ++counters_.confirm_implausible;
    } else if (!cfg_.use_track_score || t.score >= cfg_.confirm_min_score) {
      t.status = TrackStatus::Firm;
      ++counters_.tracks_confirmed;
      ++res.confirmed;
    } else {
      ++counters_.confirm_deferred;
    }
  } else if (t.status != TrackStatus::Tentative) {
    t.status = t.consecutive_misses == 0 ? TrackStatus::Firm : TrackStatus::Coasting;
  }
}

void Tracker::delete_tracks(const std::vector<GaussianState>& predicted, const std::vector<int>& took,
                            std::vector<char>& used, int64_t scan_ns, ScanResult& res) {
  // Tentative tracks that can no longer make M of N; firm tracks after too many misses or when
  // the predicted position uncertainty has grown too large. A track that missed this scan
  // still has the state it was gated with, so its prediction is reused.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    TrackData& t = tracks_[i];
    bool drop = false;
    const int hits = int(std::count(t.window.begin(), t.window.end(), true));
    if (t.status == TrackStatus::Tentative) {
      drop = int(t.window.size()) >= cfg_.confirm_window_scans && hits < cfg_.confirm_hits;
    } else if (int(t.consecutive_misses) >= cfg_.max_misses_firm) {
      drop = true;
    }
    if (!drop && t.consecutive_misses > 0) {
      const Mat3 pp = predicted[i].P.topLeftCorner<3, 3>();
      const double lim = cfg_.max_position_sigma_m * cfg_.max_position_sigma_m;
      // The largest eigenvalue is at most the trace: solve only when the trace could exceed.
      drop = pp.trace() > lim && pp.selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff() > lim;
    }
    if (drop && t.status == TrackStatus::Tentative && i < took.size() && took[i] >= 0) {
      // A tentative track that fails its window in the scan it took a plot: the plot starts
      // a new track (initiate_tracks) instead of dying with it.
      used[std::size_t(took[i])] = 0;
      ++counters_.plots_released;
    }
    if (drop) {
      TrackReport r = make_report(t, std::max(scan_ns, t.filter.state().t_ns));
      r.status = TrackStatus::Deleted;
      deleted_.push_back(r);
      ++counters_.tracks_deleted;
      ++res.deleted;
    } else {
      if (kept != i) tracks_[kept] = std::move(t);
      ++kept;
    }
  }
  tracks_.erase(tracks_.begin() + std::ptrdiff_t(kept), tracks_.end());
}

void Tracker::initiate_tracks(const ScanPlots& plots, const std::vector<char>& used, ScanResult& res) {
  // Tentative tracks on the plots no track took.
  for (std::size_t j = 0; j < plots.dets.size(); ++j)
    if (!used[j]) {
      initiate(plots.dets[j], plots.frames[j].att);
      ++res.initiated;
    }
}

bool Tracker::plausible(const TrackData& t) const {
  // The intruder's own velocity (relative plus own-ship) must be one an aircraft can fly: a
  // confirmation on a velocity made of one plot far off the others (an elevation error of 3
  // sigma at 5 km over two scans is a 50 m/s climb) is deferred until more plots correct it.
  const GaussianState& s = t.filter.state();
  Vec3 own_p, own_v;
  if (!nav_.ownship_at(s.t_ns, own_p, own_v)) return true;  // no own-ship velocity: no test
  const Vec3 v = s.velocity() + own_v;
  return v.head<2>().norm() <= cfg_.confirm_max_speed_mps && std::abs(v.z()) <= cfg_.confirm_max_vertical_speed_mps;
}

bool Tracker::eo_locked(const TrackData& t, int64_t t_ns, const GaussianState& prior, const AttitudeFrame& f) const {
  if (!cfg_.eo_acquisition) return true;
  if (t.eo_updates == 0 || t.last_eo_ns <= 0 || std::abs(t_ns - t.last_eo_ns) > core::s_to_ns(cfg_.eo_lock_timeout_s))
    return false;
  const Mat3 j = core::rae_jacobian(f.c * prior.position()) * f.c;  // d (range, az, el) / d p
  const Eigen::Matrix<double, 2, 3> h = j.bottomRows<2>();
  const Eigen::Matrix2d c = h * prior.P.topLeftCorner<3, 3>() * h.transpose();
  const double lim = core::deg_to_rad(cfg_.eo_lock_max_sigma_deg);
  return c.diagonal().maxCoeff() <= lim * lim;
}

void Tracker::expire_held(TrackData& t, int64_t t_ns) {
  if (t.held_valid && t_ns - t.held.t_ns > core::s_to_ns(cfg_.eo_corroboration_window_s)) {
    t.held_valid = false;
    ++counters_.eo_uncorroborated;
    reject("eo_uncorroborated");
  }
}

Status Tracker::fuse_eo_detection(TrackData& t, const Detection& d, const GatedEo* gated) {
  // Already gated by the caller: fuse its innovation instead of computing it again.
  Status s = gated ? t.filter.fuse_gated(d, gated->inn, gated->prior, imm_, nav_)
                   : t.filter.fuse(d, imm_, nav_, &gate_);
  if (!s) {
    if (s.reason.rfind("outside the gate", 0) == 0) {
      ++counters_.eo_outside_gate;
      reject("eo_gate");
    } else {
      reject("eo_filter");
    }
    s.reason = "eo: " + s.reason;
    return s;
  }
  ++counters_.eo_fused;
  ++t.eo_updates;
  t.last_eo_ns = std::max(t.last_eo_ns, d.t_ns);
  t.eo_fused_since_scan = 1;
  return s;
}

Status Tracker::process_eo(const EoAnswerInput& eo) {
  ++counters_.eo_received;
  std::string cls;
  if (Status s = validate_eo(eo, &cls); !s) {
    reject("eo_" + cls);
    return s;
  }
  if (!cfg_.fuse_eo) {
    reject("eo_disabled");
    return Status::bad("eo fusion disabled by configuration");
  }
  TrackData* t = find(eo.track_id);
  if (!t) {
    reject("eo_unknown_track");
    return Status::bad("eo: track " + std::to_string(eo.track_id) + " does not exist (deleted?)");
  }
  const Detection d = make_eo_detection(eo.t_ns, eo.azimuth_rad, eo.elevation_rad, eo.covariance_rad2, eo.track_id,
                                        eo.request_id);
  if (!cfg_.eo_acquisition) return fuse_eo_detection(*t, d);
  if (t->eo_blocked) {
    reject("eo_radar_disagrees");
    return Status::bad("eo: refused until a radar plot is associated again (radar plots fell outside the gate of "
                       "the EO-locked track)");
  }
  // Gate first (a false alarm outside the gate is refused at once, held or not).
  GaussianState prior;
  if (Status s = t->filter.prior_at(d.t_ns, imm_, nav_, prior); !s) {
    reject("eo_filter");
    return Status::bad("eo: " + s.reason);
  }
  Attitude att;
  if (Status s = nav_.attitude_at(d.t_ns, att); !s) {
    reject("eo_filter");
    return Status::bad("eo: " + s.reason);
  }
  const AttitudeFrame f(att);
  const Innovation inn = Updater::innovate(prior, d, f);
  if (!inn.valid) {
    reject("eo_filter");
    return Status::bad("eo: " + inn.reason);
  }
  if (!gate_.accepts(inn)) {
    ++counters_.eo_outside_gate;
    reject("eo_gate");
    std::ostringstream os;
    os << "eo: outside the gate (d2 " << inn.d2 << " > " << gate_.threshold(2) << ")";
    return Status::bad(os.str());
  }
  if (eo_locked(*t, d.t_ns, prior, f)) {
    const GatedEo gated{prior, inn};
    return fuse_eo_detection(*t, d, &gated);
  }

  // No EO lock: corroborate with the held answer, or hold this one.
  expire_held(*t, d.t_ns);
  if (t->held_valid && t->held.t_ns <= d.t_ns + core::s_to_ns(cfg_.eo_corroboration_window_s)) {
    // Residual of each answer against the track's prediction at its own time: a true pair
    // differs by the noise and the unknown angle rate only, a false fix by its offset.
    const Innovation held = t->filter.innovate(t->held, imm_, nav_);
    if (held.valid) {
      const double dt = core::ns_to_s(std::abs(d.t_ns - t->held.t_ns));
      const double rate = core::deg_to_rad(cfg_.eo_corroboration_rate_dps) * dt;
      const Eigen::Vector2d diff(core::wrap_pi(inn.nu(0) - held.nu(0)), inn.nu(1) - held.nu(1));
      const Eigen::Matrix2d c = d.R + t->held.R + Eigen::Matrix2d::Identity() * (rate * rate);
      const double d2 = diff.dot(c.llt().solve(diff));
      if (d2 <= core::chi2_quantile(cfg_.eo_corroboration_probability, 2)) {
        const Detection first = t->held;
        t->held_valid = false;
        ++counters_.eo_corroborated;
        // Both, in time order (a late one goes through the out-of-sequence path).
        const Detection& a = first.t_ns <= d.t_ns ? first : d;
        const Detection& b = first.t_ns <= d.t_ns ? d : first;
        const Status sa = fuse_eo_detection(*t, a);
        const Status sb = fuse_eo_detection(*t, b);
        return &b == &d ? sb : (sa ? sa : sb);
      }
    }
    t->held_valid = false;
    ++counters_.eo_uncorroborated;
    reject("eo_uncorroborated");
  }
  t->held = d;
  t->held_valid = true;
  ++counters_.eo_held;
  // Not refused: ok, with the reason saying it is held (counters().eo_held / eo_fused count exactly).
  return Status{true, "eo: held for corroboration (track has no EO lock)"};
}

void Tracker::frame_at(int64_t t_ns, AttitudeFrame& f) const {
  Attitude att;
  if (!nav_.attitude_at(t_ns, att) && !nav_.empty()) nav_.attitude_at(nav_.newest_ns(), att);
  f = AttitudeFrame(att);
}

TrackReport Tracker::make_report(const TrackData& t, int64_t t_ns, const AttitudeFrame* frame_at_t) const {
  TrackReport r;
  r.id = t.id;
  r.status = t.status;
  r.sensors = uint8_t((t.radar_updates ? uint8_t(Sensor::Radar) : 0) | (t.eo_updates ? uint8_t(Sensor::Eo) : 0));
  const ImmState& pr = t.filter.predicted_imm(t_ns, imm_, nav_);
  r.state = pr.combined;
  r.mode_probability = pr.mu;
  AttitudeFrame own;
  const AttitudeFrame* f = frame_at_t;
  if (!f || r.state.t_ns != t_ns) {
    frame_at(r.state.t_ns, own);
    f = &own;
  }
  set_line_of_sight(r, *f);
  r.last_radar_ns = t.last_radar_ns;
  r.last_eo_ns = t.last_eo_ns;
  r.created_ns = t.created_ns;
  r.radar_updates = t.radar_updates;
  r.eo_updates = t.eo_updates;
  r.consecutive_misses = t.consecutive_misses;
  r.score = t.score;
  r.eo_locked = !t.eo_blocked && t.eo_updates > 0 && eo_locked(t, r.state.t_ns, r.state, *f);
  // The state is the intruder seen through the navigation attitude: against the truth it also
  // carries the heading's correlated error (heading_white_sigma_deg; none without the split).
  Vec3 corr;
  if (nav_.splits_attitude_sigma() && nav_.correlated_attitude_sigma_at(r.state.t_ns, corr)) add_attitude_error(r.state, *f, corr);
  return r;
}

std::vector<TrackReport> Tracker::report(int64_t t_ns) {
  std::vector<TrackReport> out;
  out.reserve(tracks_.size() + deleted_.size());
  AttitudeFrame f;
  frame_at(t_ns, f);
  for (const auto& t : tracks_) out.push_back(make_report(t, t_ns, &f));
  for (auto& d : deleted_) out.push_back(std::move(d));
  deleted_.clear();
  return out;
}

std::vector<EoCue> Tracker::eo_cues(int64_t t_ns) {
  std::vector<EoCue> out;
  const int64_t period = core::s_to_ns(1.0 / cfg_.eo_request_rate_hz);
  const int64_t slack = period / 20;  // tolerate 5 % scheduling jitter
  AttitudeFrame f;
  frame_at(t_ns, f);
  for (auto& t : tracks_) {
    if (t.status != TrackStatus::Firm && t.status != TrackStatus::Coasting) continue;
    if (t.last_cue_ns != 0 && t_ns - t.last_cue_ns < period - slack) continue;
    const TrackReport r = make_report(t, t_ns, &f);
    EoCue c;
    c.request_id = next_request_++;
    c.track_id = t.id;
    c.t_ns = r.state.t_ns;
    c.range_m = r.range_m;
    c.azimuth_rad = r.azimuth_rad;
    c.elevation_rad = r.elevation_rad;
    c.range_sigma_m = r.range_sigma_m;
    c.azimuth_sigma_rad = r.azimuth_sigma_rad;
    c.elevation_sigma_rad = r.elevation_sigma_rad;
    t.last_cue_ns = t_ns;
    out.push_back(c);
  }
  return out;
}

BiasEstimate Tracker::radar_bias() const {
  BiasEstimate b;
  b.samples = bias_az_.count();
  if (b.samples == 0) return b;
  b.azimuth_rad = bias_az_.mean();
  b.elevation_rad = bias_el_.mean();
  const double n = double(b.samples);
  b.azimuth_sigma_rad = b.samples > 1 ? bias_az_.stddev() / std::sqrt(n) : core::kPi;
  b.elevation_sigma_rad = b.samples > 1 ? bias_el_.stddev() / std::sqrt(n) : core::kPi;
  b.valid = int(b.samples) >= cfg_.bias_min_samples;
  return b;
}

}  // namespace dsaa::tracking
