// The Slotine–Li adaptive compensator (the equations and source are in slotine_li.cpp), public so
// that tests can read its parameter estimate.
#pragma once

#include "rct/control/computed_torque.hpp"
#include "rct/robot/arm_regressor.hpp"
#include "rct/schemes/compensator.hpp"

namespace rct {

class SlotineLiAdaptation final : public Compensator {
 public:
  /// Starts from the parameters of the controller's nominal model; gamma: Gamma = gamma I.
  SlotineLiAdaptation(const ComputedTorque& controller, double gamma);

  void learn(const SampleView&) override {}
  /// Updates the estimate from this sample's s, then returns its torque minus the plain law's.
  void compensate(const SampleView& v, Compensation& c) override;

  /// theta_hat (arm_regressor.hpp's order).
  const ArmParameters& estimate() const { return theta_; }

 private:
  ArmDynamics nominal_;  // the controller's nominal model
  ArmRegressor regressor_;
  ArmParameters theta_;
  double gamma_;
  ArmRegressorMatrix y_;
};

}  // namespace rct
