// An arm's dynamics as the simulation evaluates them, for the plant's right-hand side and the
// controller's nominal model alike: for the PUMA 560's first three links the generated closed form
// (puma3_closed_form.hpp), where the chain has their twists and gravity along the first axis; for
// any chain of 2 to 7 joints the prepared recursive Newton–Euler one (chain_dynamics.hpp), the
// generic formulation and the reference. Both include rotor inertia and friction as the chain
// says; they agree to rounding (tests/robot/puma3_closed_form_test.cpp: 1e-12). The joint vectors
// are the loop's (JointVec, sized by the arm); the arithmetic runs at the chain's fixed size.
#pragma once

#include <stdexcept>
#include <string>
#include <variant>

#include "rct/robot/any_chain.hpp"
#include "rct/robot/arm_description.hpp"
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
/// The same for a chain of any count (one of other than three joints has no closed form).
std::string closed_form_mismatch(const AnyChain& chain);

/// Puma3Parameters of a chain (its lengths, inertial parameters and gravity).
Puma3Parameters closed_form_parameters(const Chain3& chain);

class ArmDynamics {
 public:
  /// A chain of 2 to 7 joints; by default the closed form for three and Newton–Euler for any other
  /// count. Throws std::invalid_argument when the closed form is asked for a chain it does not
  /// describe (another count, other twists or gravity).
  template <int N>
  explicit ArmDynamics(const SerialChain<N>& chain,
                       DynamicsForm form = N == 3 ? DynamicsForm::kClosedForm : DynamicsForm::kRne);
  /// The chain a run configuration holds, of the count it holds.
  ArmDynamics(const AnyChain& chain, DynamicsForm form);

  /// The three-joint chain (std::logic_error for an arm of another count).
  const Chain3& chain() const;
  /// The chain, of any joint count.
  AnyChain any_chain() const;
  /// The chain's links and geometry as a description of any joint count (without the chain's
  /// switches: rotor inertia, friction and its smoothing).
  ArmDescription description() const;
  int joints() const { return int(rne_.index()) + kMinJoints; }
  DynamicsForm form() const { return form_; }

  /// D(q) (rotor inertia included) and h(q, qd) = C(q, qd) qd + G(q).
  void mass_and_bias(const JointVec& q, const JointVec& qd, JointMat& d, JointVec& h) const;
  /// f(qd).
  JointVec friction(const JointVec& qd) const;
  /// qdd = D^{-1} (tau - h - f).
  JointVec forward(const JointVec& q, const JointVec& qd, const JointVec& tau) const;
  /// tau = D(q) u + h(q, qd) + f(qd).
  JointVec inverse(const JointVec& q, const JointVec& qd, const JointVec& u) const;

 private:
  // The closed form's coefficients (three joints and form_ == kClosedForm).
  void prepare_closed_form();
  // The closed form's D and h, at fixed size (its arithmetic keeps its bits).
  void closed_form(const JointVec& q, const JointVec& qd, Mat3& d, Vec3& h) const;
  const ChainDynamics<3>& rne3() const { return *std::get_if<ChainDynamics<3>>(&rne_); }

  // One alternative per joint count, in order from kMinJoints (joints() relies on it).
  std::variant<ChainDynamics<2>, ChainDynamics<3>, ChainDynamics<4>, ChainDynamics<5>,
               ChainDynamics<6>, ChainDynamics<7>>
      rne_;
  DynamicsForm form_;
  Puma3Coefficients coefficients_{};
  Vec3 rotor_ = Vec3::Zero();  // Jm G^2, zero when the chain leaves rotor inertia out
  std::array<double, 3> offset_{};
};

template <int N>
ArmDynamics::ArmDynamics(const SerialChain<N>& chain, DynamicsForm form)
    : rne_(std::in_place_type<ChainDynamics<N>>, chain), form_(form) {
  static_assert(N >= kMinJoints && N <= kMaxJoints);
  if (form_ != DynamicsForm::kClosedForm) return;
  if constexpr (N == 3)
    prepare_closed_form();
  else
    throw std::invalid_argument(
        "the closed-form dynamics are the PUMA 560's three links, not an arm of " +
        std::to_string(N) + " joints (model.dynamics = \"rne\" handles any chain)");
}

}  // namespace rct
