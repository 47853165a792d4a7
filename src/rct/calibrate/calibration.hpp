// `rct calibrate`: fits free parameters of an experiment so that its target cells come close to
// given values (the paper's, or synthetic ones), by the RMS of log10(ours / target).
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "rct/calibrate/calibration_file.hpp"
#include "rct/calibrate/identifiability.hpp"
#include "rct/calibrate/run_journal.hpp"
#include "rct/metrics/measures.hpp"

namespace rct {

/// One point of the search and what it gave.
struct CalibrationPoint {
  std::size_t combination = 0;      ///< index of the discrete values' combination
  std::string phase;                ///< before, global, local, profile, jacobian
  int start = -1;                   ///< the local start (local phase), else -1
  std::vector<std::string> values;  ///< per free parameter, as parameter text
  double objective = 0.0;           ///< weighted RMS of the target cells' log ratios
  std::vector<double> ours;         ///< per target cell measure (median over seeds; NaN diverged)
  /// Per target cell measure, the median over seeds; a diverged one scores the penalty.
  std::vector<double> log_ratios;
  std::vector<double> log_ratio_iqr;    ///< per target cell measure, over seeds (0: one seed)
  std::vector<double> seed_objectives;  ///< the objective of each seed alone (seeds > 1)
  int diverged = 0;                     ///< target rows whose median over seeds diverged
};

/// The best of one combination of discrete values and how its local searches ended.
struct CombinationSummary {
  std::vector<std::string> values;  ///< per free parameter (continuous: at the combination's best)
  double objective = 0.0;
  int starts = 0, converged_starts = 0;  ///< local starts, and those that stopped on ftol/xtol
  long evaluations = 0;                  ///< distinct points
};

/// The objective along one free parameter, the others re-optimised at every point (continuous
/// ones by the local algorithm, within every combination near the optimum; a discrete one by the
/// best combination holding each of its values).
struct Profile {
  std::size_t parameter = 0;
  std::vector<std::string> values;
  std::vector<double> axis;  ///< search coordinate (log10 for a log scale; index if discrete)
  std::vector<double> objective;
  std::vector<std::size_t> combinations;  ///< the combination that gave each point's objective
  double rise = 0.0;                      ///< max objective along the profile minus the optimum's
  bool identified = false;
  /// The interval around the optimum where the profile stays within the threshold (crossings
  /// interpolated on the axis; a bound where it never leaves); discrete: the first and last value
  /// within it.
  std::string band_lo, band_hi;
  std::string bound;  ///< "lower" or "upper" when the optimum sits on a bound
};

/// Measures of one row at one point, for the residual tables: medians over the row's seeds.
struct CellMeasures : Measures {
  double ep_iqr = 0, ev_iqr = 0, ec_iqr = 0;  ///< log10 decades over seeds (0: one seed)
  int seeds = 1, diverged_seeds = 0;
};

inline double measure_iqr(const CellMeasures& m, const std::string& measure) {
  return measure == "Ep" ? m.ep_iqr : measure == "Ev" ? m.ev_iqr : m.ec_iqr;
}

struct CalibrationResult {
  std::vector<std::string> cell_names;  ///< "1/high/A/v:Ep", per target measure
  CalibrationPoint before;              ///< the experiment as it stands
  CalibrationPoint best;
  std::vector<CalibrationPoint> evaluations;  ///< every distinct search point, in a fixed order
  std::size_t combinations = 0, distinct_combinations = 0;
  std::vector<CombinationSummary> combination_summaries;  ///< per distinct combination
  std::vector<Profile> profiles;
  int profile_rounds = 0;  ///< profiles drawn (more than 1: a profile point improved the optimum)
  /// How far the last profile's best point is below the optimum (0: the optimum is the profiles'
  /// minimum; > 0 only when profile_rounds ran out).
  double profile_improvement = 0.0;
  /// The objective's seed noise at the optimum: the cells' seed IQRs combined as the objective
  /// combines log ratios (0: one seed). The objective can move by up to this with the seeds.
  double seed_noise = 0.0;
  /// The rise a profile needs to call a parameter pinned down: max(identified_rise, seed_noise).
  double threshold = 0.0;
  /// Combinations within the threshold that the profiles left out (over profile_combinations):
  /// when > 0 the profiles may lie above the true ones, their intervals too narrow.
  int profile_combinations_dropped = 0;
  Identifiability identifiability;  ///< at the optimum, over the continuous parameters
  /// Per target row, then per held-out row: measures before and after.
  std::vector<CellMeasures> targets_before, targets_after, held_before, held_after;
  long simulations = 0;
};

struct CalibrationProgress {
  long evaluations, budget;
  double best_objective, elapsed_s;
};

/// Where a calibration keeps its finished runs, and what stops it.
struct CalibrationResume {
  RunJournal* journal = nullptr;            ///< runs found there are not run again (none: all run)
  const std::atomic<bool>* stop = nullptr;  ///< once set: RunCancelled, the journal kept whole
};

/// Runs the search (`jobs` threads: over combinations, or over a point's cells when there are
/// fewer combinations than jobs). The result does not depend on `jobs`, nor on how much of it
/// came from the journal (the search asks for the same runs whichever ran where). Throws
/// RunCancelled once resume.stop is set.
CalibrationResult calibrate(const CalibrationSpec& spec, int jobs,
                            const std::function<void(const CalibrationProgress&)>& progress,
                            CalibrationResume resume = {});

/// The fitted values as assignments (key, value text), in the order of spec.free (a free
/// paper_eta_scale among them: an experiment key, not a run parameter).
std::vector<Assignment> fitted_assignments(const CalibrationSpec& spec, const CalibrationResult& r);

}  // namespace rct
