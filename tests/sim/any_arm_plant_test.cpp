// The plant of an arm of any joint count (2 to 7): ArmDynamics evaluates each shipped arm as its
// chain's own Newton–Euler recursion does, to the bit; every integrator advances it; the energy of
// an unforced, frictionless arm stays what it was (the independent check of the whole right-hand
// side and its integration); and the fixed-size state vector gives the serial one's bits.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <ostream>
#include <random>
#include <string>

#include "rct/robot/arm_dynamics.hpp"
#include "rct/robot/dynamics.hpp"
#include "rct/robot/kinematics.hpp"
#include "rct/robot_file/robot_file.hpp"
#include "rct/sim/cvode_plant.hpp"
#include "rct/sim/integrator_method.hpp"

namespace rct {
namespace {

const std::string kRobots = std::string(RCT_SOURCE_DIR) + "/robots/";

struct ShippedArm {
  const char* file;
  int joints;
};
// Test names and messages show the file, not the struct's bytes.
void PrintTo(const ShippedArm& a, std::ostream* os) { *os << a.file; }

const ShippedArm kArms[] = {
    {"planar2.toml", 2}, {"puma560-3.toml", 3}, {"puma560.toml", 6}, {"panda.toml", 7}};

JointVec random_joints(std::mt19937_64& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  JointVec v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

bool same_bits(const JointVec& a, const JointVec& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())) == 0;
}

class AnyArm : public ::testing::TestWithParam<ShippedArm> {
 protected:
  ArmDescription arm = robot_description(kRobots + GetParam().file);
};

TEST_P(AnyArm, ItsDynamicsAreItsChainsNewtonEulerToTheBit) {
  ASSERT_EQ(arm.joints(), GetParam().joints);
  with_chain(arm, [&](const auto& chain) {
    constexpr int N = chain_joints<std::decay_t<decltype(chain)>>::value;
    const ArmDynamics dynamics(chain, DynamicsForm::kRne);
    const ChainDynamics<N> rne(chain);
    EXPECT_EQ(dynamics.joints(), N);
    EXPECT_EQ(dynamics.description().joints(), N);
    std::mt19937_64 rng(5);
    for (int k = 0; k < 20; ++k) {
      const JointVec q = random_joints(rng, N, 2.5), qd = random_joints(rng, N, 1.5),
                     u = random_joints(rng, N, 10.0);
      const VecN<N> qf = q, qdf = qd, uf = u;
      EXPECT_TRUE(same_bits(dynamics.forward(q, qd, u), JointVec(rne.forward(qf, qdf, uf))));
      EXPECT_TRUE(same_bits(dynamics.inverse(q, qd, u), JointVec(rne.inverse(qf, qdf, uf))));
      EXPECT_TRUE(same_bits(dynamics.friction(qd), JointVec(rne.friction(qdf))));
      JointMat d;
      JointVec h;
      dynamics.mass_and_bias(q, qd, d, h);
      const auto s = rne.state(qf);
      const MatN<N> df = rne.mass_matrix(s);
      EXPECT_EQ(d.rows(), N);
      EXPECT_EQ(std::memcmp(d.data(), df.data(), sizeof(double) * N * N), 0);
      EXPECT_TRUE(same_bits(h, JointVec(rne.bias(s, qdf))));
    }
    if constexpr (N != 3) {
      EXPECT_THROW(ArmDynamics(chain, DynamicsForm::kClosedForm), std::invalid_argument);
      EXPECT_THROW((void)dynamics.chain(), std::logic_error);
    }
  });
}

// Unforced and frictionless, the arm's energy 1/2 qd' D qd + V is constant: each integrator's
// drift over half a second of free motion from a random state, at its own order, is far below the
// energy's size (CVODE at the default tolerances, the fixed-step ones at their default step).
TEST_P(AnyArm, EveryIntegratorKeepsTheEnergyOfTheFreeArm) {
  with_chain(arm, [&](auto chain) {
    constexpr int N = chain_joints<std::decay_t<decltype(chain)>>::value;
    chain.include_friction = false;
    const ArmDynamics dynamics(chain, DynamicsForm::kRne);
    const auto energy = [&](const JointVec& q, const JointVec& qd) {
      ChainFrames<N> f;
      forward_kinematics(chain, VecN<N>(q), f);
      const VecN<N> qdf = qd;
      return 0.5 * qdf.dot(mass_matrix(chain, f) * qdf) + potential_energy(chain, f);
    };
    std::mt19937_64 rng(9);
    const JointVec q0 = random_joints(rng, N, 1.5), qd0 = random_joints(rng, N, 1.0);
    const double e0 = energy(q0, qd0);
    for (const auto* entry : integrator_methods().entries()) {
      const std::string& method = entry->name;
      SCOPED_TRACE(method);
      IntegratorParams p;
      p.method = method;
      p.substeps = 4;
      const auto plant = make_plant_integrator(dynamics, p, q0, qd0, 0.0);
      const JointVec zero = JointVec::Zero(N);
      double drift = 0;
      for (int k = 1; k <= 500; ++k) {
        ASSERT_TRUE(plant->advance(zero, k * 1e-3)) << plant->error();
        drift = std::max(drift, std::abs(energy(plant->q(), plant->qd()) - e0));
      }
      EXPECT_EQ(plant->q().size(), N);
      const double tolerance = method == "euler" ? 1e-1 : 1e-5;
      EXPECT_LT(drift, tolerance * (1.0 + std::abs(e0))) << "E0 = " << e0;
      std::printf("%s, %s: energy drift %.2e of %.3g J\n", GetParam().file, method.c_str(), drift,
                  e0);
    }
  });
}

// The fixed-size state vector of 2 N doubles gives the serial vector's bits on a whole run.
TEST_P(AnyArm, TheFixedSizeStateVectorGivesTheSerialOnesBits) {
  with_chain(arm, [&](const auto& chain) {
    constexpr int N = chain_joints<std::decay_t<decltype(chain)>>::value;
    const ArmDynamics dynamics(chain, DynamicsForm::kRne);
    std::mt19937_64 rng(13);
    const JointVec q0 = random_joints(rng, N, 1.5), qd0 = random_joints(rng, N, 1.0);
    CvodePlant fixed(dynamics, IntegratorParams{}, q0, qd0, 0.0, CvodePlant::Multistep::kAdams,
                     StateVector::kFixedSize);
    CvodePlant serial(dynamics, IntegratorParams{}, q0, qd0, 0.0, CvodePlant::Multistep::kAdams,
                      StateVector::kSerial);
    for (int k = 1; k <= 200; ++k) {
      const JointVec tau = random_joints(rng, N, 5.0);
      ASSERT_TRUE(fixed.advance(tau, k * 1e-3)) << fixed.error();
      ASSERT_TRUE(serial.advance(tau, k * 1e-3)) << serial.error();
    }
    EXPECT_TRUE(same_bits(fixed.q(), serial.q()));
    EXPECT_TRUE(same_bits(fixed.qd(), serial.qd()));
    EXPECT_EQ(fixed.rhs_evaluations(), serial.rhs_evaluations());
  });
}

// A state or a torque of another count than the arm's is refused by every integrator, at the
// start, at a reset and at a step (a release build would otherwise read past its end, silently).
TEST(AnyArmPlant, AStateOrTorqueOfAnotherCountIsRefused) {
  const ArmDescription arm = robot_description(kRobots + "puma560.toml");
  with_chain(arm, [&](const auto& chain) {
    const ArmDynamics dynamics(chain, DynamicsForm::kRne);
    const JointVec three = JointVec::Zero(3), six = JointVec::Zero(6);
    for (const auto* entry : integrator_methods().entries()) {
      SCOPED_TRACE(entry->name);
      IntegratorParams p;
      p.method = entry->name;
      EXPECT_THROW(make_plant_integrator(dynamics, p, three, three, 0.0), std::invalid_argument);
      EXPECT_THROW(make_plant_integrator(dynamics, p, six, three, 0.0), std::invalid_argument);
      const auto plant = make_plant_integrator(dynamics, p, six, six, 0.0);
      EXPECT_THROW(plant->reset_state(three, three), std::invalid_argument);
      EXPECT_THROW(plant->set_plant(ArmDynamics(puma560())), std::invalid_argument);
      EXPECT_FALSE(plant->advance(three, 1e-3));
      EXPECT_FALSE(plant->error().empty());
      EXPECT_TRUE(plant->advance(six, 1e-3)) << plant->error();
    }
  });
}

INSTANTIATE_TEST_SUITE_P(ShippedArms, AnyArm, ::testing::ValuesIn(kArms), [](const auto& info) {
  std::string name = info.param.file;
  name = name.substr(0, name.find('.'));
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
});

}  // namespace
}  // namespace rct
