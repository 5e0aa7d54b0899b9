#include "dsaa/evaluation/metrics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "dsaa/core/stats.hpp"
#include "dsaa/core/units.hpp"

namespace dsaa::evaluation {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite(const Kinematics& k) {
  return k.position_ned_m.allFinite() && k.velocity_ned_mps.allFinite() && std::isfinite(k.heading_rad) &&
         std::isfinite(k.pitch_rad) && std::isfinite(k.roll_rad);
}

Kinematics lerp(const Kinematics& a, const Kinematics& b, double f) {
  Kinematics k;
  k.position_ned_m = a.position_ned_m + f * (b.position_ned_m - a.position_ned_m);
  k.velocity_ned_mps = a.velocity_ned_mps + f * (b.velocity_ned_mps - a.velocity_ned_mps);
  k.heading_rad = a.heading_rad + f * core::angle_diff(b.heading_rad, a.heading_rad);
  k.pitch_rad = a.pitch_rad + f * (b.pitch_rad - a.pitch_rad);
  k.roll_rad = a.roll_rad + f * core::angle_diff(b.roll_rad, a.roll_rad);
  return k;
}

Los make_los(const Kinematics& own, const Kinematics& intr) {
  Los l;
  l.rel_position_ned_m = intr.position_ned_m - own.position_ned_m;
  l.rel_velocity_ned_mps = intr.velocity_ned_mps - own.velocity_ned_mps;
  const core::Vec3 brf = core::m321(own.heading_rad, own.pitch_rad, own.roll_rad) * l.rel_position_ned_m;
  const auto rae = core::cartesian_to_rae(brf);
  l.range_m = rae.range_m;
  l.azimuth_rad = rae.azimuth_rad;
  l.elevation_rad = rae.elevation_rad;
  return l;
}
}  // namespace

TruthTrack::TruthTrack(std::vector<TruthFrame> frames) {
  for (auto& f : frames) {
    if (!std::isfinite(f.t_s) || !finite(f.ownship)) continue;
    for (auto it = f.intruders.begin(); it != f.intruders.end();) it = finite(it->second) ? std::next(it) : f.intruders.erase(it);
    frames_.push_back(std::move(f));
  }
  std::stable_sort(frames_.begin(), frames_.end(), [](const TruthFrame& a, const TruthFrame& b) { return a.t_s < b.t_s; });
}

double TruthTrack::t_begin() const { return frames_.empty() ? kNaN : frames_.front().t_s; }
double TruthTrack::t_end() const { return frames_.empty() ? kNaN : frames_.back().t_s; }

std::vector<uint32_t> TruthTrack::intruder_ids() const {
  std::vector<uint32_t> ids;
  for (const auto& f : frames_)
    for (const auto& [id, k] : f.intruders)
      if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::optional<Los> TruthTrack::los(uint32_t id, double t_s) const {
  if (frames_.empty() || !std::isfinite(t_s) || t_s < frames_.front().t_s || t_s > frames_.back().t_s) return std::nullopt;
  auto hi = std::lower_bound(frames_.begin(), frames_.end(), t_s, [](const TruthFrame& f, double t) { return f.t_s < t; });
  if (hi == frames_.end()) hi = std::prev(frames_.end());
  auto lo = hi == frames_.begin() ? hi : std::prev(hi);
  if (hi->t_s == t_s) lo = hi;
  const auto ia = lo->intruders.find(id), ib = hi->intruders.find(id);
  if (ia == lo->intruders.end() || ib == hi->intruders.end()) return std::nullopt;
  const double span = hi->t_s - lo->t_s;
  const double f = span > 0 ? (t_s - lo->t_s) / span : 0.0;
  return make_los(lerp(lo->ownship, hi->ownship, f), lerp(ia->second, ib->second, f));
}

std::optional<std::pair<uint32_t, double>> TruthTrack::nearest_intruder(double t_s, double az, double el) const {
  std::optional<std::pair<uint32_t, double>> best;
  for (uint32_t id : intruder_ids()) {
    const auto l = los(id, t_s);
    if (!l) continue;
    const double d = angular_distance(az, el, l->azimuth_rad, l->elevation_rad);
    if (!best || d < best->second) best = std::make_pair(id, d);
  }
  return best;
}

double angular_distance(double az1, double el1, double az2, double el2) {
  const core::Vec3 a = core::los_unit(az1, el1), b = core::los_unit(az2, el2);
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

ErrorStats error_stats(const std::vector<double>& e) {
  ErrorStats s;
  core::RunningStats rs;
  double sq = 0;
  for (double x : e) {
    if (!std::isfinite(x)) continue;
    rs.add(x);
    sq += x * x;
    s.max_abs = std::max(s.max_abs, std::abs(x));
  }
  s.n = rs.count();
  if (s.n == 0) return s;
  s.mean = rs.mean();
  s.std = rs.stddev();
  s.rms = std::sqrt(sq / static_cast<double>(s.n));
  return s;
}

AngleErrors angle_errors(const std::vector<AngleSample>& s) {
  std::vector<double> az, el;
  for (const auto& a : s) {
    az.push_back(core::angle_diff(a.azimuth_rad, a.truth_azimuth_rad));
    el.push_back(a.elevation_rad - a.truth_elevation_rad);
  }
  return {error_stats(az), error_stats(el)};
}

const char* to_string(EoOutcome o) {
  switch (o) {
    case EoOutcome::Correct: return "correct";
    case EoOutcome::Missed: return "missed";
    case EoOutcome::FalseAlarm: return "false_alarm";
    case EoOutcome::NotScored: return "not_scored";
    case EoOutcome::Unanswered: return "unanswered";
  }
  return "?";
}

namespace {
double pct(size_t k, size_t n) { return n ? 100.0 * static_cast<double>(k) / static_cast<double>(n) : kNaN; }
}  // namespace
double EoScore::correct_pct() const { return pct(correct, correct + missed + false_alarms); }
double EoScore::missed_pct() const { return pct(missed, correct + missed + false_alarms); }
double EoScore::false_alarm_pct() const { return pct(false_alarms, correct + missed + false_alarms); }

EoScore score_eo(const std::vector<EoRequestSample>& requests, const std::vector<EoAnswerSample>& answers,
                 const TruthTrack& truth, const EoScoreOptions& opts) {
  std::map<uint64_t, const EoAnswerSample*> by_id;
  for (const auto& a : answers) by_id.emplace(a.request_id, &a);  // the first answer counts
  EoScore sc;
  for (const auto& rq : requests) {
    EoScoredAnswer s;
    s.request = rq;
    s.error_rad = kNaN;
    auto it = by_id.find(rq.request_id);
    if (it == by_id.end()) {
      s.outcome = EoOutcome::Unanswered;
      ++sc.unanswered;
      sc.answers.push_back(s);
      continue;
    }
    s.answer = *it->second;
    const auto& a = *it->second;
    // Truth at the frame time when it lies on the truth time base, else at the cue's time.
    const double t = (std::isfinite(a.t_s) && a.t_s >= truth.t_begin() && a.t_s <= truth.t_end()) ? a.t_s : rq.t_s;
    const auto cued = truth.nearest_intruder(rq.t_s, rq.azimuth_rad, rq.elevation_rad);
    const bool real_cue = cued && cued->second <= opts.cue_gate_rad;
    if (real_cue) {
      s.intruder = cued->first;
      s.truth = truth.los(cued->first, t);
    }
    if (!a.scoreable) {
      s.outcome = EoOutcome::NotScored;
      ++sc.not_scored;
    } else if (a.detected) {
      if (s.truth) s.error_rad = angular_distance(a.azimuth_rad, a.elevation_rad, s.truth->azimuth_rad, s.truth->elevation_rad);
      if (s.truth && s.error_rad <= opts.tolerance_rad) {
        s.outcome = EoOutcome::Correct;
        ++sc.correct;
        sc.correct_angles.push_back({t, a.azimuth_rad, a.elevation_rad, s.truth->azimuth_rad, s.truth->elevation_rad, s.truth->range_m});
        if (!sc.first_detection_time_s || t < *sc.first_detection_time_s) {
          sc.first_detection_time_s = t;
          sc.first_detection_range_m = s.truth->range_m;
        }
      } else {
        s.outcome = EoOutcome::FalseAlarm;
        ++sc.false_alarms;
      }
    } else if (s.truth) {
      s.outcome = EoOutcome::Missed;
      ++sc.missed;
    } else {
      s.outcome = EoOutcome::NotScored;  // a clutter cue left unanswered: nothing to find
      ++sc.not_scored;
    }
    sc.answers.push_back(s);
  }
  return sc;
}

LatencyStats latency_stats(const std::vector<double>& v) {
  LatencyStats s;
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x)) f.push_back(x);
  s.n = f.size();
  if (f.empty()) return s;
  s.p50 = core::percentile(f, 50);
  s.p90 = core::percentile(f, 90);
  s.p99 = core::percentile(f, 99);
  s.max = *std::max_element(f.begin(), f.end());
  double sum = 0;
  for (double x : f) sum += x;
  s.mean = sum / static_cast<double>(f.size());
  return s;
}

Histogram histogram(const std::vector<double>& v, double lo, double bin_width, size_t bins) {
  Histogram h;
  h.lo = lo;
  h.bin_width = bin_width;
  h.counts.assign(bins, 0);
  if (bins == 0 || !(bin_width > 0)) return h;
  for (double x : v) {
    if (!std::isfinite(x) || x < lo) continue;
    size_t i = static_cast<size_t>((x - lo) / bin_width);
    h.counts[std::min(i, bins - 1)]++;
  }
  return h;
}

ServedFrameStats served_frame_stats(const std::vector<ServedFrame>& frames) {
  ServedFrameStats s;
  s.frames = frames.size();
  for (size_t i = 1; i < frames.size(); ++i) {
    if (frames[i].render_index == frames[i - 1].render_index) ++s.repeated;
    if (frames[i].frame_id > frames[i - 1].frame_id + 1) s.skipped += frames[i].frame_id - frames[i - 1].frame_id - 1;
  }
  return s;
}

RadarAssociation associate_radar(const std::vector<RadarPlotSample>& plots, const TruthTrack& truth, double range_gate_m,
                                 double angle_gate_rad) {
  RadarAssociation r;
  for (const auto& p : plots) {
    std::optional<Los> best;
    double best_d = 0;
    for (uint32_t id : truth.intruder_ids()) {
      const auto l = truth.los(id, p.t_s);
      if (!l) continue;
      const double d = angular_distance(p.azimuth_rad, p.elevation_rad, l->azimuth_rad, l->elevation_rad);
      if (std::abs(p.range_m - l->range_m) <= range_gate_m && d <= angle_gate_rad && (!best || d < best_d)) {
        best = l;
        best_d = d;
      }
    }
    if (best)
      r.useful.push_back({p.t_s, p.azimuth_rad, p.elevation_rad, best->azimuth_rad, best->elevation_rad, best->range_m, p.range_m});
    else
      ++r.clutter;
  }
  return r;
}

double nees6(const double err[6], const double cov[36]) {
  using Cov = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
  return core::nees(Eigen::Matrix<double, 6, 1>(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(err)),
                    Eigen::Matrix<double, 6, 6>(Eigen::Map<const Cov>(cov)));
}

std::map<uint32_t, uint32_t> track_to_intruder(const std::vector<TrackSample>& tracks, const TruthTrack& truth, double gate_m) {
  std::map<uint32_t, std::map<uint32_t, std::pair<double, int>>> acc;  // track -> intruder -> (sum dist, n)
  for (const auto& t : tracks) {
    const core::Vec3 p(t.state_ned[0], t.state_ned[1], t.state_ned[2]);
    for (uint32_t id : truth.intruder_ids()) {
      const auto l = truth.los(id, t.t_s);
      if (!l) continue;
      auto& a = acc[t.track_id][id];
      a.first += (p - l->rel_position_ned_m).norm();
      a.second += 1;
    }
  }
  std::map<uint32_t, uint32_t> out;
  for (const auto& [tid, m] : acc) {
    double best = gate_m;
    for (const auto& [id, a] : m) {
      const double mean = a.first / a.second;
      if (mean <= best) {
        best = mean;
        out[tid] = id;
      }
    }
  }
  return out;
}

namespace {
bool eo_aided(const TrackSample& t, double window_s) { return std::isfinite(t.last_eo_s) && t.t_s - t.last_eo_s <= window_s; }

// |p - p_true| and |v - v_true| of a track sample against the intruder's relative state.
std::pair<double, double> state_errors(const TrackSample& t, const Los& l) {
  double p2 = 0, v2 = 0;
  for (int i = 0; i < 3; ++i) {
    p2 += std::pow(t.state_ned[i] - l.rel_position_ned_m(i), 2);
    v2 += std::pow(t.state_ned[i + 3] - l.rel_velocity_ned_mps(i), 2);
  }
  return {std::sqrt(p2), std::sqrt(v2)};
}
}  // namespace

TrackAccuracy track_accuracy(const std::vector<TrackSample>& tracks, const TruthTrack& truth, double gate_m,
                             double eo_aided_window_s) {
  TrackAccuracy acc;
  const auto assoc = track_to_intruder(tracks, truth, gate_m);
  std::vector<double> pe, ve, ne, ne_aided;
  for (const auto& t : tracks) {
    if (!t.firm) continue;
    auto it = assoc.find(t.track_id);
    const auto l = it == assoc.end() ? std::nullopt : truth.los(it->second, t.t_s);
    if (!l) {
      ++acc.unassociated;
      continue;
    }
    acc.angles.push_back({t.t_s, t.azimuth_rad, t.elevation_rad, l->azimuth_rad, l->elevation_rad, l->range_m});
    const bool aided = eo_aided(t, eo_aided_window_s);
    if (aided) acc.eo_aided_angles.push_back(acc.angles.back());
    double e[6];
    for (int i = 0; i < 3; ++i) {
      e[i] = t.state_ned[i] - l->rel_position_ned_m(i);
      e[i + 3] = t.state_ned[i + 3] - l->rel_velocity_ned_mps(i);
    }
    pe.push_back(std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
    ve.push_back(std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]));
    ne.push_back(nees6(e, t.covariance_ned));
    if (aided) ne_aided.push_back(ne.back());
  }
  acc.eo_aided_nees = error_stats(ne_aided);
  acc.position_error_m = error_stats(pe);
  acc.velocity_error_mps = error_stats(ve);
  acc.nees = error_stats(ne);
  if (acc.nees.n > 0) {
    // Mean of N NEES values of 6 dof: N * mean ~ chi2(6N) if consistent and independent.
    const double n = static_cast<double>(acc.nees.n);
    acc.nees_lo = core::chi2_quantile(0.025, static_cast<int>(6 * acc.nees.n)) / n;
    acc.nees_hi = core::chi2_quantile(0.975, static_cast<int>(6 * acc.nees.n)) / n;
  }
  return acc;
}

PairedAccuracy eo_aided_against_radar_only(const std::vector<TrackSample>& fused,
                                           const std::vector<TrackSample>& radar_only, const TruthTrack& truth,
                                           double gate_m, double eo_aided_window_s) {
  // The radar-only errors by (intruder, time in ms): the sample closest to the truth.
  const auto assoc_r = track_to_intruder(radar_only, truth, gate_m);
  std::map<std::pair<uint32_t, int64_t>, std::pair<double, double>> radar;
  for (const auto& t : radar_only) {
    if (!t.firm) continue;
    const auto it = assoc_r.find(t.track_id);
    if (it == assoc_r.end()) continue;
    const auto l = truth.los(it->second, t.t_s);
    if (!l) continue;
    const auto e = state_errors(t, *l);
    const auto key = std::make_pair(it->second, std::llround(1e3 * t.t_s));
    const auto have = radar.find(key);
    if (have == radar.end() || e.first < have->second.first) radar[key] = e;
  }
  const auto assoc_f = track_to_intruder(fused, truth, gate_m);
  std::vector<double> fp, fv, rp, rv;
  for (const auto& t : fused) {
    if (!t.firm || !eo_aided(t, eo_aided_window_s)) continue;
    const auto it = assoc_f.find(t.track_id);
    if (it == assoc_f.end()) continue;
    const auto r = radar.find(std::make_pair(it->second, std::llround(1e3 * t.t_s)));
    const auto l = truth.los(it->second, t.t_s);
    if (r == radar.end() || !l) continue;
    const auto e = state_errors(t, *l);
    fp.push_back(e.first);
    fv.push_back(e.second);
    rp.push_back(r->second.first);
    rv.push_back(r->second.second);
  }
  PairedAccuracy out;
  out.pairs = fp.size();
  out.fused_position_m = error_stats(fp);
  out.fused_velocity_mps = error_stats(fv);
  out.radar_only_position_m = error_stats(rp);
  out.radar_only_velocity_mps = error_stats(rv);
  return out;
}

std::vector<TopicGap> topic_gaps(const std::map<std::string, std::vector<double>>& times_s, double end_s, double factor,
                                 double min_gap_s, double max_period_s, std::size_t min_samples) {
  std::vector<TopicGap> out;
  for (const auto& [topic, raw] : times_s) {
    if (raw.size() < min_samples) continue;
    std::vector<double> t = raw;
    std::sort(t.begin(), t.end());
    std::vector<double> d;
    for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
    std::vector<double> sorted = d;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double median = sorted[sorted.size() / 2];
    if (!(median <= max_period_s)) continue;  // an event topic, not a stream
    const double limit = std::max(factor * median, min_gap_s);
    for (std::size_t i = 0; i < d.size(); ++i)
      if (d[i] > limit) out.push_back({topic, t[i], t[i + 1], median, false});
    if (end_s - t.back() > limit) out.push_back({topic, t.back(), end_s, median, true});
  }
  return out;
}

std::optional<Cpa> true_cpa(const TruthTrack& truth, uint32_t intruder) {
  std::optional<Cpa> c;
  double min3 = std::numeric_limits<double>::infinity();
  for (const auto& f : truth.frames()) {
    auto it = f.intruders.find(intruder);
    if (it == f.intruders.end()) continue;
    const core::Vec3 r = it->second.position_ned_m - f.ownship.position_ned_m;
    const double h = std::hypot(r.x(), r.y());
    min3 = std::min(min3, r.norm());
    if (!c || h < c->hmd_m) c = Cpa{f.t_s, h, -r.z(), 0};
  }
  if (c) c->min_3d_m = min3;
  return c;
}

CpaError cpa_error(const std::vector<ThreatSample>& threats, const TruthTrack& truth, const std::map<uint32_t, uint32_t>& track_intruder) {
  std::map<uint32_t, std::optional<Cpa>> cpas;
  std::vector<double> de, te;
  for (const auto& th : threats) {
    auto it = track_intruder.find(th.track_id);
    if (it == track_intruder.end()) continue;
    if (!cpas.count(it->second)) cpas[it->second] = true_cpa(truth, it->second);
    const auto& c = cpas[it->second];
    if (!c || th.t_s > c->t_s || !std::isfinite(th.dcpa_m) || !std::isfinite(th.tcpa_s)) continue;
    de.push_back(th.dcpa_m - c->hmd_m);
    te.push_back(th.t_s + th.tcpa_s - c->t_s);
  }
  CpaError e;
  e.dcpa_error_m = error_stats(de);
  e.tcpa_error_s = error_stats(te);
  e.n = e.dcpa_error_m.n;
  return e;
}

std::vector<AlertStep> alert_timeline(const std::vector<std::pair<double, int>>& s) {
  auto v = s;
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<AlertStep> out;
  for (const auto& [t, lvl] : v)
    if (out.empty() || out.back().level != lvl) out.push_back({t, lvl});
  return out;
}

}  // namespace dsaa::evaluation
