// CVODE's variable-order BDF with Newton's method on a difference-quotient Jacobian
// (dq_jacobian.hpp) and a dense solver: for settings that make the loop stiff. At the defaults it
// misses the accuracy rule on E_v (5.4e-6, docs/performance.md).
#include "rct/sim/cvode_plant.hpp"
#include "rct/sim/integrator_method.hpp"

namespace rct {
namespace {
struct Bdf final : IntegratorMethod {
  bool adaptive() const override { return true; }
  bool accurate() const override { return false; }
  std::unique_ptr<PlantIntegrator> make(const ArmDynamics& plant, const IntegratorParams& params,
                                        const JointVec& q0, const JointVec& qd0,
                                        double t0_s) const override {
    return std::make_unique<CvodePlant>(plant, params, q0, qd0, t0_s, CvodePlant::Multistep::kBdf);
  }
};
}  // namespace
RCT_REGISTER_INTEGRATOR(Bdf, "bdf",
                        "CVODE BDF, Newton with a dense solver (adaptive; for stiff settings)");
}  // namespace rct
