// The accurate fast path: RK4 with two steps per sample, the cheapest fixed-step setting that
// passes the accuracy rule at the paper's T (docs/performance.md), the same bits as rk4 with
// substeps = 2 (it ignores integrator.substeps), under a third of the default's cost.
#include "rct/sim/fixed_step_plant.hpp"
#include "rct/sim/integrator_method.hpp"

namespace rct {
namespace {
struct Rk4x2 final : IntegratorMethod {
  bool adaptive() const override { return false; }
  bool accurate() const override { return true; }
  std::unique_ptr<PlantIntegrator> make(const ArmDynamics& plant, const IntegratorParams& params,
                                        const JointVec& q0, const JointVec& qd0,
                                        double t0_s) const override {
    return std::make_unique<FixedStepPlant>(plant, params, q0, qd0, t0_s,
                                            FixedStepPlant::Rule::kRk4, 2);
  }
};
}  // namespace
RCT_REGISTER_INTEGRATOR(Rk4x2, "rk4x2", "RK4, two steps per sample: the accurate fast path");
}  // namespace rct
