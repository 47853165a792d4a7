// The rigid-body model against analytic identities, finite differences and hand-derived values.
#include "rct/robot/dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rct/robot/puma560.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

constexpr int kSamples = 200;

MatN<kJoints> mass_at(const Chain3& c, const JointVec& q) {
  ChainFrames<kJoints> f;
  forward_kinematics(c, q, f);
  return mass_matrix(c, f);
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  const Chain3 chain = puma560();
  std::mt19937_64 rng(1);
  for (int k = 0; k < kSamples; ++k) {
    const JointVec q = test::random_vec(rng, std::numbers::pi);
    // Raw RNE columns, before the symmetrisation in mass_matrix.
    ChainFrames<kJoints> f;
    forward_kinematics(chain, q, f);
    MatN<kJoints> raw;
    for (int j = 0; j < kJoints; ++j)
      raw.col(j) =
          rne_links(chain, f, JointVec::Zero(kJoints), JointVec::Unit(kJoints, j), Vec3::Zero());
    EXPECT_LT((raw - raw.transpose()).cwiseAbs().maxCoeff(), 1e-12) << "q = " << q.transpose();
    const Eigen::SelfAdjointEigenSolver<MatN<kJoints>> eig(mass_at(chain, q));
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "q = " << q.transpose();
  }
}

// The Christoffel-symbol Coriolis matrix from finite differences of D:
// C_kj = sum_i 0.5 (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k) qd_i.
MatN<kJoints> christoffel_coriolis(const Chain3& c, const JointVec& q, const JointVec& qd) {
  constexpr double h = 1e-6;
  std::array<MatN<kJoints>, kJoints> dd;  // dD/dq_i
  for (int i = 0; i < kJoints; ++i) {
    const JointVec e = JointVec::Unit(kJoints, i) * h;
    dd[i] = (mass_at(c, q + e) - mass_at(c, q - e)) / (2 * h);
  }
  MatN<kJoints> cm = MatN<kJoints>::Zero();
  for (int k = 0; k < kJoints; ++k)
    for (int j = 0; j < kJoints; ++j)
      for (int i = 0; i < kJoints; ++i)
        cm(k, j) += 0.5 * (dd[i](k, j) + dd[j](k, i) - dd[k](i, j)) * qd[i];
  return cm;
}

// RNE's velocity terms c(qd) = C(q, qd) qd are exactly quadratic in qd, so polarisation gives the
// matrix with symmetric Christoffel symbols from RNE alone: C e_j = (c(qd + e_j) - c(qd - e_j))
// / 4.
MatN<kJoints> rne_coriolis_matrix(const Chain3& c, const ChainFrames<kJoints>& f,
                                  const JointVec& qd) {
  MatN<kJoints> cm;
  for (int j = 0; j < kJoints; ++j) {
    const JointVec e = JointVec::Unit(kJoints, j);
    cm.col(j) =
        (coriolis_torque(c, f, JointVec(qd + e)) - coriolis_torque(c, f, JointVec(qd - e))) / 4;
  }
  return cm;
}

TEST(Dynamics, RneCoriolisMatchesChristoffelSymbols) {
  const Chain3 chain = puma560();
  std::mt19937_64 rng(2);
  for (int k = 0; k < kSamples; ++k) {
    const JointVec q = test::random_vec(rng, std::numbers::pi);
    const JointVec qd = test::random_vec(rng, 2.0);
    const MatN<kJoints> cm = christoffel_coriolis(chain, q, qd);
    ChainFrames<kJoints> f;
    forward_kinematics(chain, q, f);
    const JointVec cqd = coriolis_torque(chain, f, qd);
    EXPECT_LT((cm * qd - cqd).norm(), 1e-7 * (1 + cqd.norm())) << "q = " << q.transpose();
    EXPECT_LT((rne_coriolis_matrix(chain, f, qd) - cm).cwiseAbs().maxCoeff(),
              1e-7 * (1 + cm.cwiseAbs().maxCoeff()))
        << "q = " << q.transpose();
  }
}

// Ddot - 2C is skew-symmetric with Ddot from finite differences of D along the motion and C from
// RNE's own velocity terms: the mass matrix and the velocity terms come from separate RNE passes
// (unit accelerations at rest; the velocities without acceleration or gravity), so an error in
// either breaks the identity. (With C from Christoffel symbols of the same D it would hold for any
// symmetric D.)
TEST(Dynamics, DdotMinus2CFromRneVelocityTermsIsSkew) {
  const Chain3 chain = puma560();
  std::mt19937_64 rng(2);
  for (int k = 0; k < kSamples; ++k) {
    const JointVec q = test::random_vec(rng, std::numbers::pi);
    const JointVec qd = test::random_vec(rng, 2.0);
    ChainFrames<kJoints> f;
    forward_kinematics(chain, q, f);
    const MatN<kJoints> cm = rne_coriolis_matrix(chain, f, qd);
    constexpr double h = 1e-6;
    const MatN<kJoints> ddot = (mass_at(chain, q + h * qd) - mass_at(chain, q - h * qd)) / (2 * h);
    const MatN<kJoints> n = ddot - 2 * cm;
    EXPECT_LT((n + n.transpose()).cwiseAbs().maxCoeff(), 1e-7 * (1 + ddot.cwiseAbs().maxCoeff()))
        << "q = " << q.transpose() << ", qd = " << qd.transpose();
    // The energy form: qd' (Ddot - 2C) qd = 0.
    EXPECT_NEAR(qd.dot(ddot * qd - 2 * coriolis_torque(chain, f, qd)), 0.0,
                1e-7 * (1 + qd.squaredNorm()));
  }
}

TEST(Dynamics, InverseDynamicsEqualsDqddPlusCqdPlusGPlusF) {
  const Chain3 chain = puma560();
  std::mt19937_64 rng(3);
  for (int k = 0; k < kSamples; ++k) {
    const JointVec q = test::random_vec(rng, std::numbers::pi);
    const JointVec qd = test::random_vec(rng, 2.0);
    const JointVec qdd = test::random_vec(rng, 10.0);
    ChainFrames<kJoints> f;
    forward_kinematics(chain, q, f);
    const JointVec expected = mass_matrix(chain, f) * qdd + coriolis_torque(chain, f, qd) +
                              gravity_torque(chain, f) + friction_torque(chain, qd);
    const JointVec tau = inverse_dynamics(chain, q, qd, qdd);
    EXPECT_LT((tau - expected).norm(), 1e-10 * (1 + tau.norm()));
    // Forward dynamics inverts it.
    EXPECT_LT((forward_dynamics(chain, q, qd, tau) - qdd).norm(), 1e-9 * (1 + qdd.norm()));
  }
}

TEST(Dynamics, GravityIsTheGradientOfPotentialEnergy) {
  const Chain3 chain = puma560();
  std::mt19937_64 rng(4);
  for (int k = 0; k < kSamples; ++k) {
    const JointVec q = test::random_vec(rng, std::numbers::pi);
    ChainFrames<kJoints> f;
    forward_kinematics(chain, q, f);
    const JointVec g = gravity_torque(chain, f);
    constexpr double h = 1e-6;
    for (int i = 0; i < kJoints; ++i) {
      ChainFrames<kJoints> fp, fm;
      forward_kinematics(chain, JointVec(q + h * JointVec::Unit(kJoints, i)), fp);
      forward_kinematics(chain, JointVec(q - h * JointVec::Unit(kJoints, i)), fm);
      const double dv = (potential_energy(chain, fp) - potential_energy(chain, fm)) / (2 * h);
      EXPECT_NEAR(g[i], dv, 1e-6) << "joint " << i + 1 << ", q = " << q.transpose();
    }
  }
}

TEST(Dynamics, EnergyIsConservedWithoutTorqueOrFriction) {
  Chain3 chain = puma560();
  chain.include_friction = false;
  const JointVec tau = JointVec::Zero(kJoints);
  const auto energy = [&](const JointVec& q, const JointVec& qd) {
    ChainFrames<kJoints> f;
    forward_kinematics(chain, q, f);
    return 0.5 * qd.dot(mass_matrix(chain, f) * qd) + potential_energy(chain, f);
  };
  JointVec q = Vec3(0.3, 0.4, -0.5), qd = Vec3(1.0, -0.5, 0.8);
  const double e0 = energy(q, qd);
  // Classic RK4 with a small step: its energy error is far below the tolerance asserted.
  constexpr double h = 1e-4;
  double max_drift = 0.0;
  for (int k = 0; k < 20000; ++k) {  // 2 s of free swinging
    const auto acc = [&](const JointVec& a, const JointVec& b) {
      return forward_dynamics(chain, a, b, tau);
    };
    test::rk4_step(acc, q, qd, h);
    max_drift = std::max(max_drift, std::abs(energy(q, qd) - e0));
  }
  EXPECT_GT(qd.norm(), 0.1);  // it really moved
  EXPECT_LT(max_drift, 1e-8 * (1 + std::abs(e0))) << "E0 = " << e0;
}

// Hand-derived values at q = 0, where frames 1-2 have z pointing along -y0 and frame 3 is aligned
// with the base: G2 = g (m2 (a2 + r2x) + m3 (a2 + a3 + r3x)), G1 = G3 = 0 (link 3's centre of mass
// lies vertically above joint 3's axis there), and D33 from the parallel-axis theorem.
TEST(Dynamics, Puma560HandValuesAtZero) {
  const Chain3 chain = puma560();
  const LinkParams &l2 = chain.links[1], &l3 = chain.links[2];
  ChainFrames<kJoints> f;
  forward_kinematics(chain, JointVec::Zero(kJoints), f);
  const JointVec g = gravity_torque(chain, f);
  const double g2 =
      9.81 * (l2.mass_kg * (l2.a_m + l2.com_m.x()) + l3.mass_kg * (l2.a_m + l3.a_m + l3.com_m.x()));
  EXPECT_NEAR(g[0], 0.0, 1e-12);
  EXPECT_NEAR(g[1], g2, 1e-12);
  EXPECT_NEAR(g[1], 31.9397904, 1e-7);
  EXPECT_NEAR(g[2], 0.0, 1e-12);

  // D33: link 3 turns about z2, which is frame 3's -y axis; its centre of mass sits at
  // (a3 + r3x, r3z) from that axis in frame 3's x-z plane, so by the parallel-axis theorem
  // D33 = I3yy + m3 ((a3 + r3x)^2 + r3z^2) + Jm G3^2 (at every q, as D33 depends on no joint).
  const MatN<kJoints> d = mass_matrix(chain, f);
  const double d33 = l3.inertia_kgm2(1, 1) +
                     l3.mass_kg * (std::pow(l3.a_m + l3.com_m.x(), 2) + std::pow(l3.com_m.z(), 2)) +
                     l3.motor_inertia_kgm2 * l3.gear_ratio * l3.gear_ratio;
  EXPECT_NEAR(d(2, 2), d33, 1e-12);
  EXPECT_NEAR(d(2, 2), 0.686393331938, 1e-9);
  // Motor inertia: leaving it out lowers each diagonal entry by exactly Jm G^2.
  Chain3 bare = chain;
  bare.include_motor_inertia = false;
  const MatN<kJoints> db = mass_matrix(bare, f);
  for (int i = 0; i < kJoints; ++i)
    EXPECT_NEAR(d(i, i) - db(i, i), 200e-6 * std::pow(chain.links[i].gear_ratio, 2), 1e-12);
}

// A two-link planar arm (alpha = 0, point masses at the link tips) has the textbook closed form
// D11 = m1 l1^2 + m2 (l1^2 + l2^2 + 2 l1 l2 c2), D12 = m2 (l2^2 + l1 l2 c2), D22 = m2 l2^2,
// C qd = (-m2 l1 l2 s2 (2 qd1 qd2 + qd2^2), m2 l1 l2 s2 qd1^2), gravity along -y0.
TEST(Dynamics, TwoLinkPlanarArmMatchesClosedForm) {
  SerialChain<2> arm;
  const double l1 = 0.7, l2 = 0.45, m1 = 2.0, m2 = 1.3, g0 = 9.81;
  arm.links[0].a_m = l1;
  arm.links[0].mass_kg = m1;
  arm.links[1].a_m = l2;
  arm.links[1].mass_kg = m2;
  arm.include_motor_inertia = false;
  arm.include_friction = false;
  arm.gravity_mps2 = Vec3(0, -g0, 0);
  std::mt19937_64 rng(5);
  for (int k = 0; k < kSamples; ++k) {
    const VecN<2> q = test::random_vec<2>(rng, std::numbers::pi);
    const VecN<2> qd = test::random_vec<2>(rng, 3.0);
    ChainFrames<2> f;
    forward_kinematics(arm, q, f);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    MatN<2> d;
    d << m1 * l1 * l1 + m2 * (l1 * l1 + l2 * l2 + 2 * l1 * l2 * c2), m2 * (l2 * l2 + l1 * l2 * c2),
        m2 * (l2 * l2 + l1 * l2 * c2), m2 * l2 * l2;
    EXPECT_LT((mass_matrix(arm, f) - d).norm(), 1e-12);
    const VecN<2> c(-m2 * l1 * l2 * s2 * (2 * qd[0] * qd[1] + qd[1] * qd[1]),
                    m2 * l1 * l2 * s2 * qd[0] * qd[0]);
    EXPECT_LT((coriolis_torque(arm, f, qd) - c).norm(), 1e-12);
    const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
    const VecN<2> g((m1 + m2) * g0 * l1 * c1 + m2 * g0 * l2 * c12, m2 * g0 * l2 * c12);
    EXPECT_LT((gravity_torque(arm, f) - g).norm(), 1e-12);
  }
}

TEST(Dynamics, FrictionIsViscousPlusSmoothCoulombReflectedThroughTheGears) {
  const Chain3 chain = puma560();
  const JointVec fast = Vec3(5.0, 5.0, -5.0);  // |qd| >> eps: tanh saturates
  const JointVec f = friction_torque(chain, fast);
  for (int i = 0; i < kJoints; ++i) {
    const LinkParams& l = chain.links[i];
    const double g = std::abs(l.gear_ratio);
    const double tc = fast[i] > 0 ? l.coulomb_pos_motor : l.coulomb_neg_motor;
    EXPECT_NEAR(f[i], l.viscous_motor * g * g * fast[i] + g * tc, 1e-9);
  }
  EXPECT_EQ(friction_torque(chain, JointVec::Zero(kJoints)), JointVec::Zero(kJoints));
  // Friction always opposes motion (dissipative).
  std::mt19937_64 rng(6);
  for (int k = 0; k < kSamples; ++k) {
    const JointVec qd = test::random_vec(rng, 0.1);
    const JointVec fr = friction_torque(chain, qd);
    for (int i = 0; i < kJoints; ++i) EXPECT_GE(fr[i] * qd[i], 0.0);
  }
}

}  // namespace
}  // namespace rct
