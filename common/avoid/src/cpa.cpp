#include "dsaa/avoid/cpa.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dsaa::avoid {

RelativeState relative_state(const Vec3& own_pos, const Vec3& own_vel, const Vec3& intr_pos,
                             const Vec3& intr_vel, const Mat6& own_cov, const Mat6& intr_cov) {
  RelativeState r;
  r.position_ned_m = intr_pos - own_pos;
  r.velocity_ned_mps = intr_vel - own_vel;
  r.covariance = own_cov + intr_cov;
  return r;
}

namespace {
// SUMData.java horizontal_uncertainty: sqrt of the larger eigenvalue of [[a, c], [c, b]].
double eigen_bound(double a, double b, double c) {
  const double mean = (a + b) / 2;
  return std::sqrt(std::max(0.0, mean + std::sqrt(std::max(0.0, mean * mean - (a * b - c * c)))));
}
}  // namespace

SumData sum_data_from_std(double s_ew, double s_ns, double s_en, double sz, double v_ew,
                          double v_ns, double v_en, double vz) {
  auto sgn = [](double x) { return x >= 0 ? 1.0 : -1.0; };
  SumData d;
  d.s_err_m = eigen_bound(s_ew * s_ew, s_ns * s_ns, sgn(s_en) * s_en * s_en);
  d.sz_std_m = std::abs(sz);
  d.v_err_mps = eigen_bound(v_ew * v_ew, v_ns * v_ns, sgn(v_en) * v_en * v_en);
  d.vz_std_mps = std::abs(vz);
  return d;
}

SumData sum_data_from_covariance(const Eigen::Matrix<double, 6, 6>& p) {
  SumData d;
  d.s_err_m = eigen_bound(p(0, 0), p(1, 1), p(0, 1));
  d.sz_std_m = std::sqrt(std::max(0.0, p(2, 2)));
  d.v_err_mps = eigen_bound(p(3, 3), p(4, 4), p(3, 4));
  d.vz_std_mps = std::sqrt(std::max(0.0, p(5, 5)));
  return d;
}

double horizontal_tcpa(const Vec2& s, const Vec2& v) {
  const double vv = v.squaredNorm();
  if (vv < 1e-18) return 0.0;
  return -s.dot(v) / vv;
}

double horizontal_dcpa(const Vec2& s, const Vec2& v) {
  return (s + horizontal_tcpa(s, v) * v).norm();
}

double horizontal_hmd(const Vec2& s, const Vec2& v, double lookahead_s) {
  const double t = std::clamp(horizontal_tcpa(s, v), 0.0, std::max(0.0, lookahead_s));
  return (s + t * v).norm();
}

double vertical_vmd(double sz, double vz, double lookahead_s) {
  const double end = sz + vz * std::max(0.0, lookahead_s);
  if ((sz <= 0 && end >= 0) || (sz >= 0 && end <= 0)) return 0.0;
  return std::min(std::abs(sz), std::abs(end));
}

std::optional<double> taumod(const Vec2& s, const Vec2& v, double dmod_m) {
  const double sdotv = s.dot(v);
  if (!(sdotv < 0)) return std::nullopt;
  return (dmod_m * dmod_m - s.squaredNorm()) / sdotv;
}

std::optional<double> time_to_coaltitude(double sz, double vz) {
  if (!(sz * vz < 0)) return std::nullopt;
  return -sz / vz;
}

double horizontal_delta(const Vec2& s, const Vec2& v, double d_m) {
  const double cross = s.x() * v.y() - s.y() * v.x();
  return d_m * d_m * v.squaredNorm() - cross * cross;
}

double theta_d(const Vec2& s, const Vec2& v, int eps, double d_m) {
  const double a = v.squaredNorm();
  const double b = s.dot(v);
  const double delta = std::max(0.0, horizontal_delta(s, v, d_m));
  return (-b + eps * std::sqrt(delta)) / a;
}

double theta_h(double sz, double vz, int eps, double h_m) {
  const double sign = vz >= 0 ? 1.0 : -1.0;
  return (eps * sign * h_m - sz) / vz;
}

namespace {

// The miss vectors as functions of the 6-vector (s, v), for the Jacobian: the horizontal miss
// vector at the horizontal CPA (2), the vertical separation there (1) and the 3-D miss vector
// at the 3-D CPA (3). These are smooth where the distances (their norms) are not: at a
// collision course the norm has a kink, and differentiating it gives a sigma of zero.
Eigen::Matrix<double, 6, 1> miss_vectors(const Eigen::Matrix<double, 6, 1>& x) {
  const Vec3 s = x.head<3>();
  const Vec3 v = x.tail<3>();
  const double t = std::max(0.0, horizontal_tcpa(horiz(s), horiz(v)));
  const double vv3 = v.squaredNorm();
  const double t3 = vv3 < 1e-18 ? 0.0 : std::max(0.0, -s.dot(v) / vv3);
  const Vec2 mh = horiz(s + t * v);
  const Vec3 m3 = s + t3 * v;
  Eigen::Matrix<double, 6, 1> out;
  out << mh.x(), mh.y(), -(s.z() + t * v.z()), m3.x(), m3.y(), m3.z();
  return out;
}

// 1-sigma of |m| for a miss vector m with covariance pm: the spread along m's direction, or
// along the widest axis when m is (numerically) zero, where |m| is half-normal in that axis.
template <int N>
double norm_sigma(const Eigen::Matrix<double, N, 1>& m, const Eigen::Matrix<double, N, N>& pm) {
  const double n = m.norm();
  if (n > 1e-9) {
    const Eigen::Matrix<double, N, 1> u = m / n;
    return std::sqrt(std::max(0.0, u.dot(pm * u)));
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> es(pm);
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}

}  // namespace

Cpa compute_cpa(const RelativeState& r) {
  if (!r.position_ned_m.allFinite() || !r.velocity_ned_mps.allFinite())
    throw std::invalid_argument("compute_cpa: relative position or velocity is not finite");
  if (!r.covariance.allFinite())
    throw std::invalid_argument("compute_cpa: relative covariance is not finite");
  const Vec3& s = r.position_ned_m;
  const Vec3& v = r.velocity_ned_mps;
  Cpa c;
  c.hsep_m = horiz(s).norm();
  c.vsep_m = -s.z();
  c.converging = horiz(s).dot(horiz(v)) < 0;
  c.tcpa_s = std::max(0.0, horizontal_tcpa(horiz(s), horiz(v)));
  c.dcpa_m = horiz(s + c.tcpa_s * v).norm();
  c.vcpa_m = -(s.z() + c.tcpa_s * v.z());
  const double vv3 = v.squaredNorm();
  c.tcpa3d_s = vv3 < 1e-18 ? 0.0 : std::max(0.0, -s.dot(v) / vv3);
  c.dcpa3d_m = (s + c.tcpa3d_s * v).norm();

  if (r.covariance.isZero(0.0)) return c;
  // First-order propagation with a central-difference Jacobian (the miss functions are
  // piecewise smooth; the step is small against any realistic geometry).
  Eigen::Matrix<double, 6, 1> x;
  x << s, v;
  Eigen::Matrix<double, 6, 6> j;
  for (int i = 0; i < 6; ++i) {
    const double h = i < 3 ? 1e-3 : 1e-4;
    Eigen::Matrix<double, 6, 1> xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    j.col(i) = (miss_vectors(xp) - miss_vectors(xm)) / (2 * h);
  }
  const Eigen::Matrix<double, 6, 6> p = j * r.covariance * j.transpose();
  const Eigen::Matrix<double, 6, 1> m = miss_vectors(x);
  c.dcpa_sigma_m = norm_sigma<2>(m.head<2>(), p.topLeftCorner<2, 2>());
  c.vcpa_sigma_m = std::sqrt(std::max(0.0, p(2, 2)));
  c.dcpa3d_sigma_m = norm_sigma<3>(m.tail<3>(), p.bottomRightCorner<3, 3>());
  return c;
}

bool bubble_threat(const Cpa& c, double radius_m, double horizon_s, double sigma_k) {
  const double current = std::hypot(c.hsep_m, c.vsep_m);
  if (current <= radius_m) return true;
  if (c.tcpa3d_s <= 0 || c.tcpa3d_s > horizon_s) return false;
  return c.dcpa3d_m - sigma_k * c.dcpa3d_sigma_m < radius_m;
}

}  // namespace dsaa::avoid
