// Slotine–Li adaptive computed torque (J.-J. E. Slotine & W. Li, "On the adaptive control of robot
// manipulators", Int. J. Robotics Research 6(3), 1987). With e = q_d - q, Lambda = K_P / K_D,
//   qd_r = qd_d + Lambda e,  qdd_r = qdd_d + Lambda edot,  s = edot + Lambda e = qd_r - qd,
//   tau = Y(q, qd, qd_r, qdd_r) theta_hat + Dhat(q) K_D s,
//   theta_hat' = Gamma Y' s,  Gamma = gamma I  (`adaptive.gamma`, tuned),
// over the arm's 42 parameters (robot/arm_regressor.hpp: links, rotors, friction), starting from
// the nominal model's. K_D s = K_D edot + K_P e is the computed torque's PD term, and Dhat(q) K_D
// is positive definite, so V = s'Ds/2 + (theta - theta_hat)' Gamma^-1 (theta - theta_hat)/2 has V'
// = -s' Dhat K_D s <= 0 (the Ddot - 2C skew property of the Christoffel C). The update is explicit
// Euler at the sample rate. It enters the loop as phi_tau = its torque - the plain computed-torque
// law's.
#include "rct/schemes/slotine_li.hpp"

#include "rct/schemes/scheme.hpp"
#include "rct/sim/run_config.hpp"

namespace rct {

SlotineLiAdaptation::SlotineLiAdaptation(const ComputedTorque& controller, double gamma)
    : nominal_(controller.dynamics()),
      regressor_(controller.model()),
      theta_(arm_parameters(controller.model())),
      gamma_(gamma) {}

void SlotineLiAdaptation::compensate(const SampleView& v, Compensation& c) {
  const JointVec lambda = v.gains.kp.cwiseQuotient(v.gains.kd);
  const JointVec qd_r = v.ref.qd + lambda.cwiseProduct(v.err.e);
  const JointVec qdd_r = v.ref.qdd + lambda.cwiseProduct(v.err.ed);
  const JointVec s = v.err.ed + lambda.cwiseProduct(v.err.e);
  regressor_.evaluate(v.q, v.qd, qd_r, qdd_r, y_);
  theta_.noalias() += (v.T * gamma_) * (y_.transpose() * s);
  // The plain law is Dhat u + hhat + fhat with u = qdd_d + K_D s (K_D s = K_D edot + K_P e), so
  // its torque minus ours, Y theta_hat + Dhat K_D s, leaves one inverse-dynamics evaluation:
  // phi_tau = Y theta_hat - (Dhat qdd_d + hhat + fhat).
  c.phi_tau = y_ * theta_ - nominal_.inverse(v.q, v.qd, v.ref.qdd);
}

namespace {

struct SlotineLi : NonNetworkScheme {
  std::unique_ptr<Compensator> make_compensator(const RunConfig& cfg,
                                                const ComputedTorque& controller) const override {
    return std::make_unique<SlotineLiAdaptation>(controller, cfg.adaptive.gamma);
  }
  std::optional<LearningGain> learning_gain() const override {
    return LearningGain{"adaptive.gamma", "γ", -1.0, 5.0};
  }
};

}  // namespace
RCT_REGISTER_SCHEME(SlotineLi, "slotine_li",
                    "Slotine-Li adaptive computed torque over the arm's 42 parameters (gamma)");
}  // namespace rct
