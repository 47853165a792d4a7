// The three-joint arm's dynamics as the simulation evaluates them, for the plant's right-hand
// side and the controller's nominal model alike: the generated closed form (puma3_closed_form.hpp)
// where the chain has the PUMA 560's twists and gravity along its first axis, or the prepared
// recursive Newton–Euler chain (chain_dynamics.hpp), the generic formulation and the reference.
// Both include rotor inertia and friction as the chain says; they agree to rounding
// (tests/robot/puma3_closed_form_test.cpp: 1e-12).
#pragma once

#include <string>

#include "rct/robot/chain_dynamics.hpp"
#include "rct/robot/puma3_closed_form.hpp"
#include "rct/robot/puma560.hpp"

namespace rct {

enum class DynamicsForm { kClosedForm, kRne };

/// "closed_form", "rne"; parse throws std::invalid_argument naming the word and the choices.
const char* to_string(DynamicsForm f);
DynamicsForm parse_dynamics_form(const std::string& s);

/// Why the closed form does not describe `chain` (a twist or the gravity direction), or "" when
/// it does.
std::string closed_form_mismatch(const Chain3& chain);

/// Puma3Parameters of a chain (its lengths, inertial parameters and gravity).
Puma3Parameters closed_form_parameters(const Chain3& chain);

class ArmDynamics {
 public:
  /// Throws std::invalid_argument when the closed form is asked for a chain it does not describe.
  explicit ArmDynamics(const Chain3& chain, DynamicsForm form = DynamicsForm::kClosedForm);

  const Chain3& chain() const { return rne_.chain(); }
  DynamicsForm form() const { return form_; }

  /// D(q) (rotor inertia included) and h(q, qd) = C(q, qd) qd + G(q).
  void mass_and_bias(const JointVec& q, const JointVec& qd, JointMat& d, JointVec& h) const;
  /// f(qd).
  JointVec friction(const JointVec& qd) const { return rne_.friction(qd); }
  /// qdd = D^{-1} (tau - h - f).
  JointVec forward(const JointVec& q, const JointVec& qd, const JointVec& tau) const;
  /// tau = D(q) u + h(q, qd) + f(qd).
  JointVec inverse(const JointVec& q, const JointVec& qd, const JointVec& u) const;

 private:
  ChainDynamics<kJoints> rne_;
  DynamicsForm form_;
  Puma3Coefficients coefficients_{};
  JointVec rotor_;  // Jm G^2, zero when the chain leaves rotor inertia out
  std::array<double, kJoints> offset_{};
};

}  // namespace rct
