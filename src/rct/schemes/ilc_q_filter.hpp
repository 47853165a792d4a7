// The ILC's zero-phase Q-filter over one cycle of a learnt compensation: a first-order low-pass
// y_i = y_{i-1} + a (x_i - y_{i-1}) run forward over the cycle and then backward, so that it adds
// no phase lag. Unwrapped, each pass starts from the cycle's first (or last) value, as an
// off-line filter of a finite record does. Wrapped, the cycle is one period of a periodic
// signal (the circle repeats, and the arm runs on without a reset): each pass starts from its own
// periodic steady state, so the output is the same filter applied to the infinite periodic
// signal, and nothing is distorted at the cycle boundary.
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace rct {

/// Filters each row of x (one joint, one column per sample) in place; a in (0, 1].
inline void zero_phase_lowpass(Eigen::MatrixXd& x, double a, bool wrap) {
  const Eigen::Index n = x.cols();
  if (n == 0) return;
  // After a whole pass from y = 0, y = S; the periodic start y0 solves y0 = (1-a)^n y0 + S
  // (1 - (1-a)^n by expm1: exact where a n is small, never 0 where a underflows).
  const double carry = -1.0 / std::expm1(double(n) * std::log1p(-a));
  for (Eigen::Index j = 0; j < x.rows(); ++j) {
    double y = x(j, 0);
    if (wrap) {
      y = 0;
      for (Eigen::Index i = 0; i < n; ++i) y += a * (x(j, i) - y);
      y *= carry;
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      y += a * (x(j, i) - y);
      x(j, i) = y;
    }
    if (wrap) {
      y = 0;
      for (Eigen::Index i = n - 1; i >= 0; --i) y += a * (x(j, i) - y);
      y *= carry;
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {
      y += a * (x(j, i) - y);
      x(j, i) = y;
    }
  }
}

}  // namespace rct
