// Damped least squares against the analytic solution: it lands on the branch it starts on, to
// the solution's own precision, and an unreachable target ends unconverged, not in a NaN.
#include "rct/robot/numerical_ik.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "rct/robot/puma560.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

TEST(NumericalIk, FindsTheAnalyticSolutionOfTheBranchItStartsOn) {
  const Chain3 arm = puma560();
  std::mt19937_64 rng(5);
  int solved = 0;
  for (int k = 0; k < 300; ++k) {
    const JointVec q_true = test::random_vec(rng, 2.5);
    ChainFrames<kJoints> f;
    forward_kinematics(arm, q_true, f);
    if (std::abs(position_jacobian(arm, f).determinant()) < 0.02) continue;  // near a singularity
    const Vec3 target = end_point(arm, f);
    JointVec q = q_true + test::random_vec(rng, 0.15);
    const IkSolve s = solve_position_ik(arm, target, q);
    ASSERT_TRUE(s.converged) << k << ": " << s.residual_m << " m after " << s.iterations;
    EXPECT_LE(s.residual_m, kIkTolerance_m);
    EXPECT_LT((q - q_true).cwiseAbs().maxCoeff(), 1e-10) << k;
    EXPECT_LE(s.iterations, 12) << k;  // the last steps are Newton's: a handful from 0.15 rad
    ++solved;
  }
  EXPECT_GT(solved, 150);  // 171 of the 300 draws are clear of a singularity
}

// An arm with no closed form (a shoulder offset, the last twist at -80 deg): a configuration's
// end point, solved from 0.15 rad off, gives the configuration back.
TEST(NumericalIk, RecoversAConfigurationOfAnArmWithoutAClosedForm) {
  Chain3 arm = puma560();
  arm.links[0].a_m = 0.05;
  arm.links[2].alpha_rad = -80 * std::numbers::pi / 180;
  std::mt19937_64 rng(8);
  int solved = 0;
  for (int k = 0; k < 300; ++k) {
    const JointVec q_true = test::random_vec(rng, 2.5);
    ChainFrames<kJoints> f;
    forward_kinematics(arm, q_true, f);
    if (std::abs(position_jacobian(arm, f).determinant()) < 0.02) continue;
    JointVec q = q_true + test::random_vec(rng, 0.15);
    ASSERT_TRUE(solve_position_ik(arm, end_point(arm, f), q).converged) << k;
    EXPECT_LT((q - q_true).cwiseAbs().maxCoeff(), 1e-10) << k;
    ++solved;
  }
  EXPECT_GT(solved, 150);
}

TEST(NumericalIk, AgreesWithTheClosedFormOnEveryBranch) {
  const Chain3 arm = puma560();
  const Vec3 target(0.45, 0.2, 0.3);
  for (const auto shoulder : {IkBranch::Shoulder::kRight, IkBranch::Shoulder::kLeft})
    for (const auto elbow : {IkBranch::Elbow::kUp, IkBranch::Elbow::kDown}) {
      const JointVec analytic = puma_inverse_kinematics(arm, target, {shoulder, elbow});
      JointVec q = analytic + JointVec(0.1, -0.1, 0.1);
      ASSERT_TRUE(solve_position_ik(arm, target, q).converged);
      EXPECT_LT((q - analytic).cwiseAbs().maxCoeff(), 1e-10);
    }
}

TEST(NumericalIk, AnUnreachableTargetEndsUnconvergedAndFinite) {
  const Chain3 arm = puma560();
  JointVec q(0.2, 0.5, -1.0);
  const IkSolve s = solve_position_ik(arm, Vec3(3.0, 0.0, 0.0), q, 100);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.iterations, 100);
  EXPECT_GT(s.residual_m, 2.0);  // the arm reaches 0.864 m
  EXPECT_TRUE(q.allFinite());
}

}  // namespace
}  // namespace rct
