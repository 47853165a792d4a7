// ARKODE's explicit Runge–Kutta stepper with Verner's 6(5) pair (erk_plant.hpp).
#include "rct/sim/erk_plant.hpp"
#include "rct/sim/integrator_method.hpp"

namespace rct {
namespace {
struct Verner final : IntegratorMethod {
  bool adaptive() const override { return true; }
  bool accurate() const override { return true; }
  std::unique_ptr<PlantIntegrator> make(const ArmDynamics& plant, const IntegratorParams& params,
                                        const JointVec& q0, const JointVec& qd0,
                                        double t0_s) const override {
    return std::make_unique<ErkPlant>(plant, params, q0, qd0, t0_s, ErkPlant::Table::kVerner);
  }
};
}  // namespace
RCT_REGISTER_INTEGRATOR(Verner, "verner", "ARKODE ERKStep, Verner 6(5) (adaptive)");
}  // namespace rct
