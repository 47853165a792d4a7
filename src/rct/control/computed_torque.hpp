// Computed-torque control on a nominal model (the paper's eqs. 2–3), with the compensation
// terms through which every scheme acts.
#pragma once

#include "rct/robot/arm_dynamics.hpp"
#include "rct/robot/puma560.hpp"
#include "rct/task/reference.hpp"

namespace rct {

/// Diagonal PD gains (the paper uses equal gains on every joint); by default the paper's high
/// gains on the built-in arm's joints.
struct Gains {
  JointVec kp = JointVec::Constant(kJoints, 625.0);
  JointVec kd = JointVec::Constant(kJoints, 50.0);
};

/// What a compensator adds: to the reference (phi_a, phi_d, phi_q: RCT, eq. 6) or to the torque
/// (phi_tau: the feedforward scheme). Zero means the plain computed-torque law.
struct Compensation {
  /// All terms zero, one entry per joint.
  explicit Compensation(Eigen::Index joints)
      : phi_a(JointVec::Zero(joints)),
        phi_d(JointVec::Zero(joints)),
        phi_q(JointVec::Zero(joints)),
        phi_tau(JointVec::Zero(joints)) {}
  JointVec phi_a, phi_d, phi_q, phi_tau;
};

/// tau = Dhat(q) (qdd_d + phi_a + K_D (qd_d + phi_d - qd) + K_P (q_d + phi_q - q)) + hhat(q, qd)
///       [+ fhat(qd) if the nominal model has friction] + phi_tau.
class ComputedTorque {
 public:
  ComputedTorque(const ArmDynamics& nominal, const Gains& gains) : model_(nominal), gains_(gains) {}

  JointVec torque(const JointVec& q, const JointVec& qd, const JointReference& ref,
                  const Compensation& c) const {
    const JointVec u = ref.qdd + c.phi_a + gains_.kd.cwiseProduct(ref.qd + c.phi_d - qd) +
                       gains_.kp.cwiseProduct(ref.q + c.phi_q - q);
    return model_.inverse(q, qd, u) + c.phi_tau;
  }

  const Gains& gains() const { return gains_; }
  /// The nominal model's chain.
  AnyChain model() const { return model_.any_chain(); }
  int joints() const { return model_.joints(); }
  const ArmDynamics& dynamics() const { return model_; }

 private:
  ArmDynamics model_;
  Gains gains_;
};

}  // namespace rct
