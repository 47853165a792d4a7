#include "rct/robot/arm_terms.hpp"

#include "rct/robot/dynamics.hpp"

namespace rct {

ArmTerms arm_terms(const ArmDescription& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                   bool motor_inertia, bool friction) {
  for (const auto& [v, name] : {std::pair{&q, "q"}, std::pair{&qd, "qd"}})
    if (v->size() != arm.joints())
      throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(arm.joints()) +
                                  " numbers (one per joint), got " + std::to_string(v->size()));
  return with_chain(arm, [&](auto chain) {
    constexpr int N = chain_joints<decltype(chain)>::value;
    chain.include_motor_inertia = motor_inertia;
    chain.include_friction = friction;
    const VecN<N> qn = q, qdn = qd;
    ChainFrames<N> f;
    forward_kinematics(chain, qn, f);
    ArmTerms t;
    t.D = mass_matrix(chain, f);
    t.Cqd = coriolis_torque(chain, f, qdn);
    t.G = gravity_torque(chain, f);
    t.F = friction_torque(chain, qdn);
    t.x = end_point(chain, f);
    return t;
  });
}

}  // namespace rct
