// Forward Euler, integrator.substeps equal steps per sample: the crudest scheme of the paper's era.
#include "rct/sim/fixed_step_plant.hpp"
#include "rct/sim/integrator_method.hpp"

namespace rct {
namespace {
struct Euler final : IntegratorMethod {
  bool adaptive() const override { return false; }
  bool accurate() const override { return false; }
  bool reads_substeps() const override { return true; }
  std::unique_ptr<PlantIntegrator> make(const ArmDynamics& plant, const IntegratorParams& params,
                                        const JointVec& q0, const JointVec& qd0,
                                        double t0_s) const override {
    return std::make_unique<FixedStepPlant>(plant, params, q0, qd0, t0_s,
                                            FixedStepPlant::Rule::kEuler, params.substeps);
  }
};
}  // namespace
RCT_REGISTER_INTEGRATOR(Euler, "euler",
                        "forward Euler, integrator.substeps fixed steps per sample");
}  // namespace rct
