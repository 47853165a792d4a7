// The fixed-step integrators (rk4, rk4x2, euler): their order of convergence against a tight CVODE
// run, their place in the closed loop, rk4x2 as rk4 with two steps, and the step-doubling estimate.
#include "rct/sim/fixed_step_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/sim/cvode_plant.hpp"

namespace rct {
namespace {

// The plant alone (no friction, so the state is smooth) from a moving state with a constant
// torque, and a tight CVODE run of it to t1: the reference the fixed steps are measured against.
struct SmoothInterval {
  Chain3 plant = [] {
    Chain3 c = puma560();
    c.include_friction = false;
    return c;
  }();
  JointVec q0 = Vec3(0.3, -0.4, 2.9), qd0 = Vec3(0.5, -0.3, 0.8), tau = Vec3(5.0, -20.0, 3.0);
  std::unique_ptr<CvodePlant> reference(double t1, double rtol, double atol) const {
    IntegratorParams tight;
    tight.rtol = rtol;
    tight.atol_q_rad = atol;
    tight.atol_qd_rad_s = atol;
    auto ref = std::make_unique<CvodePlant>(ArmDynamics(plant), tight, q0, qd0, 0.0);
    EXPECT_TRUE(ref->advance(tau, t1));
    return ref;
  }
};

// The error of a method over one 20 ms interval.
double plant_error(FixedStepPlant::Rule rule, int substeps) {
  const SmoothInterval s;
  const Chain3& plant = s.plant;
  const JointVec &q0 = s.q0, &qd0 = s.qd0, &tau = s.tau;
  const double t1 = 0.02;
  const std::unique_ptr<CvodePlant> r = s.reference(t1, 1e-12, 1e-14);
  const CvodePlant& ref = *r;
  FixedStepPlant fixed(ArmDynamics(plant), IntegratorParams{}, q0, qd0, 0.0, rule, substeps);
  EXPECT_TRUE(fixed.advance(tau, t1));
  EXPECT_EQ(fixed.rhs_evaluations(), (rule == FixedStepPlant::Rule::kRk4 ? 4 : 1) * substeps);
  EXPECT_DOUBLE_EQ(fixed.time(), t1);
  return std::max((fixed.q() - ref.q()).cwiseAbs().maxCoeff(),
                  (fixed.qd() - ref.qd()).cwiseAbs().maxCoeff());
}

TEST(FixedStepPlant, Rk4ConvergesAtFourthOrder) {
  const double e1 = plant_error(FixedStepPlant::Rule::kRk4, 1);
  const double e2 = plant_error(FixedStepPlant::Rule::kRk4, 2);
  const double e4 = plant_error(FixedStepPlant::Rule::kRk4, 4);
  // Halving h divides the global error by 2^4 = 16 (within the asymptotic regime).
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.5);
  EXPECT_NEAR(std::log2(e2 / e4), 4.0, 0.5);
}

TEST(FixedStepPlant, EulerConvergesAtFirstOrder) {
  const double e4 = plant_error(FixedStepPlant::Rule::kEuler, 4);
  const double e8 = plant_error(FixedStepPlant::Rule::kEuler, 8);
  const double e16 = plant_error(FixedStepPlant::Rule::kEuler, 16);
  EXPECT_NEAR(std::log2(e4 / e8), 1.0, 0.15);
  EXPECT_NEAR(std::log2(e8 / e16), 1.0, 0.15);
}

TEST(FixedStepPlant, RejectsBadSettings) {
  IntegratorParams p;
  p.method = "rk4";
  p.substeps = 0;
  EXPECT_THROW(make_plant_integrator(ArmDynamics(puma560()), p, JointVec::Zero(kJoints),
                                     JointVec::Zero(kJoints), 0.0),
               std::invalid_argument);
  EXPECT_THROW(FixedStepPlant(ArmDynamics(puma560()), p, JointVec::Zero(kJoints),
                              JointVec::Zero(kJoints), 0.0, FixedStepPlant::Rule::kEuler, 0),
               std::invalid_argument);
  p.method = "rk5";
  p.substeps = 1;
  EXPECT_THROW(make_plant_integrator(ArmDynamics(puma560()), p, JointVec::Zero(kJoints),
                                     JointVec::Zero(kJoints), 0.0),
               std::invalid_argument);
  RunConfig c;
  EXPECT_THROW(set_parameter(c, "integrator.method", "rk5"), ConfigError);
  set_parameter(c, "integrator.substeps", "0");
  EXPECT_THROW(validate(c), ConfigError);
}

// In the closed loop, the uncompensated run (no learning to amplify last-bit differences) with RK4
// at 4 sub-steps of 0.25 ms agrees with CVODE to six digits; Euler with one step per sample does
// not, and its error shrinks as its sub-steps grow.
TEST(FixedStepPlant, ClosedLoopAgreesWithCvodeAtFineSteps) {
  RunConfig c;
  const RunResult cvode = run_closed_loop(c);
  const auto ep = [&](const char* method, int sub) {
    RunConfig f = c;
    set_parameter(f, "integrator.method", method);
    f.integrator.substeps = sub;
    const RunResult r = run_closed_loop(f);
    EXPECT_FALSE(r.diverged);
    EXPECT_EQ(r.rhs_evaluations, (std::string(method) == "rk4" ? 4 : 1) * sub * r.samples);
    return r.metrics.position.sum_squared();
  };
  const double ref = cvode.metrics.position.sum_squared();
  EXPECT_NEAR(ep("rk4", 4) / ref, 1.0, 1e-6);
  const double euler1 = std::abs(ep("euler", 1) / ref - 1.0);
  const double euler8 = std::abs(ep("euler", 8) / ref - 1.0);
  EXPECT_GT(euler1, 1e-5);
  EXPECT_LT(euler8, euler1);
}

// rk4x2 is RK4 with two steps per sample, to the bit.
TEST(FixedStepPlant, Rk4x2IsRk4WithTwoStepsPerSample) {
  const JointVec q0 = Vec3(0.3, -0.4, 2.9), qd0 = Vec3(0.5, -0.3, 0.8), tau = Vec3(5.0, -20.0, 3.0);
  IntegratorParams named, counted;
  named.method = "rk4x2";
  counted.method = "rk4";
  counted.substeps = 2;
  const auto a = make_plant_integrator(ArmDynamics(puma560()), named, q0, qd0, 0.0);
  const auto b = make_plant_integrator(ArmDynamics(puma560()), counted, q0, qd0, 0.0);
  for (int k = 1; k <= 50; ++k) {
    ASSERT_TRUE(a->advance(tau, k * 1e-3));
    ASSERT_TRUE(b->advance(tau, k * 1e-3));
  }
  EXPECT_EQ(a->q(), b->q());
  EXPECT_EQ(a->qd(), b->qd());
  EXPECT_EQ(a->rhs_evaluations(), 400);
  named.substeps = 3;  // does not apply to rk4x2 (so a grid over both keys runs rk4x2 once)
  const auto c = make_plant_integrator(ArmDynamics(puma560()), named, q0, qd0, 0.0);
  ASSERT_TRUE(c->advance(tau, 1e-3));
  EXPECT_EQ(c->rhs_evaluations(), 8);
}

// The step-doubling estimate against the true error of one sample (a tight CVODE run, no friction
// so that the state is smooth): Richardson's estimate is within 5% of it (1% measured) for every
// step count, from the coarser solution (even counts) and the finer one (odd).
TEST(FixedStepPlant, TheStepDoublingEstimateIsTheTrueErrorOfTheSample) {
  const SmoothInterval s;
  const Chain3& plant = s.plant;
  const JointVec &q0 = s.q0, &qd0 = s.qd0, &tau = s.tau;
  const double t1 = 0.04;  // long enough for every error to stand far above the reference's
  const std::unique_ptr<CvodePlant> r = s.reference(t1, 1e-13, 1e-15);
  const CvodePlant& ref = *r;
  for (const auto& [method, substeps] :
       {std::pair{"rk4x2", 1}, std::pair{"rk4", 1}, std::pair{"rk4", 3}, std::pair{"euler", 8},
        std::pair{"euler", 5}}) {
    IntegratorParams p;
    p.method = method;
    p.substeps = substeps;
    p.error_estimate = true;
    const auto made = make_plant_integrator(ArmDynamics(plant), p, q0, qd0, 0.0);
    ASSERT_NE(dynamic_cast<FixedStepPlant*>(made.get()), nullptr) << method;
    FixedStepPlant& fixed = *dynamic_cast<FixedStepPlant*>(made.get());
    ASSERT_TRUE(fixed.advance(tau, t1));
    double sum = 0.0;
    for (int i = 0; i < kJoints; ++i) {
      const double eq =
          (fixed.q()[i] - ref.q()[i]) / (p.rtol * std::abs(fixed.q()[i]) + p.atol_q_rad);
      const double eqd =
          (fixed.qd()[i] - ref.qd()[i]) / (p.rtol * std::abs(fixed.qd()[i]) + p.atol_qd_rad_s);
      sum += eq * eq + eqd * eqd;
    }
    const double truth = std::sqrt(sum / (2 * kJoints));
    EXPECT_GT(truth, 1.0) << method << " " << substeps;  // far above the reference's own
    EXPECT_NEAR(fixed.error_estimate_rms() / truth, 1.0, 0.05) << method << " " << substeps;
    EXPECT_EQ(fixed.rhs_evaluations(), (std::string(method) == "euler" ? 1 : 4) *
                                           (std::string(method) == "rk4x2" ? 2 : substeps));
  }
}

}  // namespace
}  // namespace rct
