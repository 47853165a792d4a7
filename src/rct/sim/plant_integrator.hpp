// The plant's state and its advance from one controller sample to the next with the torque held
// (zero-order hold). One contract for every integration method: CVODE (cvode_plant.hpp), the
// default and the reference, and the fixed-step Runge–Kutta and Euler schemes of the paper's era
// (fixed_step_plant.hpp).
#pragma once

#include <memory>
#include <string>

#include "rct/robot/arm_dynamics.hpp"

namespace rct {

/// Integration settings. Defaults: CVODE Adams–Moulton with fixed-point iteration (the closed loop
/// is not stiff at the paper's gains, so no Jacobian is needed), rtol 2e-9 and absolute
/// tolerances of 2e-11 rad and 2e-9 rad/s: the loosest that keep the uncompensated E_p, E_v and
/// E_c within 1e-6 of a reference run at rtol 1e-10 (tests/accuracy_rule_test; at rtol 1e-8
/// E_v was 4e-6 off), far below the smallest errors the paper reports.
///
/// dopri (Dormand–Prince 5(4)) and verner (Verner 6(5)) are ARKODE's explicit Runge–Kutta stepper
/// with an embedded error estimate, under the same tolerances (erk_plant.hpp).
/// rk4 and euler take `substeps` equal steps of T / substeps per sample. The paper gives no
/// integrator; a simulation of its era most likely used such a fixed-step scheme, and the
/// compensated errors depend on it (docs/reproduction.md), so it is a parameter.
struct IntegratorParams {
  enum class Method { kAdams, kBdf, kRk4, kEuler, kDormandPrince, kVerner } method = Method::kAdams;
  double rtol = 2e-9;
  double atol_q_rad = 2e-11;
  double atol_qd_rad_s = 2e-9;
  long max_steps_per_sample = 20000;
  /// CVodeReInit at every sample (the input jumps there; restarting drops the multistep history
  /// built on the old input). false keeps the history and lets CVODE's error test handle the
  /// jump: fewer evaluations, measured in docs/performance.md.
  bool restart_each_sample = true;
  /// CVODE's first step after each restart; 0 lets CVODE estimate it (cvHin, which costs
  /// right-hand-side evaluations and, once learning has cut the error, picks steps near 1e-7 s
  /// that take five steps to grow out of). The error test still accepts or shrinks the step, so
  /// this choice moves cost, not accuracy: any value from 1e-6 to 3e-5 s saves 18% of the
  /// evaluations at T = 1 ms (docs/performance.md).
  double first_step_s = 3e-6;
  /// After a restart, start with the step CVODE last used (overrides first_step_s).
  bool reuse_step = false;
  int substeps = 1;  ///< fixed-step methods: steps per sample
};

const char* to_string(IntegratorParams::Method m);
/// "adams", "bdf" (CVODE), "dopri", "verner" (ARKODE ERKStep), "rk4", "euler" (fixed step);
/// throws std::invalid_argument otherwise.
IntegratorParams::Method parse_integrator_method(const std::string& s);
/// Whether the method is one of CVODE's.
bool is_cvode_method(IntegratorParams::Method m);
/// Whether the method adapts its steps to the tolerances (CVODE, ERKStep) or takes `substeps` fixed
/// steps per sample.
bool is_adaptive_method(IntegratorParams::Method m);

/// Plant state x = (q, qd), advanced sample by sample with the torque held.
class PlantIntegrator {
 public:
  virtual ~PlantIntegrator() = default;

  /// Integrates from the current time to t_next_s with tau held. The torque jump at the current
  /// time is never inside a step. Returns false (and sets error()) when the integration fails or
  /// meets a non-finite value.
  virtual bool advance(const JointVec& tau, double t_next_s) = 0;

  /// Replaces the plant's dynamics from the current time on (a payload picked up): the next
  /// advance() integrates the new ones; the state is kept.
  virtual void set_plant(const ArmDynamics& plant) = 0;

  /// Puts the plant at (q, qd) at the current time (the arm brought back to the start of a
  /// repeated task, as iterative learning control assumes); a solver with history restarts there.
  virtual void reset_state(const JointVec& q, const JointVec& qd) = 0;

  const JointVec& q() const { return q_; }
  const JointVec& qd() const { return qd_; }
  double time() const { return t_; }
  const std::string& error() const { return error_; }
  /// Right-hand-side evaluations and internal steps so far.
  long rhs_evaluations() const { return rhs_evals_; }
  long steps() const { return steps_; }

 protected:
  PlantIntegrator(const JointVec& q0, const JointVec& qd0, double t0_s)
      : q_(q0), qd_(qd0), t_(t0_s) {}
  JointVec q_, qd_;
  double t_;
  std::string error_;
  long rhs_evals_ = 0, steps_ = 0;
};

/// The integrator `params.method` names, starting from (q0, qd0) at t0_s.
std::unique_ptr<PlantIntegrator> make_plant_integrator(const ArmDynamics& plant,
                                                       const IntegratorParams& params,
                                                       const JointVec& q0, const JointVec& qd0,
                                                       double t0_s);

}  // namespace rct
