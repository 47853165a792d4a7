// Damped least squares against the analytic solution: it lands on the branch it starts on, to
// the solution's own precision, and an unreachable target ends unconverged, not in a NaN.
#include "rct/robot/numerical_ik.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <numbers>

#include "rct/robot/puma560.hpp"
#include "rct/robot_file/robot_file.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

TEST(NumericalIk, FindsTheAnalyticSolutionOfTheBranchItStartsOn) {
  const Chain3 arm = puma560();
  std::mt19937_64 rng(5);
  int solved = 0;
  for (int k = 0; k < 300; ++k) {
    const VecN<kJoints> q_true = test::random_vec(rng, 2.5);
    ChainFrames<kJoints> f;
    forward_kinematics(arm, q_true, f);
    if (std::abs(position_jacobian(arm, f).determinant()) < 0.02) continue;  // near a singularity
    const Vec3 target = end_point(arm, f);
    VecN<kJoints> q = q_true + test::random_vec(rng, 0.15);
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
    const VecN<kJoints> q_true = test::random_vec(rng, 2.5);
    ChainFrames<kJoints> f;
    forward_kinematics(arm, q_true, f);
    if (std::abs(position_jacobian(arm, f).determinant()) < 0.02) continue;
    VecN<kJoints> q = q_true + test::random_vec(rng, 0.15);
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
      const VecN<kJoints> analytic = puma_inverse_kinematics(arm, target, {shoulder, elbow});
      VecN<kJoints> q = analytic + Vec3(0.1, -0.1, 0.1);
      ASSERT_TRUE(solve_position_ik(arm, target, q).converged);
      EXPECT_LT((q - analytic).cwiseAbs().maxCoeff(), 1e-10);
    }
}

TEST(NumericalIk, AnUnreachableTargetEndsUnconvergedAndFinite) {
  const Chain3 arm = puma560();
  VecN<kJoints> q = Vec3(0.2, 0.5, -1.0);
  const IkSolve s = solve_position_ik(arm, Vec3(3.0, 0.0, 0.0), q, 100);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.iterations, 100);
  EXPECT_GT(s.residual_m, 2.0);  // the arm reaches 0.864 m
  EXPECT_TRUE(q.allFinite());
}

// An arm of more than three joints around a closed path (a circle of 0.1 m about the end point at
// a posture, tilted 30 degrees), each point solved from the last: with the posture term every point
// is on the target and nearest the posture along its self-motion, so that after a cycle q is back
// at the first point's solution (measured: within 3e-12 rad on the PUMA 560, 7e-12 on the Panda).
// Without it the Panda's minimal-norm steps drift along its self-motion, 0.0225 rad a cycle.
template <int N>
void follow_circle(const SerialChain<N>& chain, const VecN<N>& posture, bool with_posture,
                   double& drift_rad) {
  const Vec3 centre = end_point(chain, posture);
  const Vec3 u = Vec3::UnitX(), v = Vec3(0.0, std::cos(0.5236), std::sin(0.5236));
  constexpr int kPoints = 720;
  VecN<N> q = posture, first = posture;
  for (int k = 0; k <= kPoints; ++k) {
    const double phase = 2.0 * std::numbers::pi * k / kPoints;
    const Vec3 target = centre + 0.1 * (std::cos(phase) * u + std::sin(phase) * v);
    const IkSolve s = solve_position_ik(chain, target, q, with_posture ? &posture : nullptr);
    ASSERT_TRUE(s.converged) << k << ": " << s.residual_m << " m after " << s.iterations;
    EXPECT_LE((end_point(chain, q) - target).norm(), kIkTolerance_m) << k;
    if (k == 0) first = q;
  }
  drift_rad = (q - first).cwiseAbs().maxCoeff();
}

TEST(NumericalIk, ARedundantArmComesBackAroundAClosedPathWithAPosture) {
  const std::string robots = std::string(RCT_SOURCE_DIR) + "/robots/";
  const VecN<6> puma_home = (VecN<6>() << 0.2, 0.6, -0.4, 0.3, 0.5, 0.1).finished();
  const VecN<7> panda_home = (VecN<7>() << 0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785).finished();
  for (const bool with_posture : {true, false}) {
    SCOPED_TRACE(with_posture ? "with the posture" : "without it");
    double puma_drift = 0.0, panda_drift = 0.0;
    follow_circle(to_chain<6>(robot_description(robots + "puma560.toml")), puma_home, with_posture,
                  puma_drift);
    follow_circle(to_chain<7>(robot_description(robots + "panda.toml")), panda_home, with_posture,
                  panda_drift);
    // The PUMA's end point is its wrist centre, which joints 4-6 do not move: their Jacobian
    // columns are zero, the minimal-norm steps leave them be, and joints 1-3 have one solution.
    EXPECT_LT(puma_drift, 1e-9);
    if (with_posture)
      EXPECT_LT(panda_drift, 1e-9);
    else
      EXPECT_GT(panda_drift, 1e-3);  // what the posture term is for (measured: 0.0225 rad)
    std::printf("drift after a cycle, %s: PUMA 560 %.3g rad, Panda %.3g rad\n",
                with_posture ? "with the posture" : "without", puma_drift, panda_drift);
  }
}

// From random guesses 0.3 rad off a random configuration, toward random postures up to 1.5 rad
// away, every solve ends on the target and at the posture's nearest solution (measured: at most
// 925 steps in all; the posture converges linearly).
TEST(NumericalIk, APostureSolveConvergesFromRandomStarts) {
  const SerialChain<7> panda =
      to_chain<7>(robot_description(std::string(RCT_SOURCE_DIR) + "/robots/panda.toml"));
  const VecN<7> home = (VecN<7>() << 0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785).finished();
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto noise = [&](double r) {
    VecN<7> v;
    for (int i = 0; i < 7; ++i) v[i] = r * u(rng);
    return v;
  };
  int most = 0;
  for (int k = 0; k < 200; ++k) {
    const VecN<7> truth = home + noise(0.8), posture = truth + noise(1.5);
    const Vec3 target = end_point(panda, truth);
    VecN<7> q = truth + noise(0.3);
    const IkSolve s = solve_position_ik(panda, target, q, &posture);
    ASSERT_TRUE(s.converged) << k << ": " << s.residual_m << " m after " << s.iterations;
    EXPECT_LE((end_point(panda, q) - target).norm(), kIkTolerance_m);
    most = std::max(most, s.iterations);
  }
  std::printf("posture solves: at most %d steps\n", most);
}

// For three joints the posture is not read: the solve is the one without it, to the bit.
TEST(NumericalIk, ThreeJointsIgnoreThePosture) {
  const Chain3 arm = puma560();
  const VecN<kJoints> start = Vec3(0.3, 0.7, -2.5), posture = Vec3(1.0, -1.0, 1.0);
  const Vec3 target = end_point(arm, Vec3(0.35, 0.75, -2.45));
  VecN<kJoints> a = start, b = start;
  const IkSolve sa = solve_position_ik(arm, target, a),
                sb = solve_position_ik(arm, target, b, &posture);
  EXPECT_EQ(sa.iterations, sb.iterations);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * 3), 0);
}

}  // namespace
}  // namespace rct
