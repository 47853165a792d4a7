// `rct calibrate`: fits free parameters of an experiment so that its target cells come close to
// given values (the paper's, or synthetic ones), by the RMS of log10(ours / target).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "rct/calibrate/calibration_file.hpp"

namespace rct {

/// One point of the search and what it gave.
struct CalibrationPoint {
  std::size_t combination = 0;      ///< index of the discrete values' combination
  std::string phase;                ///< before, global, local, profile
  std::vector<std::string> values;  ///< per free parameter, as parameter text
  double objective = 0.0;           ///< weighted RMS of the target cells' log ratios
  std::vector<double> ours;         ///< per target cell measure (NaN when diverged)
  std::vector<double> log_ratios;   ///< per target cell measure; a diverged one scores the penalty
  int diverged = 0;                 ///< target rows that diverged
};

/// The objective along one free parameter through the optimum, the others held there.
struct Profile {
  std::size_t parameter = 0;
  std::vector<std::string> values;
  std::vector<double> axis;  ///< search coordinate (log10 for a log scale; index if discrete)
  std::vector<double> objective;
  double rise = 0.0;  ///< max objective along the profile minus the optimum's
  bool identified = false;
  std::string band_lo, band_hi;  ///< extreme profile values within identified_rise of the optimum
  std::string bound;             ///< "lower" or "upper" when the optimum sits on a bound
};

/// Measures of one row at one point, for the residual tables.
struct CellMeasures {
  double ep = 0, ev = 0, ec = 0;
  bool diverged = false;
};

/// The measure "Ep", "Ev" or "Ec" of a row's measures.
inline double measure_value(const CellMeasures& m, const std::string& measure) {
  return measure == "Ep" ? m.ep : measure == "Ev" ? m.ev : m.ec;
}

struct CalibrationResult {
  std::vector<std::string> cell_names;  ///< "1/high/A/v:Ep", per target measure
  CalibrationPoint before;              ///< the experiment as it stands
  CalibrationPoint best;
  std::vector<CalibrationPoint> evaluations;  ///< every distinct search point, in a fixed order
  std::size_t combinations = 0, distinct_combinations = 0;
  std::vector<Profile> profiles;
  int profile_rounds = 0;  ///< profiles drawn (more than 1: a profile point improved the optimum)
  /// How far the last profile's best point is below the optimum (0: the optimum is the profiles'
  /// minimum; > 0 only when profile_rounds ran out).
  double profile_improvement = 0.0;
  /// Per target row, then per held-out row: measures before and after.
  std::vector<CellMeasures> targets_before, targets_after, held_before, held_after;
  long simulations = 0;
};

struct CalibrationProgress {
  long evaluations, budget;
  double best_objective, elapsed_s;
};

/// Runs the search (`jobs` threads: over combinations, or over a point's cells when there are
/// fewer combinations than jobs). The result does not depend on `jobs`.
CalibrationResult calibrate(const CalibrationSpec& spec, int jobs,
                            const std::function<void(const CalibrationProgress&)>& progress);

/// The fitted values as assignments (key, value text), in the order of spec.free.
std::vector<Assignment> fitted_assignments(const CalibrationSpec& spec, const CalibrationResult& r);

}  // namespace rct
