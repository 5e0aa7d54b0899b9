#include "dsaa/avoid/detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace dsaa::avoid {

namespace {
constexpr double kEps = 1e-12;
bool almost_zero(double x) { return std::abs(x) < kEps; }
double sq(double x) { return x * x; }
double det(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
Vec2 hat(const Vec2& v) {
  const double n = v.norm();
  return n > 0 ? Vec2(v / n) : Vec2::Zero();
}
// Root of a t^2 + b t + c (eps = -1 smaller, +1 larger); NaN when none (DAIDALUS Util.root).
double root(double a, double b, double c, int eps) {
  if (a == 0 && b == 0) return std::nan("");
  if (a == 0) return -c / b;
  const double d = b * b - 4 * a * c;
  if (d < 0 && std::abs(d) > 1e-12 * std::max(b * b, std::abs(4 * a * c))) return std::nan("");
  return (-b + eps * std::sqrt(std::max(0.0, d))) / (2 * a);
}
ConflictInterval join(const ConflictInterval& a, const ConflictInterval& b) {
  if (!a.conflict()) return b;
  if (!b.conflict()) return a;
  return {std::min(a.time_in_s, b.time_in_s), std::max(a.time_out_s, b.time_out_s)};
}

// The tangent from the point s to the circle of radius D about the origin (TangentLine.java).
Vec2 tangent_line(const Vec2& s, double d, int eps) {
  const double sq_s = s.squaredNorm(), sq_d = d * d;
  if (std::abs(sq_s - sq_d) < 1e-9 * std::max(1.0, sq_d)) return {eps * s.y(), -eps * s.x()};
  if (sq_s - sq_d < 0) return Vec2::Zero();
  const double alpha = sq_d / sq_s;
  const double beta = d * std::sqrt(sq_s - sq_d) / sq_s;
  const Vec2 q(alpha * s.x() + eps * beta * s.y(), alpha * s.y() - eps * beta * s.x());
  return q - s;
}

// w lies within the cone spanned by v1 and v2.
bool within_cone(const Vec2& v1, const Vec2& v2, const Vec2& w) {
  const double d21 = det(v2, v1);
  return det(w, v1) * d21 >= 0 && det(w, v2) * d21 <= 0;
}

// The most adverse pair of directions of the uncertain position cone (v1, v2) and of the
// uncertain negated velocity cone (w1, w2): a common direction where the cones overlap, else
// the closest pair.
std::pair<Vec2, Vec2> optimal_pair(const Vec2& v1, const Vec2& v2, const Vec2& w1,
                                   const Vec2& w2) {
  auto both = [](const Vec2& a, const Vec2& b) {
    const Vec2 m = hat(a + b);
    return std::make_pair(m, m);
  };
  const bool w1_in_v = within_cone(v1, v2, w1), w2_in_v = within_cone(v1, v2, w2);
  const bool v1_in_w = within_cone(w1, w2, v1), v2_in_w = within_cone(w1, w2, v2);
  if (w1_in_v && w2_in_v) return both(w1, w2);
  if (v1_in_w && v2_in_w) return both(v1, v2);
  if (v1_in_w && w1_in_v) return both(v1, w1);
  if (v1_in_w && w2_in_v) return both(v1, w2);
  if (v2_in_w && w1_in_v) return both(v2, w1);
  if (v2_in_w && w2_in_v) return both(v2, w2);
  const double d11 = v1.dot(w1), d12 = v1.dot(w2), d21 = v2.dot(w1), d22 = v2.dot(w2);
  if (d11 >= d12 && d11 >= d21 && d11 >= d22) return {v1, w1};
  if (d12 >= d11 && d12 >= d21 && d12 >= d22) return {v1, w2};
  if (d21 >= d11 && d21 >= d12 && d21 >= d22) return {v2, w1};
  return {v2, w2};
}

// The relative state on the contour of the uncertain (s, v) that approaches most directly:
// position |s| - s_err, speed |v| + v_err (eps = -1).
std::pair<Vec2, Vec2> adverse_state(const Vec2& s, const Vec2& v, double s_err, double v_err) {
  const Vec2 v1 = hat(tangent_line(s, s_err, -1)), v2 = hat(tangent_line(s, s_err, 1));
  const Vec2 w = -v;
  const Vec2 w1 = hat(tangent_line(w, v_err, -1)), w2 = hat(tangent_line(w, v_err, 1));
  const auto op = optimal_pair(v1, v2, w1, w2);
  return {-op.first * (s.norm() - s_err), op.second * (v.norm() + v_err)};
}

}  // namespace

const char* detector_kind_name(DetectorKind k) {
  switch (k) {
    case DetectorKind::kWcvTcpa: return "WCV_TCPA";
    case DetectorKind::kWcvTaumodSum: return "WCV_TAUMOD_SUM";
    case DetectorKind::kCdCylinder: return "CDCylinder";
    case DetectorKind::kTcas3d: return "TCAS3D";
    default: return "WCV_TAUMOD";
  }
}

namespace {
void check_table(const std::string& name, const WcvTable& t, bool check_hmd) {
  auto check = [&](double x, const char* what) {
    if (!(!std::isnan(x) && x >= 0))
      throw std::invalid_argument("detector '" + name + "': " + what + " must be finite and >= 0");
    if (std::isinf(x) && std::string(what) != "HMD")
      throw std::invalid_argument("detector '" + name + "': " + what + " must be finite and >= 0");
  };
  check(t.dthr_m, "DTHR");
  check(t.hmd_m, "HMD");
  check(t.zthr_m, "ZTHR");
  check(t.tthr_s, "TTHR");
  check(t.tcoa_s, "TCOA");
  if (check_hmd && t.hmd_m > t.dthr_m + 1e-9)
    throw std::invalid_argument("detector '" + name + "': HMD must be <= DTHR");
}
}  // namespace

Detector::Detector(std::string name, DetectorKind kind, const WcvTable& t)
    : name_(std::move(name)), kind_(kind), table_(t) {
  if (kind == DetectorKind::kTcas3d)
    throw std::invalid_argument("detector '" + name_ + "': TCAS3D needs its sensitivity levels");
  check_table(name_, t, true);
}

Detector::Detector(std::string name, std::vector<TcasLevel> levels, bool hmd_filter)
    : name_(std::move(name)), kind_(DetectorKind::kTcas3d), tcas_(std::move(levels)),
      tcas_hmd_filter_(hmd_filter) {
  if (tcas_.empty()) throw std::invalid_argument("detector '" + name_ + "': no TCAS levels");
  for (size_t i = 0; i < tcas_.size(); ++i) {
    if (!hmd_filter) tcas_[i].table.hmd_m = std::numeric_limits<double>::infinity();
    check_table(name_, tcas_[i].table, false);
    if (i > 0 && !(tcas_[i].ceiling_alt_m >= tcas_[i - 1].ceiling_alt_m))
      throw std::invalid_argument("detector '" + name_ + "': TCAS levels must ascend");
  }
  table_ = tcas_[std::min<size_t>(2, tcas_.size() - 1)].table;
}

int Detector::tcas_sensitivity_level(double own_alt_m) const {
  if (std::isnan(own_alt_m)) return static_cast<int>(std::min<size_t>(3, tcas_.size()));
  for (size_t i = 0; i < tcas_.size(); ++i)
    if (own_alt_m < tcas_[i].ceiling_alt_m) return static_cast<int>(i + 1);
  return static_cast<int>(tcas_.size());
}

const WcvTable& Detector::table_at(double own_alt_m) const {
  if (kind_ != DetectorKind::kTcas3d) return table_;
  return tcas_[static_cast<size_t>(tcas_sensitivity_level(own_alt_m) - 1)].table;
}

double Detector::horizontal_tvar(const Vec2& s, const Vec2& v) const {
  const double sdotv = s.dot(v);
  if (kind_ != DetectorKind::kWcvTcpa) {
    if (sdotv < 0) return (table_.dthr_m * table_.dthr_m - s.squaredNorm()) / sdotv;
    return -1;
  }
  if (almost_zero(v.squaredNorm())) return -1;
  return -sdotv / v.squaredNorm();
}

bool Detector::horizontal_wcv(const WcvTable& t, const Vec2& s, const Vec2& v) const {
  if (kind_ == DetectorKind::kCdCylinder) return s.squaredNorm() < sq(t.dthr_m);
  if (s.norm() <= t.dthr_m) return true;
  if (horizontal_dcpa(s, v) <= t.hmd_m) {
    double tvar = -1;
    const double sdotv = s.dot(v);
    if (kind_ == DetectorKind::kWcvTcpa) {
      if (!almost_zero(v.squaredNorm())) tvar = -sdotv / v.squaredNorm();
    } else if (sdotv < 0) {
      tvar = (t.dthr_m * t.dthr_m - s.squaredNorm()) / sdotv;
    }
    return 0 <= tvar && tvar <= t.tthr_s;
  }
  return false;
}

bool Detector::vertical_wcv(const WcvTable& t, double sz, double vz) const {
  if (kind_ == DetectorKind::kCdCylinder) return std::abs(sz) < t.zthr_m;
  if (std::abs(sz) <= t.zthr_m) return true;
  const auto tcoa = time_to_coaltitude(sz, vz);
  return tcoa && *tcoa >= 0 && *tcoa <= t.tcoa_s;
}

bool Detector::violation(const Vec3& s, const Vec3& v, double own_alt_m) const {
  const WcvTable& t = table_at(own_alt_m);
  return horizontal_wcv(t, horiz(s), horiz(v)) && vertical_wcv(t, s.z(), v.z());
}

ConflictInterval Detector::vertical_interval(const WcvTable& tb, double b, double t, double sz,
                                             double vz) const {
  if (almost_zero(vz)) {
    if (std::abs(sz) <= tb.zthr_m) return {b, t};
    return ConflictInterval::empty();
  }
  const double act_h = std::max(tb.zthr_m, std::abs(vz) * tb.tcoa_s);
  const double tentry = theta_h(sz, vz, -1, act_h);
  const double texit = theta_h(sz, vz, +1, tb.zthr_m);
  if (t < tentry || texit < b) return ConflictInterval::empty();
  return {std::max(b, tentry), std::min(t, texit)};
}

ConflictInterval Detector::horizontal_interval(const WcvTable& tb, double t, const Vec2& s,
                                               const Vec2& v) const {
  const double d = tb.dthr_m;
  const double sqs = s.squaredNorm(), sqd = d * d, sqv = v.squaredNorm(), sdotv = s.dot(v);
  if (almost_zero(sqv)) {
    if (sqs <= sqd) return {0, t};
    return ConflictInterval::empty();
  }
  if (sqs <= sqd) return {0, std::min(t, theta_d(s, v, +1, d))};
  if (kind_ != DetectorKind::kWcvTcpa) {
    const double tthr = tb.tthr_s;
    const double a = sqv;
    const double b = 2 * sdotv + tthr * sqv;
    const double c = sqs + tthr * sdotv - sqd;
    const double discr = b * b - 4 * a * c;
    if (sdotv >= 0 || discr < 0) return ConflictInterval::empty();
    const double tin = (-b - std::sqrt(discr)) / (2 * a);
    if (!(horizontal_delta(s, v, std::min(tb.hmd_m, 1e12)) >= 0) || tin > t)
      return ConflictInterval::empty();
    // The volume is left where the DTHR circle is; a TCAS volume without HMD filter whose
    // line misses DTHR is left where tau rises above TTHR or at the CPA.
    const double tout = horizontal_delta(s, v, d) >= 0
                            ? theta_d(s, v, +1, d)
                            : std::min((-b + std::sqrt(discr)) / (2 * a), -sdotv / sqv);
    return {std::max(0.0, tin), std::min(t, tout)};
  }
  // WCV_TCPA
  if (sdotv > 0) return ConflictInterval::empty();
  const double tcpa = horizontal_tcpa(s, v);
  if ((s + tcpa * v).norm() > tb.hmd_m) return ConflictInterval::empty();
  const double delta = horizontal_delta(s, v, d);
  if (delta < 0 && tcpa - tb.tthr_s > t) return ConflictInterval::empty();
  if (delta < 0) return {std::max(0.0, tcpa - tb.tthr_s), std::min(t, tcpa)};
  const double tmin = std::min(theta_d(s, v, -1, d), tcpa - tb.tthr_s);
  if (tmin > t) return ConflictInterval::empty();
  return {std::max(0.0, tmin), std::min(t, theta_d(s, v, +1, d))};
}

ConflictInterval Detector::cylinder_interval(double b, double t, const Vec3& s,
                                             const Vec3& v) const {
  const double d = table_.dthr_m, h = table_.zthr_m;
  const Vec2 sh = horiz(s), vh = horiz(v);
  double hin = -INFINITY, hout = INFINITY;
  if (almost_zero(vh.squaredNorm())) {
    if (!(sh.squaredNorm() < d * d)) return ConflictInterval::empty();
  } else {
    if (!(horizontal_delta(sh, vh, d) > 0)) return ConflictInterval::empty();
    hin = theta_d(sh, vh, -1, d);
    hout = theta_d(sh, vh, +1, d);
  }
  double vin = -INFINITY, vout = INFINITY;
  if (almost_zero(v.z())) {
    if (!(std::abs(s.z()) < h)) return ConflictInterval::empty();
  } else {
    vin = theta_h(s.z(), v.z(), -1, h);
    vout = theta_h(s.z(), v.z(), +1, h);
  }
  const double tin = std::max({b, hin, vin}), tout = std::min({t, hout, vout});
  if (!(tin < tout)) return ConflictInterval::empty();
  return {tin, tout};
}

ConflictInterval Detector::conflict_interval(const Vec3& s, const Vec3& v, double b, double t,
                                             double own_alt_m) const {
  if (!s.allFinite() || !v.allFinite() || !std::isfinite(b) || !std::isfinite(t))
    throw std::invalid_argument("detector '" + name_ + "': non-finite relative state or time");
  if (b > t) return ConflictInterval::empty();
  if (kind_ == DetectorKind::kCdCylinder) return cylinder_interval(b, t, s, v);
  const WcvTable& tb = table_at(own_alt_m);
  const ConflictInterval ld = vertical_interval(tb, b, t, s.z(), v.z());
  if (!ld.conflict()) return ld;
  const Vec3 step = s + ld.time_in_s * v;
  if (std::abs(ld.time_out_s - ld.time_in_s) < 1e-9) {
    if (horizontal_wcv(tb, horiz(step), horiz(v))) return ld;
    return ConflictInterval::empty();
  }
  const ConflictInterval h =
      horizontal_interval(tb, ld.time_out_s - ld.time_in_s, horiz(step), horiz(v));
  if (!h.conflict()) return h;
  return {h.time_in_s + ld.time_in_s, h.time_out_s + ld.time_in_s};
}

// --- WCV_TAUMOD_SUM: the uncertain relative state contours ---------------------------------

bool Detector::horizontal_uncertain(const Vec2& s, const Vec2& v, double s_err,
                                    double v_err) const {
  if (horizontal_wcv(table_, s, v)) return true;
  if (s.squaredNorm() <= sq(table_.dthr_m + s_err)) return true;
  if (v.squaredNorm() <= sq(v_err)) {
    const Vec2 u = hat(s);
    return horizontal_wcv(table_, u * (s.norm() - s_err), u * (-(v.norm() + v_err)));
  }
  const auto a = adverse_state(s, v, s_err, v_err);
  return horizontal_wcv(table_, a.first, a.second);
}

bool Detector::vertical_uncertain(double sz, double vz, double sz_err, double vz_err) const {
  const double sign = sz >= 0 ? 1.0 : -1.0;
  return vertical_wcv(table_, sz - sign * std::min(sz_err, std::abs(sz)), vz - sign * vz_err);
}

bool Detector::violation_sum(const Vec3& s, const Vec3& v, const SumErrors& e,
                             double own_alt_m) const {
  if (kind_ != DetectorKind::kWcvTaumodSum || !e.any()) return violation(s, v, own_alt_m);
  if (!s.allFinite() || !v.allFinite())
    throw std::invalid_argument("detector '" + name_ + "': non-finite relative state");
  return horizontal_uncertain(horiz(s), horiz(v), e.s_err_m, e.v_err_mps) &&
         vertical_uncertain(s.z(), v.z(), e.sz_err_m, e.vz_err_mps);
}

ConflictInterval Detector::horizontal_uncertain_interval(const Vec2& s, const Vec2& v,
                                                         double s_err, double v_err,
                                                         double t) const {
  const double reach = table_.dthr_m + s_err;
  const bool slow = v.squaredNorm() <= sq(v_err);
  // Entry: now when already within the volume or its uncertain margin; the earlier of the
  // nominal entry and the adverse contour state's entry otherwise.
  double entry = t + 1;
  if (horizontal_wcv(table_, s, v) || s.squaredNorm() <= sq(reach)) {
    entry = 0;
  } else if (slow) {
    const Vec2 u = hat(s);
    const ConflictInterval e =
        horizontal_interval(table_, t, u * (s.norm() - s_err), u * (-(v.norm() + v_err)));
    if (e.conflict()) entry = e.time_in_s;
  } else {
    const auto a = adverse_state(s, v, s_err, v_err);
    if (a.first.dot(a.second) < 0)
      entry = std::min(horizontal_interval(table_, t, s, v).time_in_s,
                       horizontal_interval(table_, t, a.first, a.second).time_in_s);
  }
  // Exit: where the relative position, grown by s_err and moving at the slowest speed
  // |v| - v_err, leaves DTHR + s_err.
  double exit = -1;
  if (slow && s.squaredNorm() <= sq(reach)) {
    exit = t;
  } else if (slow) {
    const Vec2 u = hat(s);
    const ConflictInterval e =
        horizontal_interval(table_, t, u * (s.norm() - s_err), u * (-(v.norm() + v_err)));
    exit = e.conflict() ? t : -1;
  } else {
    const double r = root(v.squaredNorm() - sq(v_err), 2 * (s.dot(v) - v_err * reach),
                          s.squaredNorm() - sq(reach), +1);
    exit = std::isfinite(r) ? r : -1;
  }
  if (entry > t || exit < 0 || entry > exit) return ConflictInterval::empty();
  return {std::max(0.0, entry), std::min(t, exit)};
}

ConflictInterval Detector::vertical_szpos(double t, double minsz, double maxsz, double minvz,
                                          double maxvz) const {
  const bool only_up = minvz >= 0;
  const bool only_down = !only_up && maxvz <= 0;
  ConflictInterval up, down;
  if (!only_down) up = vertical_interval(table_, 0, t, minsz, std::max(minvz, 0.0));
  if (!only_up) {
    const double vmax = std::min(maxvz, 0.0);
    const ConflictInterval entry = vertical_interval(table_, 0, t, minsz, minvz);
    const ConflictInterval exit = vertical_interval(table_, 0, t, maxsz, vmax);
    if (entry.conflict()) down = {entry.time_in_s, exit.conflict() ? exit.time_out_s : t};
  }
  return join(up, down);
}

ConflictInterval Detector::vertical_split(double t, double minsz, double maxsz, double minvz,
                                          double maxvz) const {
  const bool only_above = minsz >= 0;
  const bool only_below = !only_above && maxsz <= 0;
  ConflictInterval above, below;
  if (!only_below) above = vertical_szpos(t, std::max(minsz, 0.0), maxsz, minvz, maxvz);
  if (!only_above) below = vertical_szpos(t, -std::min(maxsz, 0.0), -minsz, -maxvz, -minvz);
  return join(above, below);
}

ConflictInterval Detector::vertical_uncertain_interval(double b, double t, double sz, double vz,
                                                       double sz_err, double vz_err) const {
  const ConflictInterval p =
      vertical_split(t, sz - sz_err, sz + sz_err, vz - vz_err, vz + vz_err);
  if (!p.conflict() || p.time_out_s < b) return ConflictInterval::empty();
  return {std::max(b, p.time_in_s), std::min(t, p.time_out_s)};
}

ConflictInterval Detector::conflict_interval_sum(const Vec3& s, const Vec3& v, double b,
                                                 double t, const SumErrors& e,
                                                 double own_alt_m) const {
  if (kind_ != DetectorKind::kWcvTaumodSum || !e.any())
    return conflict_interval(s, v, b, t, own_alt_m);
  if (!s.allFinite() || !v.allFinite() || !std::isfinite(b) || !std::isfinite(t))
    throw std::invalid_argument("detector '" + name_ + "': non-finite relative state or time");
  if (b > t) return ConflictInterval::empty();
  const ConflictInterval vi =
      vertical_uncertain_interval(b, t, s.z(), v.z(), e.sz_err_m, e.vz_err_mps);
  if (!vi.conflict()) return vi;
  const ConflictInterval hi =
      horizontal_uncertain_interval(horiz(s), horiz(v), e.s_err_m, e.v_err_mps, t);
  if (!hi.conflict() || hi.time_out_s < b) return ConflictInterval::empty();
  return {std::max(vi.time_in_s, hi.time_in_s), std::min(vi.time_out_s, hi.time_out_s)};
}

}  // namespace dsaa::avoid
