// Small statistics helpers shared by tests, evaluation and health reporting.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <vector>

namespace dsaa::core {

/// Welford running mean and variance.
class RunningStats {
 public:
  void add(double x);
  std::size_t count() const { return n_; }
  double mean() const { return n_ ? mean_ : 0.0; }
  /// Sample variance (n - 1); 0 with fewer than two samples.
  double variance() const { return n_ > 1 ? m2_ / static_cast<double>(n_ - 1) : 0.0; }
  double stddev() const;
  double min() const { return min_; }
  double max() const { return max_; }

 private:
  std::size_t n_ = 0;
  double mean_ = 0, m2_ = 0;
  double min_ = 0, max_ = 0;
};

/// Percentile p in [0, 100] by linear interpolation between order statistics (NaN if empty).
double percentile(std::vector<double> v, double p);

/// Chi-square quantile for `dof` degrees of freedom at probability p (Wilson-Hilferty with
/// an exact table for the common gates).
double chi2_quantile(double p, int dof);

/// The normalised estimation error squared, error^T P^-1 error, with P the symmetric part of
/// `covariance` (the one NEES of the tracker's tests, the evaluation, dsaa-report and dsaa-batch).
/// NaN when the error or the covariance is not finite or the covariance is not positive definite.
template <typename E, typename P>
double nees(const Eigen::MatrixBase<E>& error, const Eigen::MatrixBase<P>& covariance) {
  using Cov = Eigen::Matrix<double, P::RowsAtCompileTime, P::ColsAtCompileTime>;
  if (!error.allFinite() || !covariance.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const Cov s = 0.5 * (covariance + covariance.transpose());
  const Eigen::LLT<Cov> llt(s);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return error.dot(llt.solve(error));
}

}  // namespace dsaa::core
