#include "dsaa/avoid/detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dsaa::avoid {

namespace {
constexpr double kEps = 1e-12;
bool almost_zero(double x) { return std::abs(x) < kEps; }
}  // namespace

const char* detector_kind_name(DetectorKind k) {
  return k == DetectorKind::kWcvTcpa ? "WCV_TCPA" : "WCV_TAUMOD";
}

Detector::Detector(std::string name, DetectorKind kind, const WcvTable& t)
    : name_(std::move(name)), kind_(kind), table_(t) {
  auto check = [&](double x, const char* what) {
    if (!(std::isfinite(x) && x >= 0))
      throw std::invalid_argument("detector '" + name_ + "': " + what + " must be finite and >= 0");
  };
  check(t.dthr_m, "DTHR");
  check(t.hmd_m, "HMD");
  check(t.zthr_m, "ZTHR");
  check(t.tthr_s, "TTHR");
  check(t.tcoa_s, "TCOA");
  if (t.hmd_m > t.dthr_m + 1e-9)
    throw std::invalid_argument("detector '" + name_ + "': HMD must be <= DTHR");
}

double Detector::horizontal_tvar(const Vec2& s, const Vec2& v) const {
  const double sdotv = s.dot(v);
  if (kind_ == DetectorKind::kWcvTaumod) {
    if (sdotv < 0) return (table_.dthr_m * table_.dthr_m - s.squaredNorm()) / sdotv;
    return -1;
  }
  if (almost_zero(v.squaredNorm())) return -1;
  return -sdotv / v.squaredNorm();
}

bool Detector::horizontal_wcv(const Vec2& s, const Vec2& v) const {
  if (s.norm() <= table_.dthr_m) return true;
  if (horizontal_dcpa(s, v) <= table_.hmd_m) {
    const double tvar = horizontal_tvar(s, v);
    return 0 <= tvar && tvar <= table_.tthr_s;
  }
  return false;
}

bool Detector::vertical_wcv(double sz, double vz) const {
  if (std::abs(sz) <= table_.zthr_m) return true;
  const auto tcoa = time_to_coaltitude(sz, vz);
  return tcoa && *tcoa >= 0 && *tcoa <= table_.tcoa_s;
}

bool Detector::violation(const Vec3& s, const Vec3& v) const {
  return horizontal_wcv(horiz(s), horiz(v)) && vertical_wcv(s.z(), v.z());
}

ConflictInterval Detector::vertical_interval(double b, double t, double sz, double vz) const {
  if (almost_zero(vz)) {
    if (std::abs(sz) <= table_.zthr_m) return {b, t};
    return ConflictInterval::empty();
  }
  const double act_h = std::max(table_.zthr_m, std::abs(vz) * table_.tcoa_s);
  const double tentry = theta_h(sz, vz, -1, act_h);
  const double texit = theta_h(sz, vz, +1, table_.zthr_m);
  if (t < tentry || texit < b) return ConflictInterval::empty();
  return {std::max(b, tentry), std::min(t, texit)};
}

ConflictInterval Detector::horizontal_interval(double t, const Vec2& s, const Vec2& v) const {
  const double d = table_.dthr_m;
  const double sqs = s.squaredNorm(), sqd = d * d, sqv = v.squaredNorm(), sdotv = s.dot(v);
  if (almost_zero(sqv)) {
    if (sqs <= sqd) return {0, t};
    return ConflictInterval::empty();
  }
  if (sqs <= sqd) return {0, std::min(t, theta_d(s, v, +1, d))};
  if (kind_ == DetectorKind::kWcvTaumod) {
    const double tthr = table_.tthr_s;
    const double a = sqv;
    const double b = 2 * sdotv + tthr * sqv;
    const double c = sqs + tthr * sdotv - sqd;
    const double discr = b * b - 4 * a * c;
    if (sdotv >= 0 || discr < 0) return ConflictInterval::empty();
    const double tin = (-b - std::sqrt(discr)) / (2 * a);
    if (horizontal_delta(s, v, table_.hmd_m) >= 0 && tin <= t)
      return {std::max(0.0, tin), std::min(t, theta_d(s, v, +1, d))};
    return ConflictInterval::empty();
  }
  // WCV_TCPA
  if (sdotv > 0) return ConflictInterval::empty();
  const double tcpa = horizontal_tcpa(s, v);
  if ((s + tcpa * v).norm() > table_.hmd_m) return ConflictInterval::empty();
  const double delta = horizontal_delta(s, v, d);
  if (delta < 0 && tcpa - table_.tthr_s > t) return ConflictInterval::empty();
  if (delta < 0) return {std::max(0.0, tcpa - table_.tthr_s), std::min(t, tcpa)};
  const double tmin = std::min(theta_d(s, v, -1, d), tcpa - table_.tthr_s);
  if (tmin > t) return ConflictInterval::empty();
  return {std::max(0.0, tmin), std::min(t, theta_d(s, v, +1, d))};
}

ConflictInterval Detector::conflict_interval(const Vec3& s, const Vec3& v, double b,
                                             double t) const {
  if (!s.allFinite() || !v.allFinite() || !std::isfinite(b) || !std::isfinite(t))
    throw std::invalid_argument("detector '" + name_ + "': non-finite relative state or time");
  if (b > t) return ConflictInterval::empty();
  const ConflictInterval ld = vertical_interval(b, t, s.z(), v.z());
  if (!ld.conflict()) return ld;
  const Vec3 step = s + ld.time_in_s * v;
  if (std::abs(ld.time_out_s - ld.time_in_s) < 1e-9) {
    if (horizontal_wcv(horiz(step), horiz(v))) return ld;
    return ConflictInterval::empty();
  }
  const ConflictInterval h =
      horizontal_interval(ld.time_out_s - ld.time_in_s, horiz(step), horiz(v));
  if (!h.conflict()) return h;
  return {h.time_in_s + ld.time_in_s, h.time_out_s + ld.time_in_s};
}

}  // namespace dsaa::avoid
