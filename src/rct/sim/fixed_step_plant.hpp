// Fixed-step explicit integration of the plant: classic fourth-order Runge–Kutta or forward
// Euler, `substeps` equal steps per sample, the torque held over the sample.
#pragma once

#include "rct/robot/arm_dynamics.hpp"
#include "rct/sim/plant_integrator.hpp"

namespace rct {

/// x' = (qd, D^{-1}(tau - h - f)) stepped with h = (t_next - t) / substeps. RK4: the classic
/// four-stage tableau (Butcher 1/2, 1/2, 1; weights 1/6, 1/3, 1/3, 1/6); Euler: x += h f(x).
/// Constructor throws std::invalid_argument for a CVODE method or substeps < 1.
class FixedStepPlant final : public PlantIntegrator {
 public:
  FixedStepPlant(const ArmDynamics& plant, const IntegratorParams& params, const JointVec& q0,
                 const JointVec& qd0, double t0_s);
  bool advance(const JointVec& tau, double t_next_s) override;
  void set_plant(const ArmDynamics& plant) override;
  void reset_state(const JointVec& q, const JointVec& qd) override;

 private:
  ArmDynamics plant_;
  bool rk4_;
  int substeps_;
};

}  // namespace rct
