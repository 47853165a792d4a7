// Calibration files (TOML, `rct calibrate FILE`): which experiment, which of its cells are the
// targets, which parameters are free and within which bounds, and the search budget.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "rct/experiment/reproduce.hpp"

namespace rct {

/// One target row of the experiment and the measures of it that are fitted.
struct TargetCell {
  std::size_t config = 0;             ///< index into the experiment's configurations
  std::vector<std::string> measures;  ///< Ep, Ev, Ec
  double weight = 1.0;                ///< of each of its measures in the objective
  PaperValues target;                 ///< the values fitted to (and, for a network row, its eta)
};

/// A free parameter: continuous in [lo, hi] (searched on a log10 or linear axis), or discrete
/// (values enumerated).
struct FreeParameter {
  std::string key;  ///< an `rct params` key
  bool discrete = false;
  double lo = 0, hi = 0;
  bool log_scale = false;
  std::vector<std::string> values;  ///< discrete: the choices, as parameter text
  /// Search coordinate <-> parameter value (continuous only).
  double to_axis(double v) const { return log_scale ? std::log10(v) : v; }
  double from_axis(double x) const { return log_scale ? std::pow(10.0, x) : x; }
};

/// The search: per combination of discrete values, a global NLopt pass then a local polish over
/// the continuous parameters (as the eta tuner); then a profile of the objective along each free
/// parameter through the optimum.
struct CalibrationSearch {
  std::string global_algorithm = "GN_DIRECT_L";
  int global_evals = 40;
  std::string local_algorithm = "LN_BOBYQA";
  int local_evals = 20;
  int profile_points = 9;  ///< per continuous parameter, evenly on its axis
  int profile_rounds = 3;  ///< profiles redrawn through a better point they found, at most
  /// log10 ratio a diverged or non-positive cell scores (plus up to 1 the earlier it diverged):
  /// finite, so NLopt never sees NaN or inf, and beyond any plausible miss.
  double diverged_log_ratio = 4.0;
  /// A parameter whose profile rises by less than this (RMS decades) is reported as not pinned
  /// down by the targets.
  double identified_rise = 0.05;
};

struct CalibrationSpec {
  std::string source;  ///< the calibration file
  ExperimentPlan plan;
  std::string targets_source;  ///< the values file the targets came from
  std::vector<TargetCell> targets;
  bool eta_tuned = false;  ///< false: network rows run at the target values' own eta and alpha
  std::vector<FreeParameter> free;
  CalibrationSearch search;
  /// Every other row of the experiment that has values in the targets file: not fitted, judged.
  std::vector<TargetCell> held_out;
  /// Rows that repeat a target row exactly (Table 3's B/v is Table 1's): (row, index into
  /// targets). Neither held out nor run again; marked fitted like their target.
  std::vector<std::pair<std::size_t, std::size_t>> duplicates;
};

/// Reads and validates a calibration file; `quick` applies its [quick] table (a smaller budget
/// and, optionally, fewer free parameters). Every error is a ConfigError naming file, line and key,
/// raised before anything runs.
CalibrationSpec load_calibration(const std::filesystem::path& file, bool quick);

}  // namespace rct
