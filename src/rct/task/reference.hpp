// What a task hands the controller at one instant: the desired joint and Cartesian motion.
#pragma once

#include "rct/types.hpp"

namespace rct {

/// Desired joint trajectory at one instant.
struct JointReference {
  JointVec q, qd, qdd;
};

/// Desired Cartesian trajectory at one instant.
struct CartesianReference {
  Vec3 x, xd, xdd;
};

}  // namespace rct
