// The sampled-data closed loop: plant (CVODE), computed-torque controller, compensation scheme,
// online learning, and the paper's measures.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "rct/sim/run_config.hpp"

namespace rct {

/// Everything known at one controller sample t_k (tau is NaN at the final sample, where no
/// torque is computed).
struct SampleRecord {
  double t_s;
  const JointReference* ref;
  const Vec3* x_desired;
  JointVec q, qd;  ///< the true state (the measurements the controller sees may differ)
  Vec3 x;
  JointVec tau;          ///< the torque the controller computed at t_k
  JointVec tau_applied;  ///< the torque applied over [t_k, t_k+1): delayed and saturated
  const Eigen::VectorXd* network_output;  ///< null for a scheme without network
};

/// Receives every sample of a run (for time series); never called by default.
class SampleObserver {
 public:
  virtual ~SampleObserver() = default;
  virtual void on_sample(const SampleRecord& r) = 0;
};

struct RunResult {
  bool diverged = false;
  double diverged_at_s = 0.0;
  std::string message;  ///< why it diverged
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

/// The plant's arm without payload: the PUMA 560 with the configuration's friction settings.
Chain3 plant_arm(const RunConfig& cfg);

/// The run's computed-torque controller: cfg's gains on the nominal model of plant_arm(cfg).
ComputedTorque run_controller(const RunConfig& cfg);

/// Runs one configuration. Throws std::invalid_argument for a configuration the loop cannot run
/// (unknown scheme or signal, a period that is not a whole number of samples, ...); a run that
/// blows up is a result (RunResult::diverged), not an exception.
RunResult run_closed_loop(const RunConfig& cfg, SampleObserver* observer = nullptr);

}  // namespace rct
