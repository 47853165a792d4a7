// The level a learning scheme settles at over repeated cycles, and whether one scheme's level is
// ahead of another's by more than their spread: the baselines' comparison, where one cycle of
// one seed showed ties as wins.
#pragma once

#include <string>
#include <vector>

namespace rct {

/// A measure's converged level over seeds. Per seed, the median of its last n cycles; `level` is
/// the median of those, `lo` and `hi` the smallest and largest single cycle among them (the
/// spread over cycles and seeds). A seed whose last n cycles are not all finite (the run
/// diverged) counts in `diverged`, and then level, lo and hi are NaN.
struct ConvergedLevel {
  double level, lo, hi;
  int seeds = 0, diverged = 0;
};

/// per_seed[s][c]: the measure of cycle c + 1 at seed s; n >= 1 and every seed with at least n
/// cycles (throws std::invalid_argument otherwise).
ConvergedLevel converged_level(const std::vector<std::vector<double>>& per_seed, int n);

/// A row against a reference row: "ahead" when the row's whole spread lies below the reference's
/// (row.hi < ref.lo: every cycle of every seed better), "behind" when above, "tie" when the
/// spreads overlap, "diverged" when either diverged (the caller tells which). ratio = row.level /
/// ref.level (< 1: the row's level is lower).
struct Verdict {
  std::string verdict;
  double ratio;
};
Verdict compare_levels(const ConvergedLevel& row, const ConvergedLevel& ref);

}  // namespace rct
