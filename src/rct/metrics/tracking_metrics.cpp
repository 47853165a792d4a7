#include "rct/metrics/tracking_metrics.hpp"

#include <stdexcept>

namespace rct {

const char* to_string(MetricReading r) { return r == MetricReading::kSquared ? "squared" : "norm"; }

MetricReading parse_metric_reading(const std::string& s) {
  if (s == "squared") return MetricReading::kSquared;
  if (s == "norm") return MetricReading::kNorm;
  throw std::invalid_argument("metric reading '" + s + "' is not one of: squared, norm");
}

}  // namespace rct
