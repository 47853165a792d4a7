// Quantiles of a sample, for the summaries the reports print.
#pragma once

#include <vector>

namespace rct {

/// Quantile p in [0, 1] by linear interpolation between order statistics (Hyndman–Fan type 7,
/// R's default; p = 0.5 is the median). Infinite values sort last and stay infinite (an exact
/// order statistic is returned as it is, never as x + 0 * inf). NaN for an empty sample.
double quantile(std::vector<double> v, double p);

}  // namespace rct
