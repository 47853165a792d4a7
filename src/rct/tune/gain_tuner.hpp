// Tunes one positive gain of a configuration with NLopt, in log10 (the paper's "eta optimized",
// generalised to any scheme's learning gain: eta, an integral gain, an adaptation gain, ...).
#pragma once

#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace rct {

/// The search: the gain in an interval (given as log10), a global pass of global_evals
/// evaluations, then a local polish of local_evals from the best point, on log10(gain) or, with
/// scale "linear", on the gain itself. Algorithms are NLopt names: a derivative-free global one
/// (GN_*) and a derivative-free local one (LN_*); or the tuner's own GRID (global_evals points
/// evenly spaced on the axis, from the smallest gain up, ending after two diverging points past a
/// finite best) and GOLDEN (golden section over one grid spacing, or a quarter decade after an
/// NLopt pass, either side of the best; it needs a global pass). On the linear axis every length
/// the log axis counts in decades (the local pass's first step, its tolerance, golden section's
/// bracket, the bound test) is the same fraction of the interval. The defaults are deterministic
/// and were chosen by a measured comparison (docs/tuning.md).
struct TunerParams {
  double log10_lo = -6.0;  ///< the interval of log10(eta), the network schemes' gain
  double log10_hi = -1.0;
  /// Intervals of log10 for other gains, by parameter key ([tuner.bounds] in experiment files);
  /// a gain not listed keeps its scheme's own interval.
  std::map<std::string, std::pair<double, double>> bounds;
  int global_evals = 18;
  int local_evals = 10;
  std::string global_algorithm = "GN_DIRECT_L";
  std::string local_algorithm = "LN_BOBYQA";
  std::string objective = "Ep";  ///< Ep, Ev or Ec of the measured cycle
  /// The axis candidates are spaced on: "log" (log10 of the gain, for a gain spanning decades) or
  /// "linear" (the gain itself, for one known within a decade).
  std::string scale = "log";
  /// The stability guard, the same for every scheme (all 0: off). A candidate that would become
  /// the search's best must also run guard_cycles cycles of the task without diverging, and so
  /// must the gain guard_margin decades above it (a gain margin: the tuned gain is not on a knife
  /// edge); when guard_ev_factor > 0 it must keep the measured cycle's E_v within guard_ev_factor
  /// times the uncompensated controller's. One that fails is scored as diverged and never chosen.
  int guard_cycles = 0;
  double guard_margin = 0.0;  ///< decades (log10 of the gain ratio)
  double guard_ev_factor = 0.0;

  bool guarded() const { return guard_cycles > 0 || guard_margin > 0 || guard_ev_factor > 0; }
};

/// One evaluation of the objective at one gain value.
struct TuneEvaluation {
  double value = 0.0;
  double objective = 0.0;  ///< the measure (NaN when diverged)
  bool diverged = false;
  double diverged_at_s = 0.0;
  double score = 0.0;        ///< what NLopt saw: log10(objective), or the divergence penalty
  double ev = std::nan("");  ///< E_v of the measured cycle (for the guard's E_v bound)
  /// The stability guard's verdict: "" (not asked: guard off, diverged, or no better than the
  /// best so far), "ok", "unstable" (diverged within the guard's cycles, at guard_diverged_at_s),
  /// "margin" (stable, but the gain guard_margin decades above diverged, at guard_diverged_at_s)
  /// or "Ev" (E_v above the bound). Anything but "" and "ok" rejects the candidate.
  std::string guard;
  double guard_diverged_at_s = 0.0;
  /// The gain whose long run diverged: this one ("unstable") or the one guard_margin decades above
  /// ("margin"); NaN otherwise.
  double guard_unstable_value = std::nan("");
  int guard_simulations = 0;  ///< simulations the guard ran for this candidate

  bool rejected() const { return !guard.empty() && guard != "ok"; }
};

struct TuneResult {
  TuneEvaluation best;
  std::vector<TuneEvaluation> trace;  ///< every distinct evaluation, in order
  int evaluations = 0;                ///< distinct simulations run (cache hits excluded)
  bool found = false;                 ///< false when every evaluation diverged (or was rejected)
  /// The stability edge as the search saw it: the smallest gain above the best that diverged,
  /// within the run ("diverged") or over the guard's cycles ("unstable": a candidate or its margin
  /// gain). The true edge lies at or below it (NaN: none diverged within the bound); under a guard
  /// with a margin it lies above best x 10^margin, which ran stable.
  double edge_value = std::nan("");
  std::string edge_reason;
  /// The smallest gain above the best that the guard's E_v bound rejected (NaN: none): a limit of
  /// the protocol, not of stability.
  double ev_limit_value = std::nan("");
  int guard_simulations = 0;  ///< simulations the guard ran, over the whole search
  bool on_bound =
      false;         ///< the best lies within 0.01 decades (linear: the same fraction) of a bound
  int rejected = 0;  ///< candidates the guard rejected
};

/// Evaluates the configuration at one gain value; returns the measure or diverged + time.
using GainObjective = std::function<TuneEvaluation(double value)>;

/// The stability guard: sets e.guard (and e.guard_diverged_at_s) for a finite candidate.
using GainGuard = std::function<void(TuneEvaluation& e)>;

/// An interval of log10(gain).
struct Log10Interval {
  double lo = 0.0, hi = 0.0;
};

/// Throws std::invalid_argument naming the culprit for bad bounds, budgets or algorithm names
/// ("tuner budget: ...", "tuner local algorithm 'X': ...").
void validate(const TunerParams& p);

/// The part of validate() any NLopt search shares (the calibration's too): NLopt algorithm names
/// (not the tuner's own GRID and GOLDEN) and the budget, in words without the "tuner " prefix
/// ("budget: ...", "global algorithm 'X': ...").
void validate_search(const std::string& global_algorithm, const std::string& local_algorithm,
                     int global_evals, int local_evals);

/// Runs the search over value in `in` (an interval of log10(value)), on p.scale's axis.
/// `run_length_s` scales the divergence penalty: NLopt never sees NaN or inf; a diverged run scores
/// 20 + 10 (1 - t_div / run_length) + (x - lo), finite and growing into the diverging region, above
/// any log10 measure of a finite run (x - lo counted in decades, or in the same fraction of a
/// linear interval). A candidate the guard rejects scores 20 + (x - lo), as a run diverging at its
/// very end. The guard is asked only of candidates better than the best so far (the only ones that
/// could be chosen).
TuneResult tune_gain(const GainObjective& f, const TunerParams& p, Log10Interval in,
                     double run_length_s, const GainGuard& guard = {});

}  // namespace rct
