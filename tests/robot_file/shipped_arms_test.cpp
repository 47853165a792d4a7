// The shipped arms beyond the paper's three links (robots/planar2.toml, puma560.toml, panda.toml),
// read as arms of any joint count: the two-link arm against its textbook closed form, the
// six-joint PUMA against the identities every rigid-body model satisfies and against the paper's
// three links, and rct model's terms for any count. Orocos KDL checks every shipped arm's dynamics
// independently (kdl_dynamics_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rct/robot/arm_terms.hpp"
#include "rct/robot/chain_dynamics.hpp"
#include "rct/robot/dynamics.hpp"
#include "rct/robot_file/robot_file.hpp"

namespace rct {
namespace {

const std::string kRobots = std::string(RCT_SOURCE_DIR) + "/robots/";

// Spong, Hutchinson and Vidyasagar, Robot Modeling and Control (2006), sec. 7.4.2, two-link planar
// arm with gravity along -y: D, C(q, qd) qd and G in closed form.
struct Planar {
  double m1, m2, l1, lc1, lc2, i1, i2, g;
  Eigen::Matrix2d d(double q2) const {
    const double c2 = std::cos(q2);
    Eigen::Matrix2d m;
    m(0, 0) = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + i1 + i2;
    m(0, 1) = m(1, 0) = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
    m(1, 1) = m2 * lc2 * lc2 + i2;
    return m;
  }
  Eigen::Vector2d cqd(double q2, const Eigen::Vector2d& qd) const {
    const double h = -m2 * l1 * lc2 * std::sin(q2);
    return {h * qd[1] * qd[1] + 2 * h * qd[0] * qd[1], -h * qd[0] * qd[0]};
  }
  Eigen::Vector2d gravity(const Eigen::Vector2d& q) const {
    const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
    return {(m1 * lc1 + m2 * l1) * g * c1 + m2 * lc2 * g * c12, m2 * lc2 * g * c12};
  }
};

TEST(ShippedArms, TheTwoLinkArmIsItsTextbookClosedForm) {
  ArmDescription arm = robot_description(kRobots + "planar2.toml");
  ASSERT_EQ(arm.joints(), 2);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), rate(-2.0, 2.0);
  for (const bool inertias : {false, true}) {
    SCOPED_TRACE(inertias ? "with link inertias" : "as shipped");
    Planar p{1.0, 1.0, 1.0, 0.5, 0.5, 0.0, 0.0, 9.8};
    if (inertias) {  // about z, the axis both joints turn about; x and y must not leak into D
      p.i1 = 0.083;
      p.i2 = 0.041;
      arm.links[0].inertia_kgm2 = Eigen::Vector3d(0.2, 0.3, p.i1).asDiagonal();
      arm.links[1].inertia_kgm2 = Eigen::Vector3d(0.1, 0.05, p.i2).asDiagonal();
    }
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector2d q(angle(rng), angle(rng)), qd(rate(rng), rate(rng));
      const ArmTerms t = arm_terms(arm, q, qd, true, true);
      EXPECT_LT((t.D - p.d(q[1])).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((t.Cqd - p.cqd(q[1], qd)).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((t.G - p.gravity(q)).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_EQ(t.F, Eigen::Vector2d::Zero());
      const Eigen::Vector2d tip(std::cos(q[0]) + std::cos(q[0] + q[1]),
                                std::sin(q[0]) + std::sin(q[0] + q[1]));
      EXPECT_LT((t.x.head<2>() - tip).norm(), 1e-14);
      EXPECT_EQ(t.x.z(), 0.0);
    }
  }
}

TEST(ShippedArms, TheSixJointPumaStartsWithThePapersThreeLinks) {
  const ArmDescription six = robot_description(kRobots + "puma560.toml");
  ASSERT_EQ(six.joints(), 6);
  const Chain3 three = puma560();
  for (int i = 0; i < 3; ++i) {
    const LinkParams &a = six.links[std::size_t(i)], &b = three.links[std::size_t(i)];
    EXPECT_EQ(a.a_m, b.a_m);
    EXPECT_EQ(a.alpha_rad, b.alpha_rad);
    EXPECT_EQ(a.d_m, b.d_m);
    EXPECT_EQ(a.mass_kg, b.mass_kg);
    EXPECT_EQ(a.com_m, b.com_m);
    EXPECT_EQ(a.inertia_kgm2, b.inertia_kgm2);
    EXPECT_EQ(a.motor_inertia_kgm2, b.motor_inertia_kgm2);
    EXPECT_EQ(a.gear_ratio, b.gear_ratio);
    EXPECT_EQ(a.viscous_motor, b.viscous_motor);
    EXPECT_EQ(a.coulomb_pos_motor, b.coulomb_pos_motor);
    EXPECT_EQ(a.coulomb_neg_motor, b.coulomb_neg_motor);
  }
  // Its wrist centre is the three-link arm's end point, at every configuration of links 1-3.
  const Eigen::VectorXd q6 = (Eigen::VectorXd(6) << 0.3, -0.7, 1.1, 0.4, -0.2, 0.9).finished();
  const ArmTerms t6 = arm_terms(six, q6, Eigen::VectorXd::Zero(6), true, true);
  const ArmTerms t3 =
      arm_terms(describe_arm(three), q6.head(3), Eigen::VectorXd::Zero(3), true, true);
  EXPECT_LT((t6.x - t3.x).norm(), 1e-15);
  // Links 4-6 weigh on joints 2 and 3: the full arm's gravity torques are larger there.
  EXPECT_GT(std::abs(t6.G[1]), std::abs(t3.G[1]));
}

// The Panda from its modified DH table: at q = 0 its flange is where Franka's documentation puts
// it, (0.088, 0, 0.926) m (a4 + a5 + a7, d1 + d3 + d5 - d_F). Its gravity torques against the
// authors' own model (GravityVector.cpp of github.com/marcocognetti/FrankaEmikaPandaDynModel,
// evaluated at these configurations): that code was generated from a parameter set a little off
// the tables this file copies, and differs from it by up to 0.12 N m over 30 random
// configurations (of up to 47 N m); a wrong DH conversion or centre-of-mass frame would be off
// by newtons.
TEST(ShippedArms, ThePandaHasItsPublishedZeroPoseAndGravity) {
  const ArmDescription panda = robot_description(kRobots + "panda.toml");
  ASSERT_EQ(panda.joints(), 7);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  EXPECT_LT((arm_terms(panda, zero, zero, true, true).x - Vec3(0.088, 0.0, 0.926)).norm(), 1e-15);
  const double q[3][7] = {{0, 0, 0, -1.5, 0, 1.5, 0.785},
                          {0.1, -0.3, 0.2, -2.0, 0.3, 1.8, 0.5},
                          {-0.8, 0.9, -0.5, -1.2, 1.1, 2.4, -1.0}};
  const double published[3][7] = {
      {0, -24.8237205372, 0, 18.1357369852, 0.714039707341, 1.67138378264, 0},
      {0, -15.832728306, -1.79217593026, 19.0900945408, 0.742442258294, 1.68482477332,
       -0.0154176296461},
      {0, -45.1961639388, -8.31081423696, 17.7480988515, 0.0816209902629, 1.46183058347,
       -0.00332520778228}};
  for (int k = 0; k < 3; ++k) {
    const ArmTerms t =
        arm_terms(panda, Eigen::Map<const Eigen::VectorXd>(q[k], 7), zero, true, true);
    for (int i = 0; i < 7; ++i)
      EXPECT_NEAR(t.G[i], published[k][i], 0.15) << k << ", joint " << i + 1;
  }
}

// For any rigid-body model: D symmetric positive definite, and qd' Ddot qd = 2 qd' C(q, qd) qd
// (from the skew symmetry of Ddot - 2C), with Ddot = dD/dq qd by central differences.
template <int N>
void expect_rigid_body_identities(const SerialChain<N>& chain, std::mt19937& rng) {
  const ChainDynamics<N> fast(chain);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), rate(-2.0, 2.0);
  for (int k = 0; k < 30; ++k) {
    VecN<N> q, qd;
    for (int i = 0; i < N; ++i) {
      q[i] = angle(rng);
      qd[i] = rate(rng);
    }
    ChainFrames<N> f;
    forward_kinematics(chain, q, f);
    const MatN<N> d = mass_matrix(chain, f);
    EXPECT_LT((d - d.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_EQ(Eigen::LLT<MatN<N>>(d).info(), Eigen::Success);
    const double h = 1e-6;
    ChainFrames<N> fp, fm;
    forward_kinematics(chain, VecN<N>(q + h * qd), fp);
    forward_kinematics(chain, VecN<N>(q - h * qd), fm);
    const MatN<N> ddot = (mass_matrix(chain, fp) - mass_matrix(chain, fm)) / (2 * h);
    const double lhs = qd.dot(ddot * qd), rhs = 2 * qd.dot(coriolis_torque(chain, f, qd));
    EXPECT_NEAR(lhs, rhs, 1e-6 * (1.0 + std::abs(rhs)));
    // The prepared dynamics the plant integrates are the reference's.
    const typename ChainDynamics<N>::State s = fast.state(q);
    EXPECT_LT((fast.mass_matrix(s) - d).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((fast.bias(s, qd) - coriolis_torque(chain, f, qd) - gravity_torque(chain, f))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-10);
  }
}

TEST(ShippedArms, EveryShippedArmSatisfiesTheRigidBodyIdentities) {
  std::mt19937 rng(11);
  for (const char* name : {"planar2.toml", "puma560-3.toml", "puma560.toml", "panda.toml",
                           "panda.urdf", "puma560-3-urdf.toml"}) {
    SCOPED_TRACE(name);
    with_chain(robot_description(kRobots + name), [&](const auto& chain) {
      expect_rigid_body_identities(chain, rng);
      return 0;
    });
  }
}

TEST(ShippedArms, TheirTermsRefuseAStateOfAnotherLength) {
  const ArmDescription six = robot_description(kRobots + "puma560.toml");
  try {
    arm_terms(six, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(6), true, true);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "q: expected 6 numbers (one per joint), got 3");
  }
  EXPECT_EQ(joint_count(robot_arm(kRobots + "puma560.toml")), 6);
}

}  // namespace
}  // namespace rct
