// The integration methods as a family: each is one file under sim/integrators/ that registers
// itself by name (RCT_REGISTER_INTEGRATOR), as schemes do, and makes the run's PlantIntegrator.
// integrator.method names one; `rct list` shows them; tests/sim/integrator_contract_test.cpp runs
// every registered member through one contract.
#pragma once

#include <memory>
#include <string>

#include "rct/registry.hpp"
#include "rct/sim/plant_integrator.hpp"

namespace rct {

/// A registered integration method: how it advances the plant, and which of IntegratorParams'
/// settings it reads.
class IntegratorMethod {
 public:
  virtual ~IntegratorMethod() = default;
  /// Whether its steps adapt to the tolerances (then rtol, atol_q_rad, atol_qd_rad_s,
  /// max_steps_per_sample, restart_each_sample, first_step_s and reuse_step are its settings) or
  /// are fixed (then error_estimate is its check).
  virtual bool adaptive() const = 0;
  /// Whether integrator.substeps sets its steps per sample (rk4, euler; rk4x2 takes its own 2).
  virtual bool reads_substeps() const { return false; }
  /// Whether, at its default settings and the paper's T = 1 ms, it meets the accuracy rule: the
  /// uncompensated E_p, E_v and E_c within 1e-6 (relative) of a reference run at rtol 1e-10
  /// (docs/performance.md). A method offered for another reason (the paper era's schemes, BDF for
  /// stiff settings) says it does not; the contract test holds every member to its word.
  virtual bool accurate() const = 0;
  /// The plant integrator of one run, starting from (q0, qd0) at t0_s. Throws
  /// std::invalid_argument for settings it cannot take.
  virtual std::unique_ptr<PlantIntegrator> make(const ArmDynamics& plant,
                                                const IntegratorParams& params, const JointVec& q0,
                                                const JointVec& qd0, double t0_s) const = 0;
};

using IntegratorRegistry = Registry<IntegratorMethod>;

/// The registry of integration methods (adams, bdf, dopri, verner, rk4, rk4x2, euler, and any a
/// program adds).
IntegratorRegistry& integrator_methods();

/// The registered method `name`; throws std::invalid_argument "integrator method 'x' is not one
/// of: ..." (the registered names) otherwise.
std::unique_ptr<IntegratorMethod> integrator_method(const std::string& name);

#define RCT_REGISTER_INTEGRATOR(Type, name, description)                \
  [[maybe_unused]] static const bool rct_registered_integrator_##Type = \
      ::rct::integrator_methods().add(name, description, [] { return std::make_unique<Type>(); })

}  // namespace rct
