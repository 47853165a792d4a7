#include "rct/metrics/quantile.hpp"

#include <algorithm>
#include <cmath>

namespace rct {

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double h = p * double(v.size() - 1);
  const std::size_t lo = std::size_t(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double frac = h - double(lo);
  return frac == 0.0 || v[hi] == v[lo] ? v[lo] : v[lo] + frac * (v[hi] - v[lo]);
}

}  // namespace rct
