#include "rct/sim/plant_integrator.hpp"

#include <stdexcept>

#include "rct/sim/cvode_plant.hpp"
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
    case IntegratorParams::Method::kEuler:
      return "euler";
  }
  return "?";
}

IntegratorParams::Method parse_integrator_method(const std::string& s) {
  for (const auto m : {IntegratorParams::Method::kAdams, IntegratorParams::Method::kBdf,
                       IntegratorParams::Method::kRk4, IntegratorParams::Method::kEuler})
    if (s == to_string(m)) return m;
  throw std::invalid_argument("integrator method '" + s +
                              "' is not one of: adams, bdf (CVODE), rk4, euler (fixed step)");
}

bool is_cvode_method(IntegratorParams::Method m) {
  return m == IntegratorParams::Method::kAdams || m == IntegratorParams::Method::kBdf;
}

std::unique_ptr<PlantIntegrator> make_plant_integrator(const Chain3& plant,
                                                       const IntegratorParams& params,
                                                       const JointVec& q0, const JointVec& qd0,
                                                       double t0_s) {
  if (is_cvode_method(params.method))
    return std::make_unique<CvodePlant>(plant, params, q0, qd0, t0_s);
  return std::make_unique<FixedStepPlant>(plant, params, q0, qd0, t0_s);
}

}  // namespace rct
