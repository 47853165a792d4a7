// The generated closed-form dynamics (puma3_closed_form.cpp, through ArmDynamics) against the
// generic recursive Newton–Euler model of dynamics.hpp, to 1e-12: on the PUMA 560, its nominal
// model, a payload, and arms with every length, offset and inertia-tensor entry drawn at random
// (full tensors, off-diagonal products included), so that no term of the generator's symbolic
// derivation goes unchecked.
#include <gtest/gtest.h>

#include "rct/control/model_error.hpp"
#include "rct/robot/arm_dynamics.hpp"
#include "rct/robot/dynamics.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

void expect_matches_rne(const Chain3& chain, std::uint64_t seed) {
  const ArmDynamics closed(chain);
  ASSERT_EQ(closed.form(), DynamicsForm::kClosedForm);
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 300; ++trial) {
    const JointVec q = test::random_vec(rng, 3.2), qd = test::random_vec(rng, 3.0),
                   tau = test::random_vec(rng, 80.0), u = test::random_vec(rng, 10.0);
    ChainFrames<kJoints> f;
    forward_kinematics(chain, q, f);
    JointMat d;
    JointVec h;
    closed.mass_and_bias(q, qd, d, h);
    const JointMat d_ref = mass_matrix(chain, f);
    const JointVec h_ref = bias_torque(chain, f, qd);
    EXPECT_LT((d - d_ref).cwiseAbs().maxCoeff(), 1e-12 * d_ref.cwiseAbs().maxCoeff())
        << "q=" << q.transpose();
    EXPECT_LT((h - h_ref).cwiseAbs().maxCoeff(), 1e-12 * (1 + h_ref.cwiseAbs().maxCoeff()))
        << "q=" << q.transpose() << " qd=" << qd.transpose();
    const JointVec qdd_ref = forward_dynamics(chain, q, qd, tau);
    EXPECT_LT((closed.forward(q, qd, tau) - qdd_ref).norm(), 1e-10 * (1 + qdd_ref.norm()));
    const JointVec tau_ref = inverse_dynamics(chain, q, qd, u);
    EXPECT_LT((closed.inverse(q, qd, u) - tau_ref).norm(), 1e-12 * (1 + tau_ref.norm()));
  }
}

/// A PUMA-twisted arm with random lengths, offsets, masses, centres of mass and full inertia
/// tensors (symmetric positive definite: A A' + 0.01 1).
Chain3 random_arm(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> len(-0.5, 0.5), pos(0.5, 10.0);
  Chain3 c = puma560();
  for (LinkParams& l : c.links) {
    l.a_m = len(rng);
    l.d_m = len(rng);
    l.theta_offset_rad = 3 * len(rng);
    l.mass_kg = pos(rng);
    l.com_m = Vec3(len(rng), len(rng), len(rng));
    Mat3 a;
    for (int i = 0; i < 9; ++i) a.data()[i] = len(rng);
    l.inertia_kgm2 = a * a.transpose() + 0.01 * Mat3::Identity();
  }
  c.gravity_mps2 = Vec3(0.0, 0.0, -pos(rng));
  return c;
}

TEST(Puma3ClosedForm, MatchesRneOnThePuma) { expect_matches_rne(puma560(), 1); }

TEST(Puma3ClosedForm, MatchesRneWithoutFrictionOrRotorInertia) {
  Chain3 c = puma560();
  c.include_friction = false;
  c.include_motor_inertia = false;
  expect_matches_rne(c, 2);
}

TEST(Puma3ClosedForm, MatchesRneOnTheNominalModelAndWithAPayload) {
  ModelError e;
  e.mass_scale = Vec3(0.8, 1.3, 0.7);
  e.inertia_scale = Vec3(1.2, 0.9, 1.1);
  expect_matches_rne(nominal_model(puma560(), e), 3);
  expect_matches_rne(with_payload(puma560(), 2.5), 4);
}

TEST(Puma3ClosedForm, MatchesRneOnRandomArmsWithFullInertiaTensors) {
  std::mt19937_64 rng(5);
  for (int arm = 0; arm < 20; ++arm) expect_matches_rne(random_arm(rng), 100 + arm);
}

TEST(Puma3ClosedForm, RneFormIsTheChainDynamicsBitForBit) {
  const Chain3 chain = puma560();
  const ArmDynamics rne(chain, DynamicsForm::kRne);
  const ChainDynamics<kJoints> prepared(chain);
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 50; ++trial) {
    const JointVec q = test::random_vec(rng, 3.0), qd = test::random_vec(rng, 2.0),
                   tau = test::random_vec(rng, 50.0);
    EXPECT_EQ(rne.forward(q, qd, tau), prepared.forward(q, qd, tau));
    EXPECT_EQ(rne.inverse(q, qd, tau), prepared.inverse(q, qd, tau));
  }
}

TEST(Puma3ClosedForm, RefusesAChainItDoesNotDescribe) {
  Chain3 twisted = puma560();
  twisted.links[1].alpha_rad = 0.1;
  EXPECT_EQ(closed_form_mismatch(twisted), "link 2's twist is not the PUMA 560's");
  try {
    ArmDynamics d(twisted);
    FAIL() << "accepted a chain with another twist";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("link 2's twist"), std::string::npos) << e.what();
  }
  Chain3 tilted = puma560();
  tilted.gravity_mps2 = Vec3(1.0, 0.0, -9.7);
  EXPECT_THROW(ArmDynamics{tilted}, std::invalid_argument);
  // The generic chain handles both.
  EXPECT_NO_THROW(ArmDynamics(twisted, DynamicsForm::kRne));
  EXPECT_NO_THROW(ArmDynamics(tilted, DynamicsForm::kRne));
  EXPECT_THROW(parse_dynamics_form("lagrange"), std::invalid_argument);
  EXPECT_EQ(parse_dynamics_form(to_string(DynamicsForm::kRne)), DynamicsForm::kRne);
}

}  // namespace
}  // namespace rct
