#include "rct/sim/plant_integrator.hpp"

#include <stdexcept>

#include "rct/sim/cvode_plant.hpp"
#include "rct/sim/erk_plant.hpp"
#include "rct/sim/fixed_step_plant.hpp"

namespace rct {

const char* to_string(IntegratorParams::Method m) {
  switch (m) {
    case IntegratorParams::Method::kAdams:
      return "adams";
    case IntegratorParams::Method::kBdf:
      return "bdf";
    case IntegratorParams::Method::kRk4:
      return "rk4";
    case IntegratorParams::Method::kRk4x2:
      return "rk4x2";
    case IntegratorParams::Method::kEuler:
      return "euler";
    case IntegratorParams::Method::kDormandPrince:
      return "dopri";
    case IntegratorParams::Method::kVerner:
      return "verner";
  }
  return "?";
}

IntegratorParams::Method parse_integrator_method(const std::string& s) {
  using M = IntegratorParams::Method;
  for (const auto m :
       {M::kAdams, M::kBdf, M::kDormandPrince, M::kVerner, M::kRk4, M::kRk4x2, M::kEuler})
    if (s == to_string(m)) return m;
  throw std::invalid_argument("integrator method '" + s +
                              "' is not one of: adams, bdf (CVODE), dopri, verner (ARKODE "
                              "ERKStep), rk4, rk4x2, euler (fixed step)");
}

bool is_cvode_method(IntegratorParams::Method m) {
  return m == IntegratorParams::Method::kAdams || m == IntegratorParams::Method::kBdf;
}

bool is_adaptive_method(IntegratorParams::Method m) {
  return is_cvode_method(m) || m == IntegratorParams::Method::kDormandPrince ||
         m == IntegratorParams::Method::kVerner;
}

std::unique_ptr<PlantIntegrator> make_plant_integrator(const ArmDynamics& plant,
                                                       const IntegratorParams& params,
                                                       const JointVec& q0, const JointVec& qd0,
                                                       double t0_s) {
  if (is_cvode_method(params.method))
    return std::make_unique<CvodePlant>(plant, params, q0, qd0, t0_s);
  if (is_adaptive_method(params.method))
    return std::make_unique<ErkPlant>(plant, params, q0, qd0, t0_s);
  return std::make_unique<FixedStepPlant>(plant, params, q0, qd0, t0_s);
}

}  // namespace rct
