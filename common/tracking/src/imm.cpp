#include "dsaa/tracking/imm.hpp"

#include <dsaa/core/units.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dsaa::tracking {

Imm::Imm(const MotionModel& model) : models_{&model}, predictors_{Predictor(model)}, mu0_{1.0} {
  generator_ = ModeMatrix::Zero(1, 1);
}

Imm::Imm(std::vector<const MotionModel*> models, std::vector<double> sojourn_s, std::vector<double> mu0)
    : models_(std::move(models)), mu0_(std::move(mu0)) {
  const std::size_t m = models_.size();
  if (m == 0 || m > std::size_t(kMaxModes)) throw std::invalid_argument("Imm: needs 1 to 8 models");
  if (sojourn_s.size() != m || mu0_.size() != m)
    throw std::invalid_argument("Imm: one mean sojourn time and one initial probability per model");
  double sum = 0;
  for (std::size_t i = 0; i < m; ++i) {
    if (!models_[i]) throw std::invalid_argument("Imm: null model");
    if (m > 1 && !(sojourn_s[i] > 0 && std::isfinite(sojourn_s[i])))
      throw std::invalid_argument("Imm: mean sojourn time must be > 0");
    if (!(mu0_[i] >= 0 && std::isfinite(mu0_[i]))) throw std::invalid_argument("Imm: initial probability must be >= 0");
    sum += mu0_[i];
    predictors_.emplace_back(*models_[i]);
  }
  if (!(sum > 0)) throw std::invalid_argument("Imm: initial probabilities sum to 0");
  for (double& p : mu0_) p /= sum;
  generator_ = ModeMatrix::Zero(Eigen::Index(m), Eigen::Index(m));
  if (m > 1)
    for (std::size_t i = 0; i < m; ++i) {
      const double rate = 1.0 / sojourn_s[i];
      for (std::size_t j = 0; j < m; ++j)
        generator_(Eigen::Index(i), Eigen::Index(j)) = i == j ? -rate : rate / double(m - 1);
    }
}

ModeMatrix Imm::switching(double dt) const {
  const Eigen::Index m = generator_.rows();
  if (m == 2) {
    // Two modes, exit rates p and q: P(stay in 1) = (q + p e^{-(p+q) dt}) / (p + q), etc.
    const double p = -generator_(0, 0), q = -generator_(1, 1), e = std::exp(-(p + q) * std::max(0.0, dt));
    ModeMatrix out(2, 2);
    out(0, 0) = (q + p * e) / (p + q);
    out(1, 1) = (p + q * e) / (p + q);
    out(0, 1) = 1 - out(0, 0);
    out(1, 0) = 1 - out(1, 1);
    return out;
  }
  // Uniformisation: with r >= every exit rate, B = I + Lambda / r is a stochastic matrix and
  // exp(Lambda dt) = sum_k Poisson(k; r dt) B^k, a sum of non-negative terms.
  const double r = std::max(1e-12, -generator_.diagonal().minCoeff());
  const ModeMatrix b = ModeMatrix::Identity(m, m) + generator_ / r;
  const double lt = r * std::max(0.0, dt);
  ModeMatrix bk = ModeMatrix::Identity(m, m), out = ModeMatrix::Zero(m, m);
  double w = std::exp(-lt), cum = 0;
  for (int k = 0; k < 10000 && cum < 1.0 - 1e-15; ++k) {
    out += w * bk;
    cum += w;
    bk = bk * b;
    w *= lt / double(k + 1);
  }
  // Rows sum to one up to the truncated tail; normalise it away.
  for (Eigen::Index i = 0; i < m; ++i) out.row(i) /= out.row(i).sum();
  return out;
}

GaussianState Imm::combine(const std::vector<GaussianState>& modes, const std::vector<double>& w) {
  GaussianState out;
  out.t_ns = modes.front().t_ns;
  out.x.setZero();
  for (std::size_t i = 0; i < modes.size(); ++i) out.x += w[i] * modes[i].x;
  out.P.setZero();
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const Vec9 d = modes[i].x - out.x;
    out.P += w[i] * (modes[i].P + d * d.transpose());
  }
  out.P = 0.5 * (out.P + out.P.transpose());
  return out;
}

ImmState Imm::initial(const GaussianState& s) const {
  ImmState out;
  out.combined = s;
  out.mu = mu0_;
  if (size() > 1) out.modes.assign(size(), s);
  return out;
}

namespace {
/// Mixed initial conditions of every mode and the predicted mode probabilities c.
void mix(const ImmState& s, const ModeMatrix& pi, std::vector<GaussianState>& mixed, std::vector<double>& c) {
  const std::size_t m = s.modes.size();
  c.assign(m, 0.0);
  for (std::size_t j = 0; j < m; ++j)
    for (std::size_t i = 0; i < m; ++i) c[j] += pi(Eigen::Index(i), Eigen::Index(j)) * s.mu[i];
  mixed.resize(m);
  std::vector<double> w(m);
  for (std::size_t j = 0; j < m; ++j) {
    for (std::size_t i = 0; i < m; ++i) w[i] = c[j] > 0 ? pi(Eigen::Index(i), Eigen::Index(j)) * s.mu[i] / c[j] : 0.0;
    GaussianState& x0 = mixed[j];
    x0.t_ns = s.combined.t_ns;
    x0.x.setZero();
    for (std::size_t i = 0; i < m; ++i) x0.x += w[i] * s.modes[i].x;
    x0.P.setZero();
    for (std::size_t i = 0; i < m; ++i) {
      const Vec9 d = s.modes[i].x - x0.x;
      x0.P += w[i] * (s.modes[i].P + d * d.transpose());
    }
  }
}
}  // namespace

ImmState Imm::predict(const ImmState& s, int64_t t, const NavHistory& nav) const {
  if (t == s.t_ns()) return s;
  if (size() == 1) {
    ImmState out;
    out.combined = predictors_[0].predict(s.combined, t, nav);
    out.mu = s.mu;
    return out;
  }
  if (t < s.t_ns()) throw std::invalid_argument("Imm: target time before the state time");
  ImmState out;
  mix(s, switching(core::ns_to_s(t - s.t_ns())), out.modes, out.mu);
  for (std::size_t j = 0; j < size(); ++j) out.modes[j] = predictors_[j].predict(out.modes[j], t, nav);
  out.combined = combine(out.modes, out.mu);
  return out;
}

void Imm::predict_position(const ImmState& s, int64_t t, const NavHistory& nav, Vec3& p, Mat3& P_pos) const {
  if (size() == 1) {
    predictors_[0].predict_position(s.combined, t, nav, p, P_pos);
    return;
  }
  const ImmState pr = predict(s, t, nav);
  p = pr.combined.position();
  P_pos = pr.combined.P.topLeftCorner<3, 3>();
}

double Imm::after_position_update(GaussianState& s, const Detection& d, const AttitudeFrame& f) const {
  double ll_rate = 0;
  if (d.has_range_rate()) Updater::update_range_rate(s, d.range_rate_mps, d.range_rate_var, range_rate_gate_d2_, &ll_rate);
  if (attitude_floor_) apply_attitude_floor(s, f);
  return ll_rate;
}

Status Imm::update(const ImmState& prior, const Detection& d, const AttitudeFrame& f, ImmState& out,
                   const Innovation* gated) const {
  if (size() == 1) {
    const Innovation inn = gated && gated->valid ? *gated : Updater::innovate(prior.combined, d, f);
    if (!inn.valid) return Status::bad(inn.reason);
    out.combined = Updater::update(prior.combined, inn);
    after_position_update(out.combined, d, f);
    out.modes.clear();
    out.mu = prior.mu;
    return Status::good();
  }
  const std::size_t m = size();
  std::vector<double> loglik(m, -std::numeric_limits<double>::infinity());
  out.modes.resize(m);
  std::string reason;
  for (std::size_t j = 0; j < m; ++j) {
    const Innovation inn = Updater::innovate(prior.modes[j], d, f);
    if (!inn.valid) {
      out.modes[j] = prior.modes[j];
      reason = inn.reason;
      continue;
    }
    out.modes[j] = Updater::update(prior.modes[j], inn);
    loglik[j] = -0.5 * inn.d2 - 0.5 * std::log((2 * core::kPi * inn.S).determinant());
    loglik[j] += after_position_update(out.modes[j], d, f);
  }
  const double best = *std::max_element(loglik.begin(), loglik.end());
  if (!std::isfinite(best)) return Status::bad(reason.empty() ? "no mode has a valid innovation" : reason);
  out.mu.assign(m, 0.0);
  double sum = 0;
  for (std::size_t j = 0; j < m; ++j) {
    out.mu[j] = prior.mu[j] * std::exp(loglik[j] - best);
    sum += out.mu[j];
  }
  if (!(sum > 0)) return Status::bad("mode probabilities vanished");
  for (double& p : out.mu) p /= sum;
  out.combined = combine(out.modes, out.mu);
  return Status::good();
}

}  // namespace dsaa::tracking
