// The Slotine–Li adaptive compensator (the equations and sources are in slotine_li.cpp), public so
// that tests can read its parameter estimate and its gains, and its parameters.
#pragma once

#include <string>

#include "rct/control/compensator.hpp"
#include "rct/control/computed_torque.hpp"
#include "rct/robot/arm_regressor.hpp"
#include "rct/task/path_task.hpp"

namespace rct {

enum class GammaScaling { kIdentity, kRegressor };
const char* to_string(GammaScaling g);
GammaScaling parse_gamma_scaling(const std::string& s);

/// Its gains: the `adaptive.*` keys.
struct AdaptiveParams {
  /// Adaptation gain. 1e4: below the tuned 1.3e4 (high gains) and 1.7e4 (low), whose stability
  /// edges are 1.9e4 and 2.2e4 (`rct tune --scheme slotine_li --guard-cycles 30 --guard-margin
  /// 0.1 --guard-ev-factor 1` at the other defaults).
  double gamma = 1e4;
  /// identity: Gamma = gamma I over the arm's 14 N parameters (42 on three joints), whose units
  /// span kg to N m;
  /// regressor: Gamma_ii = gamma g / c_i, c_i the mean square of regressor column i along the
  /// reference cycle and g their geometric mean (so gamma keeps its interval); unexcited columns
  /// (c_i below 1e-8 of the largest) are not adapted.
  GammaScaling gamma_scaling = GammaScaling::kIdentity;
  /// Composite adaptation (Slotine & Li 1989): the torque prediction error eps = W theta_hat -
  /// tau, both low-passed at composite_cutoff_hz, joins the update as - rho S W' eps (S: Gamma's
  /// scaling, so rho's effect does not move with gamma); 0: the 1987 law alone.
  double composite_weight = 0.0;
  double composite_cutoff_hz = 20.0;
};

/// The diagonal of the regressor-normalised Gamma: gamma g / c_i with c_i the mean over `points`
/// equally spaced times of one period of |Y_i(q_d, qd_d, qd_d, qdd_d)|^2 (column i, all joints)
/// and g the geometric mean of the c_i at least 1e-8 of the largest; the others get 0.
template <int N>
ArmParametersN<N> regressor_normalised_gamma(const ArmRegressorN<N>& regressor,
                                             const PathTask& task, double period_s, double gamma,
                                             int points = 400);

/// The law on an arm of N joints (its 14 N parameters), at the regressor's fixed sizes.
template <int N>
class SlotineLiAdaptationN final : public Compensator {
 public:
  /// Starts from the parameters of the controller's nominal model; Gamma = gamma I, no composite
  /// term (the 1987 law). Throws std::invalid_argument unless the model has N joints.
  SlotineLiAdaptationN(const ComputedTorque& controller, double gamma);
  /// Gamma = gamma diag(scale); the composite term's gain rho diag(scale) (rho = 0: off), and the
  /// first-order low-pass coefficient a in (0, 1] of its filtered regressor and torque (y += a
  /// (x - y) per sample).
  SlotineLiAdaptationN(const ComputedTorque& controller, double gamma,
                       const ArmParametersN<N>& scale, double composite_weight, double composite_a);

  void learn(const SampleView&) override {}
  /// Updates the estimate from this sample's s (and prediction error), then returns its torque
  /// minus the plain law's.
  void compensate(const SampleView& v, Compensation& c) override;

  /// theta_hat (arm_regressor.hpp's order).
  const ArmParametersN<N>& estimate() const { return theta_; }
  /// The filtered torque prediction error W_f theta_hat - tau_f of the last update (zero without
  /// the composite term or before its second sample).
  const VecN<N>& prediction_error() const { return eps_; }

 private:
  ComputedTorque controller_;  // the plain law and its nominal model
  ArmRegressorN<N> regressor_;
  ArmParametersN<N> theta_;
  double gamma_;
  ArmParametersN<N> gamma_scale_;  // Gamma = gamma_ diag(gamma_scale_)
  double rho_, a_;
  bool plain_;  // Gamma = gamma I and no composite term: the 1987 law, computed as such
  ArmRegressorMatrixN<N> y_, w_, w_f_;
  ArmParametersN<N> step_;
  // At the regressor's size, so that its products keep their fixed-size kernels.
  VecN<N> tau_prev_, tau_f_, q_prev_, qd_prev_, eps_ = VecN<N>::Zero();
  long samples_ = 0;
};

/// The built-in arm's (the tests read its estimate).
using SlotineLiAdaptation = SlotineLiAdaptationN<3>;

}  // namespace rct
