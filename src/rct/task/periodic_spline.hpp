// A periodic cubic spline through the rows of a closed path: twice continuously differentiable
// everywhere, where one cycle meets the next too, so that a repeated path has the q̇_d and q̈_d the
// controller needs. The clamped spline (zero end velocities) would be C² within a cycle only: its
// acceleration jumps at every repetition. Hand-written because none of the project's libraries
// interpolates periodically at uneven times (Eigen's unsupported Splines fit clamped or
// unclamped B-splines on their own parameterisation); Eigen's SparseLU solves the cyclic system.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace rct {

/// s(t) through (t_i, y_i), i = 0..n, for every column of y: cubic on each [t_i, t_{i+1}], with s,
/// s' and s'' continuous at every t_i and across t_n = t_0 + P (s repeats with period P =
/// t_n - t_0). The second derivatives M_i at the knots solve, for every i (indices mod n),
///   h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i - d_{i-1}),
/// h_i = t_{i+1} - t_i, d_i = (y_{i+1} - y_i) / h_i (a strictly diagonally dominant system).
class PeriodicSpline {
 public:
  /// t strictly increasing with at least 3 knots, y one row per knot, its last row equal to its
  /// first (the path closes; throws std::invalid_argument otherwise, or for bad t).
  PeriodicSpline(std::vector<double> t, Eigen::MatrixXd y);

  double period() const { return t_.back() - t_.front(); }
  int channels() const { return int(y_.cols()); }
  const std::vector<double>& knots() const { return t_; }
  /// The knots' values, one row per knot.
  const Eigen::MatrixXd& values() const { return y_; }

  /// The least and greatest value of a channel over the cycle (exactly: at the knots or where s'
  /// is zero inside an interval), and the intervals where they are.
  struct Range {
    double min, max;
    int min_interval, max_interval;
  };
  Range range(int channel) const;

  /// The interval [t_i, t_{i+1}) holding t wrapped into [t_0, t_n): i in 0..n-1.
  int interval(double t) const;
  /// s, s' and s'' at t (any t: the spline repeats), each of channels() entries. Allocates
  /// nothing: the per-sample reference reads it.
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> s, Eigen::Ref<Eigen::VectorXd> ds,
                Eigen::Ref<Eigen::VectorXd> dds) const;

 private:
  std::vector<double> t_;
  Eigen::MatrixXd y_;  ///< knots x channels
  Eigen::MatrixXd m_;  ///< s'' at the knots, knots x channels (the last row equals the first)
};

}  // namespace rct
