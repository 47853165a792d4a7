// CVODE's variable-order Adams–Moulton method with fixed-point iteration: the default and the
// reference (the closed loop is not stiff at the paper's gains, so no Jacobian is needed).
#include "rct/sim/cvode_plant.hpp"
#include "rct/sim/integrator_method.hpp"

namespace rct {
namespace {
struct Adams final : IntegratorMethod {
  bool adaptive() const override { return true; }
  bool accurate() const override { return true; }
  std::unique_ptr<PlantIntegrator> make(const ArmDynamics& plant, const IntegratorParams& params,
                                        const JointVec& q0, const JointVec& qd0,
                                        double t0_s) const override {
    return std::make_unique<CvodePlant>(plant, params, q0, qd0, t0_s,
                                        CvodePlant::Multistep::kAdams);
  }
};
}  // namespace
RCT_REGISTER_INTEGRATOR(
    Adams, "adams",
    "CVODE Adams-Moulton, fixed-point iteration: the default and the reference (adaptive)");
}  // namespace rct
