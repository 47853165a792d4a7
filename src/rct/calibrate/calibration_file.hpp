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
  std::string key;  ///< an `rct params` key, or kPaperEtaScaleKey
  /// The experiment's own paper_eta_scale rather than a run parameter: it scales every network
  /// row's paper eta, and best.toml writes it as that top-level key.
  bool experiment_key = false;
  bool discrete = false;
  double lo = 0, hi = 0;
  bool log_scale = false;
  std::vector<std::string> values;  ///< discrete: the choices, as parameter text
  /// Search coordinate <-> parameter value (continuous only).
  double to_axis(double v) const { return log_scale ? std::log10(v) : v; }
  double from_axis(double x) const { return log_scale ? std::pow(10.0, x) : x; }
};

/// The search. Per combination of discrete values: a global NLopt pass over the continuous
/// parameters, then a local refinement from each of its `local_starts` best distinct points
/// (multi-start): each run of the local algorithm stops when its step falls below `xtol` of every
/// range, and is restarted from its result until a restart improves the objective by less than
/// `ftol`, with `local_evals` as a cap per start. Then a profile along each free
/// parameter that re-optimises the others at every point, and the residuals' Jacobian there.
/// The local algorithm name for Levenberg-Marquardt on the residuals (not an NLopt algorithm).
inline constexpr const char* kLeastSquares = "levenberg_marquardt";

struct CalibrationSearch {
  std::string global_algorithm = "GN_DIRECT_L";
  int global_evals = 40;
  std::string local_algorithm = "LN_BOBYQA";
  int local_evals = 200;  ///< cap per local start (it normally stops on ftol/xtol first)
  int local_starts = 3;   ///< local refinements per combination, from the global pass's best
  /// Two global points are distinct starts when they differ by at least this fraction of some
  /// parameter's range.
  double start_separation = 0.1;
  /// Local stop: a restart of the local algorithm from its own result improves the objective by
  /// less than this (RMS decades).
  double ftol = 1e-6;
  /// Local stop of each run: every parameter's step below this fraction of its range (BOBYQA's
  /// final trust-region radius).
  double xtol = 1e-5;
  int profile_points = 9;   ///< per continuous parameter, evenly on its axis
  int profile_evals = 100;  ///< cap of the re-optimisation of the others at each profile point
  int profile_rounds = 3;   ///< profiles redrawn through a better point they found, at most
  /// Profiles re-optimise within every combination whose best is within the pinned-down threshold
  /// of the optimum (the others cannot bring a profile point within it), at most this many.
  int profile_combinations = 4;
  double jacobian_step = 1e-3;  ///< finite-difference step, as a fraction of each range
  /// log10 ratio a diverged or non-positive cell scores (plus up to 1 the earlier it diverged):
  /// finite, so NLopt never sees NaN or inf, and beyond any plausible miss.
  double diverged_log_ratio = 4.0;
  /// A parameter whose profile rises by less than this (RMS decades), or than the objective's
  /// seed noise if that is larger, is reported as not pinned down by the targets.
  double identified_rise = 0.05;
};

struct CalibrationSpec {
  std::string source;  ///< the calibration file
  ExperimentPlan plan;
  std::string targets_source;  ///< the values file the targets came from
  std::vector<TargetCell> targets;
  bool gain_tuned = false;  ///< eta = "tuned": every row's learning gain tuned; false: network rows
                            ///< run at the target values' own eta and alpha
  /// Rows whose run draws from a seed (TableConfig::seeded) run at this many seeds (at_seed: the
  /// row's own and the next ones); a cell's log ratio is the median over them.
  int seeds = 1;
  std::vector<FreeParameter> free;
  /// [fixed]: values the file states instead of fitting (an unidentifiable knob held at its
  /// source's value), set on every row and written into best.toml's [base] like the experiment's.
  std::vector<Assignment> fixed;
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

/// The calibration file's tables and keys as declared (`rct formats calibration`).
std::vector<TomlFormatDoc> calibration_file_docs();

}  // namespace rct
