// Local identifiability of a fit: the Jacobian of its residuals with respect to the free
// parameters on their scaled axes, its singular values, and the parameter combinations the
// residuals cannot see, named in words.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace rct {

/// One direction in parameter space the residuals barely change along.
struct UnseenDirection {
  double singular_value = 0.0;
  std::vector<double> direction;  ///< unit vector over the parameters (right singular vector)
  std::string text;               ///< "`a` and `b` trade off (+0.71 a, -0.70 b)"
};

struct Identifiability {
  std::vector<std::string> parameters;
  std::vector<std::vector<double>> jacobian;  ///< [residual][parameter]
  std::vector<double> singular_values;        ///< descending
  /// Directions with a singular value below the threshold: moving across a whole range along
  /// one changes the residual norm (the RMS objective) by less than the threshold.
  std::vector<UnseenDirection> unseen;
  int rank = 0;  ///< singular values at or above the threshold
};

/// Residuals as a function of the parameters on the unit box (0 = lower bound, 1 = upper).
using ResidualFunction = std::function<std::vector<double>(const std::vector<double>&)>;

/// Central differences of `residuals` at `u0` with step `step` (one-sided where a bound is
/// nearer than the step), then the SVD. `residuals` is called 2 n times at most; `threshold` is
/// in the residuals' units per unit of the box.
Identifiability local_identifiability(const ResidualFunction& residuals,
                                      const std::vector<double>& u0,
                                      const std::vector<std::string>& names, double step,
                                      double threshold);

/// The words for a direction: one parameter ("`a` is not seen by the targets"), or the ones with a
/// weight of at least 0.25, trading off (opposite signs) or moving together.
std::string describe_direction(const std::vector<double>& v, const std::vector<std::string>& names);

}  // namespace rct
