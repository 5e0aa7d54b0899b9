#include "dsaa/tracking/ekf.hpp"

#include <dsaa/core/stats.hpp>
#include <dsaa/core/units.hpp>

#include <cmath>
#include <stdexcept>

namespace dsaa::tracking {

GaussianState Predictor::predict(const GaussianState& s, int64_t t, const NavHistory& nav) const {
  if (t < s.t_ns) throw std::invalid_argument("Predictor: target time before the state time");
  if (t == s.t_ns) return s;
  const double dt = double(t - s.t_ns) * 1e-9;
  const Mat3 f = model_->axis_transition(dt);
  const Mat3 q = model_->axis_noise(dt);
  GaussianState out;
  out.t_ns = t;
  // Block structure: each 3x3 block of F / Q is a scalar times I3, so apply per block.
  for (int i = 0; i < 3; ++i) {
    Vec3 acc = Vec3::Zero();
    for (int j = 0; j < 3; ++j) acc += f(i, j) * s.x.segment<3>(3 * j);
    out.x.segment<3>(3 * i) = acc;
  }
  const OwnshipDelta d = nav.delta(s.t_ns, t);
  out.x.segment<3>(0) += d.dp;
  out.x.segment<3>(3) += d.dv;
  Mat9 fp;  // F P
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      Mat3 acc = Mat3::Zero();
      for (int j = 0; j < 3; ++j) acc += f(i, j) * s.P.block<3, 3>(3 * j, 3 * k);
      fp.block<3, 3>(3 * i, 3 * k) = acc;
    }
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      Mat3 acc = Mat3::Zero();
      for (int j = 0; j < 3; ++j) acc += f(k, j) * fp.block<3, 3>(3 * i, 3 * j);
      acc.diagonal() += q(i, k) * model_->axis_scale();
      out.P.block<3, 3>(3 * i, 3 * k) = acc;
    }
  if (angle_walk_psd_ > 0) out.P.topLeftCorner<3, 3>() += angle_walk(s.position(), dt);
  out.P = 0.5 * (out.P + out.P.transpose());
  return out;
}

Mat3 Predictor::angle_walk(const Vec3& p, double dt) const {
  // A heading error delta turns p about the down axis: dp = delta (-p_E, p_N, 0).
  const Vec3 g(-p.y(), p.x(), 0.0);
  return (angle_walk_psd_ * dt) * g * g.transpose();
}

void Predictor::predict_position(const GaussianState& s, int64_t t, const NavHistory& nav, Vec3& p,
                                 Mat3& P_pos) const {
  if (t < s.t_ns) throw std::invalid_argument("Predictor: target time before the state time");
  if (t == s.t_ns) {
    p = s.position();
    P_pos = s.P.topLeftCorner<3, 3>();
    return;
  }
  const double dt = double(t - s.t_ns) * 1e-9;
  const Mat3 f = model_->axis_transition(dt);
  const Mat3 q = model_->axis_noise(dt);
  p = f(0, 0) * s.x.segment<3>(0) + f(0, 1) * s.x.segment<3>(3) + f(0, 2) * s.x.segment<3>(6) + nav.delta(s.t_ns, t).dp;
  Mat3 acc = Mat3::Zero();
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) acc += (f(0, j) * f(0, k)) * s.P.block<3, 3>(3 * j, 3 * k);
  acc.diagonal() += q(0, 0) * model_->axis_scale();
  if (angle_walk_psd_ > 0) acc += angle_walk(s.position(), dt);
  P_pos = 0.5 * (acc + acc.transpose());
}

Innovation Updater::innovate(const GaussianState& pred, const Detection& d, const Attitude& att) {
  return innovate(pred, d, AttitudeFrame(att));
}

Innovation Updater::innovate(const GaussianState& pred, const Detection& d, const AttitudeFrame& f) {
  return innovate(pred.position(), pred.P.topLeftCorner<3, 3>(), d, f);
}

Innovation Updater::innovate(const Vec3& p, const Mat3& P_pos, const Detection& d, const AttitudeFrame& f) {
  Innovation inn;
  const MeasurementModel& m = *d.model;
  if (!(p.norm() > 1e-3)) {
    inn.reason = "predicted position at the own-ship origin";
    return inn;
  }
  MeasVec zhat;
  MeasJac3 hp;
  MeasMat r;
  m.linearise(p, f, d.R, zhat, hp, r);
  inn.nu = m.residual(d.z, zhat);
  inn.H = MeasJac9::Zero(m.dim(), 9);
  inn.H.leftCols<3>() = hp;
  inn.S = hp * P_pos * hp.transpose() + r;
  const Eigen::LLT<MeasMat> llt(inn.S);
  if (llt.info() != Eigen::Success) {
    inn.reason = "innovation covariance not positive definite";
    return inn;
  }
  inn.d2 = inn.nu.dot(llt.solve(inn.nu));
  inn.valid = std::isfinite(inn.d2);
  if (!inn.valid) inn.reason = "innovation not finite";
  return inn;
}

bool Updater::update_range_rate(GaussianState& s, double range_rate_mps, double var, double gate_d2, double* loglik) {
  if (loglik) *loglik = 0;
  const Vec3 p = s.position(), v = s.velocity();
  const double r = p.norm();
  if (!(r > 1e-3) || !(var > 0) || !std::isfinite(range_rate_mps)) return false;
  const Vec3 u = p / r;
  const double h = u.dot(v);
  Eigen::Matrix<double, 1, 9> H = Eigen::Matrix<double, 1, 9>::Zero();
  H.segment<3>(0) = ((v - h * u) / r).transpose();
  H.segment<3>(3) = u.transpose();
  const Vec9 pht = s.P * H.transpose();
  const double S = H.dot(pht) + var;
  const double nu = range_rate_mps - h;
  const double d2 = nu * nu / S;
  if (!(S > 0) || !(d2 <= gate_d2)) return false;
  const Vec9 k = pht / S;
  s.x += k * nu;
  const Mat9 a = Mat9::Identity() - k * H;
  s.P = a * s.P * a.transpose() + var * k * k.transpose();
  s.P = 0.5 * (s.P + s.P.transpose());
  if (loglik) *loglik = -0.5 * d2 - 0.5 * std::log(2 * core::kPi * S);
  return true;
}

namespace {
// A measured direction that the attitude error rotates by delta: C p' = (C + dC_k delta) p, so
// p' - p = C^T dC_k p delta for each axis k: the displacement of x that sigma_k makes.
Vec3 attitude_displacement(const AttitudeFrame& f, int k, const Vec3& x, double sigma_k) {
  return f.c.transpose() * (f.dc[k] * x) * sigma_k;
}
}  // namespace

void add_attitude_error(GaussianState& s, const AttitudeFrame& f, const Vec3& sigma_rad) {
  for (int k = 0; k < 3; ++k) {
    if (!(sigma_rad(k) > 0)) continue;
    Eigen::Matrix<double, 6, 1> g;
    g << attitude_displacement(f, k, s.position(), sigma_rad(k)), attitude_displacement(f, k, s.velocity(), sigma_rad(k));
    s.P.topLeftCorner<6, 6>() += g * g.transpose();
  }
}

void apply_attitude_floor(GaussianState& s, const AttitudeFrame& f) {
  if (f.att.sigma_rad.isZero()) return;
  const Vec3 p = s.position();
  Mat3 a = Mat3::Zero();
  for (int k = 0; k < 3; ++k) {
    const Vec3 g = attitude_displacement(f, k, p, f.att.sigma_rad(k));
    a += g * g.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> es(a);
  if (es.info() != Eigen::Success) return;
  for (int i = 0; i < 3; ++i) {
    const double floor = es.eigenvalues()(i);
    if (!(floor > 0)) continue;
    const Vec3 v = es.eigenvectors().col(i);
    const double have = v.dot(s.P.topLeftCorner<3, 3>() * v);
    if (have < floor) s.P.topLeftCorner<3, 3>() += (floor - have) * v * v.transpose();
  }
}

GaussianState Updater::update(const GaussianState& pred, const Innovation& inn) {
  // H has non-zero columns only for position, so P H^T = P(:, 0:3) Hp^T and K H = [K Hp, 0].
  using Gain = Eigen::Matrix<double, 9, Eigen::Dynamic, 0, 9, kMaxMeasDim>;
  const MeasJac3 hp = inn.H.leftCols<3>();
  const Gain pht = pred.P.leftCols<3>() * hp.transpose();
  const Eigen::LLT<MeasMat> llt(inn.S);
  const Gain k = llt.solve(pht.transpose()).transpose();
  GaussianState out;
  out.t_ns = pred.t_ns;
  out.x = pred.x + k * inn.nu;
  // Joseph form (I - K H) P (I - K H)^T + K R K^T with R = S - H P H^T, using the structure of
  // K H (only its first three columns, A = K Hp, are non-zero):
  //   M = (I - K H) P = P - A P(0:3, :),   M (I - K H)^T = M - M(:, 0:3) A^T.
  const Eigen::Matrix<double, 9, 3> a = k * hp;
  const Mat9 mp = pred.P - a.lazyProduct(pred.P.topRows<3>());
  const MeasMat r = inn.S - hp * pred.P.topLeftCorner<3, 3>() * hp.transpose();
  out.P = mp - mp.leftCols<3>().lazyProduct(a.transpose()) + (k * r).lazyProduct(k.transpose());
  out.P = 0.5 * (out.P + out.P.transpose());
  return out;
}

ChiSquareGate::ChiSquareGate(double p) : p_(p) {
  if (!(p > 0.5 && p < 1)) throw std::invalid_argument("ChiSquareGate: probability must be in (0.5, 1)");
  thr_[0] = 0;
  for (int k = 1; k <= kMaxMeasDim; ++k) thr_[k] = core::chi2_quantile(p, k);
}

}  // namespace dsaa::tracking
