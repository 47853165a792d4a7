// The linear-in-parameters form against the Newton–Euler model it was derived from, and the
// property Slotine–Li's proof needs (Ddot - 2C skew-symmetric, C from the regressor).
#include "rct/robot/arm_regressor.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "rct/control/model_error.hpp"
#include "rct/robot_file/robot_file.hpp"

namespace rct {
namespace {

JointVec random_vec(std::mt19937& g, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(g), u(g), u(g));
}

double max_abs(const JointVec& v) { return v.cwiseAbs().maxCoeff(); }

// The PUMA, its nominal model (no friction) and one with full, asymmetric link inertias.
std::vector<Chain3> arms() {
  Chain3 full = puma560();
  std::mt19937 g(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (LinkParams& l : full.links) {
    l.com_m += Vec3(u(g), u(g), u(g));
    Mat3 off;
    off << 0, u(g), u(g), 0, 0, u(g), 0, 0, 0;
    l.inertia_kgm2 += 0.1 * (off + off.transpose());
  }
  return {puma560(), nominal_model(puma560(), ModelError{}), full};
}

TEST(ArmRegressor, YThetaIsTheNewtonEulerTorqueTo1e12) {
  std::mt19937 g(3);
  for (const Chain3& arm : arms()) {
    const ArmRegressor reg(arm);
    const ChainDynamics<kJoints> rne(arm);
    const ArmParameters theta = arm_parameters(arm);
    for (int trial = 0; trial < 50; ++trial) {
      const JointVec q = random_vec(g, 3.0), qd = random_vec(g, 2.0), qdd = random_vec(g, 5.0);
      ArmRegressorMatrix y;
      reg.evaluate(q, qd, qd, qdd, y);
      const JointVec want = rne.inverse(q, qd, qdd);
      EXPECT_LE(max_abs(y * theta - want), 1e-12 * (1.0 + max_abs(want))) << "trial " << trial;
    }
  }
}

// Every shipped arm (2, 3, 6 and 7 joints; the Panda's modified DH rows): Y theta is its
// Newton-Euler torque, and theta has its 14 N named entries.
TEST(ArmRegressor, YThetaIsTheNewtonEulerTorqueOnEveryShippedArm) {
  std::mt19937 g(13);
  for (const char* file : {"planar2.toml", "puma560-3.toml", "puma560.toml", "panda.toml"}) {
    const ArmDescription arm = robot_description(std::string(RCT_SOURCE_DIR) + "/robots/" + file);
    with_chain(arm, [&](const auto& chain) {
      constexpr int N = chain_joints<std::decay_t<decltype(chain)>>::value;
      const ArmRegressorN<N> reg(chain);
      const ChainDynamics<N> rne(chain);
      const ArmParametersN<N> theta = arm_parameters(chain);
      std::uniform_real_distribution<double> u(-2.0, 2.0);
      const auto draw = [&] {
        VecN<N> v;
        for (int i = 0; i < N; ++i) v[i] = u(g);
        return v;
      };
      for (int trial = 0; trial < 30; ++trial) {
        const VecN<N> q = draw(), qd = draw(), qdd = draw();
        ArmRegressorMatrixN<N> y;
        reg.evaluate(q, qd, qd, qdd, y);
        const VecN<N> want = rne.inverse(q, qd, qdd);
        EXPECT_LE((y * theta - want).cwiseAbs().maxCoeff(),
                  1e-12 * (1.0 + want.cwiseAbs().maxCoeff()))
            << file << ", trial " << trial;
      }
      // theta has 14 N entries, named per joint count.
      EXPECT_EQ(kArmParametersOf<N>, 14 * N);
      EXPECT_EQ(arm_parameter_name(10 * N, N), "rotor1");
      EXPECT_EQ(arm_parameter_name(14 * N - 1, N), "coulomb-" + std::to_string(N));
      return 0;
    });
  }
}

TEST(ArmRegressor, AccelerationColumnsAreTheMassMatrix) {
  std::mt19937 g(5);
  const Chain3 arm = arms()[2];
  const ArmRegressor reg(arm);
  const ChainDynamics<kJoints> rne(arm);
  const ArmParameters theta = arm_parameters(arm);
  const JointVec q = random_vec(g, 3.0), qd = random_vec(g, 2.0), zero = JointVec::Zero(kJoints);
  const MatN<kJoints> d = rne.mass_matrix(rne.state(q));
  ArmRegressorMatrix y0, y;
  reg.evaluate(q, qd, zero, zero, y0);
  for (int j = 0; j < kJoints; ++j) {
    reg.evaluate(q, qd, zero, JointVec::Unit(kJoints, j), y);
    EXPECT_LE(max_abs((y - y0) * theta - d.col(j)), 1e-12 * (1.0 + d.norm()));
  }
}

// C(q, qd) column j = Y(q, qd, e_j, 0) theta - Y(q, qd, 0, 0) theta; Ddot by central differences
// of D along qd. x' (Ddot - 2C) x = 0 for every x, and Ddot = C + C' (Christoffel's form).
TEST(ArmRegressor, ItsCoriolisMatrixMakesDdotMinus2CSkewSymmetric) {
  std::mt19937 g(11);
  for (const Chain3& arm : arms()) {
    const ArmRegressor reg(arm);
    const ChainDynamics<kJoints> rne(arm);
    const ArmParameters theta = arm_parameters(arm);
    for (int trial = 0; trial < 10; ++trial) {
      const JointVec q = random_vec(g, 3.0), qd = random_vec(g, 2.0),
                     zero = JointVec::Zero(kJoints);
      ArmRegressorMatrix y0, y;
      reg.evaluate(q, qd, zero, zero, y0);
      MatN<kJoints> c;
      for (int j = 0; j < kJoints; ++j) {
        reg.evaluate(q, qd, JointVec::Unit(kJoints, j), zero, y);
        c.col(j) = (y - y0) * theta;
      }
      const double h = 1e-6;
      const MatN<kJoints> ddot =
          (rne.mass_matrix(rne.state(q + h * qd)) - rne.mass_matrix(rne.state(q - h * qd))) /
          (2 * h);
      const MatN<kJoints> n = ddot - 2 * c;
      EXPECT_LT((n + n.transpose()).cwiseAbs().maxCoeff(), 1e-7 * (1.0 + ddot.norm()));
      EXPECT_LT((ddot - c - c.transpose()).cwiseAbs().maxCoeff(), 1e-7 * (1.0 + ddot.norm()));
      // And the velocity product is h(q, qd): C(q, qd) qd + G = the Newton–Euler bias.
      EXPECT_LE(max_abs(c * qd + y0.leftCols(30) * theta.head(30) - rne.bias(rne.state(q), qd)),
                1e-11 * (1.0 + max_abs(rne.bias(rne.state(q), qd))));
    }
  }
}

TEST(ArmRegressor, NamesItsParameters) {
  EXPECT_EQ(arm_parameter_name(0), "m1");
  EXPECT_EQ(arm_parameter_name(13), "mcz2");
  EXPECT_EQ(arm_parameter_name(29), "Izz3");
  EXPECT_EQ(arm_parameter_name(30), "rotor1");
  EXPECT_EQ(arm_parameter_name(35), "viscous3");
  EXPECT_EQ(arm_parameter_name(36), "coulomb+1");
  EXPECT_EQ(arm_parameter_name(41), "coulomb-3");
}

}  // namespace
}  // namespace rct
