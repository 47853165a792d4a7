// Forward/inverse kinematics and the end-point Jacobian against finite differences.
#include "rct/robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "rct/robot/puma560.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

TEST(Kinematics, WristCentreAtZeroPose) {
  // q = 0: upper arm along x0, forearm (d4) pointing up, shoulder offset d3 along -y0.
  const Chain3 c = puma560();
  const Vec3 p = end_point(c, JointVec::Zero(kJoints));
  EXPECT_NEAR(p.x(), 0.4318 + 0.0203, 1e-15);
  EXPECT_NEAR(p.y(), -0.15005, 1e-15);
  EXPECT_NEAR(p.z(), 0.4318, 1e-15);
}

TEST(Kinematics, JacobianAndItsDerivativeMatchFiniteDifferences) {
  const Chain3 c = puma560();
  std::mt19937_64 rng(11);
  for (int k = 0; k < 100; ++k) {
    const JointVec q = test::random_vec(rng, std::numbers::pi);
    const JointVec qd = test::random_vec(rng, 2.0);
    ChainFrames<kJoints> f;
    forward_kinematics(c, q, f);
    const JointMat j = position_jacobian(c, f);
    constexpr double h = 1e-6;
    for (int i = 0; i < kJoints; ++i) {
      const JointVec e = JointVec::Unit(kJoints, i) * h;
      const Vec3 col = (end_point(c, JointVec(q + e)) - end_point(c, JointVec(q - e))) / (2 * h);
      EXPECT_LT((j.col(i) - col).norm(), 1e-8);
    }
    const auto jac = [&](const JointVec& qq) {
      ChainFrames<kJoints> ff;
      forward_kinematics(c, qq, ff);
      return JointMat(position_jacobian(c, ff));
    };
    const JointMat jd_fd = (jac(q + h * qd) - jac(q - h * qd)) / (2 * h);
    EXPECT_LT((position_jacobian_dot(c, f, qd) - jd_fd).norm(), 1e-7);
  }
}

class InverseKinematicsBranch : public ::testing::TestWithParam<IkBranch> {};

TEST_P(InverseKinematicsBranch, RoundTripsAndLandsOnTheRequestedBranch) {
  const Chain3 c = puma560();
  const IkBranch b = GetParam();
  std::mt19937_64 rng(12);
  int solved = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 p = test::random_vec(rng, 0.8);
    JointVec q;
    try {
      q = puma_inverse_kinematics(c, p, b);
    } catch (const UnreachableTarget&) {
      continue;
    }
    ++solved;
    EXPECT_LT((end_point(c, q) - p).norm(), 1e-12) << "p = " << p.transpose();
    // The branch: shoulder by the sign of the in-plane reach X, elbow by the side of the
    // shoulder-wrist line (checked here with the base-frame elbow point, independently of the
    // IK's own planar construction).
    ChainFrames<kJoints> f;
    forward_kinematics(c, q, f);
    const Vec3 elbow = f.origin[2], wrist = end_point(c, f);
    // X in frame 1 (see puma560.cpp): wrist . x1 where x1 = R1 e_x.
    const double x_plane = (wrist - f.origin[1]).dot(f.rotation[1].col(0));
    EXPECT_EQ(x_plane >= 0, b.shoulder == IkBranch::Shoulder::kRight);
    // Elbow side: height of the elbow above the shoulder-wrist chord, in the arm plane.
    const Vec3 arm_up = f.rotation[1].col(1);  // y1: vertical in the arm plane
    const Vec3 chord = (wrist - f.origin[1]);
    const Vec3 n = f.rotation[1].col(2);
    Vec3 up = n.cross(chord);
    if (up.dot(arm_up) < 0) up = -up;
    const bool elbow_up = up.dot(elbow - f.origin[1]) >= 0;
    EXPECT_EQ(elbow_up, b.elbow == IkBranch::Elbow::kUp) << "p = " << p.transpose();
  }
  EXPECT_GT(solved, 50);
}

INSTANTIATE_TEST_SUITE_P(
    AllFour, InverseKinematicsBranch,
    ::testing::Values(IkBranch{IkBranch::Shoulder::kRight, IkBranch::Elbow::kUp},
                      IkBranch{IkBranch::Shoulder::kRight, IkBranch::Elbow::kDown},
                      IkBranch{IkBranch::Shoulder::kLeft, IkBranch::Elbow::kUp},
                      IkBranch{IkBranch::Shoulder::kLeft, IkBranch::Elbow::kDown}));

TEST(Kinematics, UnreachableTargetsAreAClearError) {
  const Chain3 c = puma560();
  EXPECT_THROW(puma_inverse_kinematics(c, Vec3(2.0, 0.0, 0.0), {}), UnreachableTarget);
  EXPECT_THROW(puma_inverse_kinematics(c, Vec3(0.05, 0.0, 0.3), {}), UnreachableTarget);
  try {
    puma_inverse_kinematics(c, Vec3(2.0, 0.0, 0.0), {});
  } catch (const UnreachableTarget& e) {
    EXPECT_NE(std::string(e.what()).find("(2, 0, 0)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_elbow("sideways"), std::invalid_argument);
}

}  // namespace
}  // namespace rct
