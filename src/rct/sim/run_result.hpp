// What one run of the loop returns: its measures, its learning curves, whether and where it
// diverged, and what it cost.
#pragma once

#include <string>
#include <vector>

#include "rct/metrics/tracking_metrics.hpp"

namespace rct {

struct RunResult {
  bool diverged = false;
  double diverged_at_s = 0.0;
  std::string message;  ///< why it diverged
  std::string warning;  ///< the integrator's first warning (IntegratorParams::error_estimate)
  TrackingMetrics metrics;
  /// E_p of every cycle c = 1..cycles (samples (c-1)N+1 .. cN, the measured window's shape):
  /// the learning curve of schemes that converge over cycles. Cycles after a divergence are empty.
  std::vector<NormAccumulator> cycle_position;
  std::vector<NormAccumulator> cycle_velocity;  ///< E_v of every cycle, likewise
  long samples = 0;
  long rhs_evaluations = 0;
  long integrator_steps = 0;
  double wall_s = 0.0;
};

}  // namespace rct
