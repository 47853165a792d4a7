#include "rct/sim/integrator_method.hpp"

#include <stdexcept>

namespace rct {

IntegratorRegistry& integrator_methods() {
  static IntegratorRegistry registry("integrator method");
  return registry;
}

std::unique_ptr<IntegratorMethod> integrator_method(const std::string& name) {
  if (!integrator_methods().contains(name))
    throw std::invalid_argument("integrator method '" + name +
                                "' is not one of: " + integrator_methods().names_joined());
  return integrator_methods().make(name);
}

void check_joint_count(const ArmDynamics& plant, const JointVec& q, const JointVec& qd,
                       const char* what) {
  if (q.size() != plant.joints() || qd.size() != plant.joints())
    throw std::invalid_argument(std::string(what) + ": a state of " + std::to_string(q.size()) +
                                " and " + std::to_string(qd.size()) + " joints for an arm of " +
                                std::to_string(plant.joints()));
}

const char* torque_size_mismatch(const JointVec& tau, int joints) {
  return tau.size() == joints ? nullptr : "the torque has another joint count than the arm";
}

std::unique_ptr<PlantIntegrator> make_plant_integrator(const ArmDynamics& plant,
                                                       const IntegratorParams& params,
                                                       const JointVec& q0, const JointVec& qd0,
                                                       double t0_s) {
  return integrator_method(params.method)->make(plant, params, q0, qd0, t0_s);
}

}  // namespace rct
