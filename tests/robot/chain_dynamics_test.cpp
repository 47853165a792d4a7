// The prepared dynamics used by the integrator and the controller (chain_dynamics.hpp) against
// the reference formulation of dynamics.hpp: D from the Jacobian sum vs from RNE columns, h and f
// from one shared state vs from frames recomputed per call.
#include "rct/robot/chain_dynamics.hpp"

#include <gtest/gtest.h>

#include "rct/control/model_error.hpp"
#include "rct/robot/dynamics.hpp"
#include "rct/robot/puma560.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

void expect_same_dynamics(const Chain3& chain, std::uint64_t seed) {
  const ChainDynamics<kJoints> prepared(chain);
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 200; ++trial) {
    const JointVec q = test::random_vec(rng, 3.0), qd = test::random_vec(rng, 2.0),
                   tau = test::random_vec(rng, 50.0), u = test::random_vec(rng, 10.0);
    ChainFrames<kJoints> f;
    forward_kinematics(chain, q, f);
    const auto s = prepared.state(q);
    const JointMat d_ref = mass_matrix(chain, f);
    EXPECT_LT((prepared.mass_matrix(s) - d_ref).norm(), 1e-12 * d_ref.norm())
        << "q=" << q.transpose();
    const JointVec h_ref = bias_torque(chain, f, qd);
    EXPECT_LT((prepared.bias(s, qd) - h_ref).norm(), 1e-12 * (1 + h_ref.norm()));
    EXPECT_LT((prepared.friction(qd) - friction_torque(chain, qd)).norm(), 1e-13);
    const JointVec qdd_ref = forward_dynamics(chain, q, qd, tau);
    EXPECT_LT((prepared.forward(q, qd, tau) - qdd_ref).norm(), 1e-10 * (1 + qdd_ref.norm()));
    const JointVec tau_ref = inverse_dynamics(chain, q, qd, u);
    EXPECT_LT((prepared.inverse(q, qd, u) - tau_ref).norm(), 1e-10 * (1 + tau_ref.norm()));
  }
}

TEST(ChainDynamics, MatchesTheReferenceFormulationOnThePuma) { expect_same_dynamics(puma560(), 1); }

TEST(ChainDynamics, MatchesWithoutFrictionOrRotorInertia) {
  Chain3 c = puma560();
  c.include_friction = false;
  c.include_motor_inertia = false;
  expect_same_dynamics(c, 2);
}

TEST(ChainDynamics, MatchesOnTheNominalModelAndWithAPayload) {
  expect_same_dynamics(nominal_model(puma560(), ModelError{}), 3);
  expect_same_dynamics(with_payload(puma560(), 2.5), 4);
}

}  // namespace
}  // namespace rct
