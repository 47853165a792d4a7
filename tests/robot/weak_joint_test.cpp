// weak_joint names the joint whose Cholesky pivot vanishes, not the first row of a failed
// factorisation.
#include "rct/robot/weak_joint.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace rct {
namespace {

TEST(WeakJoint, NamesTheJointWhosePivotVanishes) {
  MatN<kJoints> d;
  d << 2.0, 0.5, 0.1,  //
      0.5, 1.0, 0.2,   //
      0.1, 0.2, 0.8;
  EXPECT_EQ(weak_joint(d), -1);
  // Joint 3 moves only what joints 1 and 2 move: its row is a combination of theirs.
  MatN<kJoints> singular = d;
  singular.row(2) = 0.3 * d.row(0) + 0.4 * d.row(1);
  singular.col(2) = singular.row(2).transpose();
  singular(2, 2) = (0.3 * d.row(0) + 0.4 * d.row(1)).dot(Vec3(0.3, 0.4, 0.0));
  EXPECT_EQ(weak_joint(singular), 2);
  MatN<kJoints> first = d;
  first.row(0).setZero();
  first.col(0).setZero();
  EXPECT_EQ(weak_joint(first), 0);
  d(0, 1) = d(1, 0) = std::numeric_limits<double>::quiet_NaN();  // a NaN is weak, not skipped
  EXPECT_EQ(weak_joint(d), 1);
  // Relative to the largest diagonal entry: a tiny but well-conditioned D is not weak.
  EXPECT_EQ(weak_joint(MatN<kJoints>(1e-9 * MatN<kJoints>::Identity())), -1);
}

}  // namespace
}  // namespace rct
