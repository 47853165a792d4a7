// The Jacobian CVODE's Newton iteration needs (BDF), by forward differences with the increments of
// CVODE's own difference-quotient Jacobian (cvLsDenseDQJac, SUNDIALS 6.4). CVODE's version clones
// an N_Vector on every call (three mallocs, at least once per sample); this one works in arrays
// the caller owns. Internal to src/rct/sim (and its test).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace rct {

/// jac (n x n, column-major, jac[i + n j] = df_i/dy_j) = (f(y + inc_j e_j) - f(y)) / inc_j with
/// inc_j = max(sqrt(uround) |y_j|, min_inc / w_j), min_inc = 1000 |h| uround n ||fy||_wrms (1 when
/// fy = 0), w the error weights. `eval()` computes f(ytrial) into ftrial (both n values the caller
/// owns) and returns 0, or a value that is returned at once.
template <class Eval>
int dq_jacobian(const Eval& eval, int n, const double* y, const double* fy, const double* w,
                double h, double* jac, double* ytrial, const double* ftrial) {
  constexpr double uround = std::numeric_limits<double>::epsilon();
  const double srur = std::sqrt(uround);
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += (fy[i] * w[i]) * (fy[i] * w[i]);
  const double fnorm = std::sqrt(sum / n);
  const double min_inc = fnorm != 0 ? 1000 * std::abs(h) * uround * n * fnorm : 1;
  std::copy(y, y + n, ytrial);
  for (int j = 0; j < n; ++j) {
    const double inc = std::max(srur * std::abs(y[j]), min_inc / w[j]);
    ytrial[j] = y[j] + inc;
    if (const int flag = eval(); flag != 0) return flag;
    ytrial[j] = y[j];
    for (int i = 0; i < n; ++i) jac[i + n * j] = (ftrial[i] - fy[i]) / inc;
  }
  return 0;
}

}  // namespace rct
