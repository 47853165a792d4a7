#include "rct/metrics/converged_level.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rct/metrics/quantile.hpp"

namespace rct {

ConvergedLevel converged_level(const std::vector<std::vector<double>>& per_seed, int n) {
  if (n < 1) throw std::invalid_argument("converged level: needs at least one cycle");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ConvergedLevel out{nan, nan, nan, int(per_seed.size()), 0};
  std::vector<double> levels;
  double lo = INFINITY, hi = -INFINITY;
  for (const std::vector<double>& cycles : per_seed) {
    if (cycles.size() < std::size_t(n))
      throw std::invalid_argument("converged level: a seed has fewer cycles than asked for");
    const std::vector<double> last(cycles.end() - n, cycles.end());
    if (!std::all_of(last.begin(), last.end(), [](double v) { return std::isfinite(v); })) {
      ++out.diverged;
      continue;
    }
    levels.push_back(quantile(last, 0.5));
    lo = std::min(lo, *std::min_element(last.begin(), last.end()));
    hi = std::max(hi, *std::max_element(last.begin(), last.end()));
  }
  if (out.diverged == 0 && !levels.empty()) {
    out.level = quantile(levels, 0.5);
    out.lo = lo;
    out.hi = hi;
  }
  return out;
}

Verdict compare_levels(const ConvergedLevel& row, const ConvergedLevel& ref) {
  if (row.diverged > 0 || ref.diverged > 0 || !std::isfinite(row.level) ||
      !std::isfinite(ref.level))
    return {"diverged", std::numeric_limits<double>::quiet_NaN()};
  const double ratio = row.level / ref.level;
  if (row.hi < ref.lo) return {"ahead", ratio};
  if (ref.hi < row.lo) return {"behind", ratio};
  return {"tie", ratio};
}

}  // namespace rct
