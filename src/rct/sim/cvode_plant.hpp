// The plant as an ODE integrated by SUNDIALS CVODE under a zero-order-hold input.
#pragma once

#include <memory>
#include <string>

#include "rct/robot/puma560.hpp"

namespace rct {

/// CVODE settings. Defaults: Adams–Moulton with fixed-point iteration (the closed loop is not
/// stiff at the paper's gains, so no Jacobian is needed), rtol 1e-8 and absolute tolerances of
/// 1e-10 rad and 1e-8 rad/s: three orders below the smallest errors the paper reports per sample,
/// so integration error never shows in E_p (tests/closed_loop_test checks this against a run
/// 100x tighter and against fixed-step RK4).
struct IntegratorParams {
  enum class Method { kAdams, kBdf } method = Method::kAdams;
  double rtol = 1e-8;
  double atol_q_rad = 1e-10;
  double atol_qd_rad_s = 1e-8;
  long max_steps_per_sample = 20000;
  /// CVodeReInit at every sample (the input jumps there; restarting drops the multistep history
  /// built on the old input). false keeps the history and lets CVODE's error test handle the
  /// jump: fewer evaluations, measured in the README ("Performance").
  bool restart_each_sample = true;
  /// After a restart, start with the step CVODE last used instead of its own estimate of h0
  /// (which costs right-hand-side evaluations).
  bool reuse_step = false;
};

const char* to_string(IntegratorParams::Method m);
IntegratorParams::Method parse_integrator_method(const std::string& s);

/// Plant state x = (q, qd) and its integration from one sample to the next with the torque held.
///
/// Per sample (see NOTES in README, "Integration"): the torque changes at every sample, so the
/// solver restarts there (CVodeReInit) and may not step past the next sample (CVodeSetStopTime):
/// the integrated input is exactly the held one. Owns every SUNDIALS object (RAII); one instance
/// per concurrent simulation.
class CvodePlant {
 public:
  CvodePlant(const Chain3& plant, const IntegratorParams& params, const JointVec& q0,
             const JointVec& qd0, double t0_s);
  ~CvodePlant();
  CvodePlant(const CvodePlant&) = delete;
  CvodePlant& operator=(const CvodePlant&) = delete;

  /// Integrates from the current time to t_next_s with tau held. Returns false (and sets
  /// error()) when CVODE fails or the right-hand side meets a non-finite value.
  bool advance(const JointVec& tau, double t_next_s);

  const JointVec& q() const { return q_; }
  const JointVec& qd() const { return qd_; }
  double time() const { return t_; }
  const std::string& error() const { return error_; }
  /// Right-hand-side evaluations and internal steps so far (summed over restarts).
  long rhs_evaluations() const { return rhs_evals_; }
  long steps() const { return steps_; }

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  JointVec q_, qd_;
  double t_, t0_;
  bool params_restart_, reuse_step_;
  double last_step_ = 0.0;
  std::string error_;
  long rhs_evals_ = 0, steps_ = 0;
  long rhs_evals_base_ = 0, steps_base_ = 0;  // totals before the current CVODE counters
};

}  // namespace rct
