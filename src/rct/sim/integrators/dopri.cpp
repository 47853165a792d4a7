// ARKODE's explicit Runge–Kutta stepper with the Dormand–Prince 5(4) pair: a one-step adaptive
// method, which pays nothing for the torque jump at a sample (erk_plant.hpp).
#include "rct/sim/erk_plant.hpp"
#include "rct/sim/integrator_method.hpp"

namespace rct {
namespace {
struct Dopri final : IntegratorMethod {
  bool adaptive() const override { return true; }
  bool accurate() const override { return true; }
  std::unique_ptr<PlantIntegrator> make(const ArmDynamics& plant, const IntegratorParams& params,
                                        const JointVec& q0, const JointVec& qd0,
                                        double t0_s) const override {
    return std::make_unique<ErkPlant>(plant, params, q0, qd0, t0_s,
                                      ErkPlant::Table::kDormandPrince);
  }
};
}  // namespace
RCT_REGISTER_INTEGRATOR(Dopri, "dopri", "ARKODE ERKStep, Dormand-Prince 5(4) (adaptive)");
}  // namespace rct
