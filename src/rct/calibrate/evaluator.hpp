// The calibration's objective: a point's free values → every target row run at its seeds, the
// cells' log10 ratios to their targets, and their weighted RMS.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "rct/calibrate/calibration.hpp"
#include "rct/calibrate/run_journal.hpp"

namespace rct::calibrate_detail {

/// Median and IQR of a sample (+inf counts as the largest value; the IQR is NaN when only the
/// upper quartile diverged).
double median_of(const std::vector<double>& v);
double iqr_of(const std::vector<double>& v);

struct Evaluator {
  const CalibrationSpec& spec;
  std::atomic<long>& simulations;  ///< closed-loop runs so far, over every thread
  /// Finished runs, looked up before running and recorded after (none: every run runs).
  RunJournal* journal = nullptr;
  /// Once set, no run starts and the runs in flight stop (RunCancelled): SIGINT, SIGTERM.
  const std::atomic<bool>* stop = nullptr;

  /// The measures of one row at one seed.
  struct SeedRun {
    double ep = 0, ev = 0, ec = 0;
    bool diverged = false;
    double diverged_fraction = 1.0;  ///< t_div / run length
    double value(const std::string& m) const { return m == "Ep" ? ep : m == "Ev" ? ev : ec; }
  };

  /// The cell's configuration with the free run parameters at `values`.
  RunConfig config_at(const TargetCell& cell, const std::vector<std::string>& values) const;
  /// The factor on the paper's eta at `values`: free, or the experiment's own.
  double eta_scale(const std::vector<std::string>& values) const;
  /// How many seeds the cell's row runs at, at `values` (a free noise level may make it draw).
  int seeds_of(const TargetCell& cell, const std::vector<std::string>& values) const;
  SeedRun run_seed(const TargetCell& cell, const std::vector<std::string>& values, int seed) const;
  /// Every (row, seed) of `cells` at `values`, on up to `jobs` threads: runs[row][seed].
  std::vector<std::vector<SeedRun>> run_all(const std::vector<TargetCell>& cells,
                                            const std::vector<std::string>& values, int jobs) const;
  double log_ratio(const SeedRun& r, const TargetCell& t, const std::string& m) const;
  /// A row's measures over its seeds: the median in log10 (a diverged seed counts as +inf).
  static CellMeasures aggregate(const std::vector<SeedRun>& runs);
  /// The objective of per-cell log ratios (in the order of the targets' measures).
  double objective_of(const std::vector<double>& lr) const;
  /// Per target cell measure: sqrt(weight / total weight) * log ratio, whose norm is the
  /// objective.
  std::vector<double> weighted_residuals(const CalibrationPoint& p) const;
  /// How far the objective can move with the seeds.
  double seed_noise(const CalibrationPoint& p) const;
  /// The point's objective; rows filled with every target row's measures.
  CalibrationPoint evaluate(const std::vector<std::string>& values, int cell_jobs,
                            std::vector<CellMeasures>* rows = nullptr) const;
  /// Every row of `cells` at `values`, aggregated over its seeds.
  std::vector<CellMeasures> run_rows(const std::vector<TargetCell>& cells,
                                     const std::vector<std::string>& values, int jobs) const;
};

}  // namespace rct::calibrate_detail
