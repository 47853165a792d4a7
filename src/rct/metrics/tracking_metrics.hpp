// The paper's tracking measures (eq. 18) and their variants.
#pragma once

#include <cmath>
#include <limits>
#include <string>

namespace rct {

/// Which reading of eq. 18 the columns Ep, Ev, Ec carry. The extracted formula is ambiguous
/// between a sum of norms and a sum of squared norms; the paper's magnitudes and its
/// low/high-gain ratio fit squares (docs/model.md, Simulation), hence the default.
enum class MetricReading { kSquared, kNorm };
const char* to_string(MetricReading r);
MetricReading parse_metric_reading(const std::string& s);

/// Accumulates one error norm ||e_k|| over the measured samples.
class NormAccumulator {
 public:
  void add(double norm) {
    sum_ += norm;
    sum_sq_ += norm * norm;
    max_ = std::max(max_, norm);
    ++count_;
  }
  double sum() const { return sum_; }
  double sum_squared() const { return sum_sq_; }
  double rms() const { return count_ ? std::sqrt(sum_sq_ / count_) : 0.0; }
  double max() const { return max_; }
  long count() const { return count_; }
  double reading(MetricReading r) const { return r == MetricReading::kSquared ? sum_sq_ : sum_; }

 private:
  double sum_ = 0.0, sum_sq_ = 0.0, max_ = 0.0;
  long count_ = 0;
};

/// E_p (joint position, rad), E_v (joint velocity, rad/s), E_c (end point, m).
struct TrackingMetrics {
  NormAccumulator position, velocity, cartesian;
};

}  // namespace rct
