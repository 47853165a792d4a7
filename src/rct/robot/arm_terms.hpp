// An arm's dynamics terms at one state, for any joint count: what `rct model` prints and
// `rct.model` returns, from the reference recursive Newton–Euler (dynamics.hpp).
#pragma once

#include <Eigen/Core>

#include "rct/robot/arm_description.hpp"

namespace rct {

struct ArmTerms {
  Eigen::MatrixXd D;          ///< D(q), the reflected rotor inertia included when asked
  Eigen::VectorXd Cqd, G, F;  ///< C(q, qd) qd, G(q), friction f(qd) (zero when not asked)
  Vec3 x = Vec3::Zero();      ///< the end point in the base frame
};

/// Throws std::invalid_argument naming q or qd when its size is not the arm's joint count.
ArmTerms arm_terms(const ArmDescription& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                   bool motor_inertia, bool friction);

}  // namespace rct
