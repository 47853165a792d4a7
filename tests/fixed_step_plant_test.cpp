// The fixed-step integrators (rk4, euler): their order of convergence against a tight CVODE run,
// their place in the closed loop, and the plant's friction scales.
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
  JointVec q0{0.3, -0.4, 2.9}, qd0{0.5, -0.3, 0.8}, tau{5.0, -20.0, 3.0};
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
double plant_error(IntegratorParams::Method m, int substeps) {
  const SmoothInterval s;
  const Chain3& plant = s.plant;
  const JointVec &q0 = s.q0, &qd0 = s.qd0, &tau = s.tau;
  const double t1 = 0.02;
  const std::unique_ptr<CvodePlant> r = s.reference(t1, 1e-12, 1e-14);
  const CvodePlant& ref = *r;
  IntegratorParams p;
  p.method = m;
  p.substeps = substeps;
  FixedStepPlant fixed(ArmDynamics(plant), p, q0, qd0, 0.0);
  EXPECT_TRUE(fixed.advance(tau, t1));
  EXPECT_EQ(fixed.rhs_evaluations(), (m == IntegratorParams::Method::kRk4 ? 4 : 1) * substeps);
  EXPECT_DOUBLE_EQ(fixed.time(), t1);
  return std::max((fixed.q() - ref.q()).cwiseAbs().maxCoeff(),
                  (fixed.qd() - ref.qd()).cwiseAbs().maxCoeff());
}

TEST(FixedStepPlant, Rk4ConvergesAtFourthOrder) {
  const double e1 = plant_error(IntegratorParams::Method::kRk4, 1);
  const double e2 = plant_error(IntegratorParams::Method::kRk4, 2);
  const double e4 = plant_error(IntegratorParams::Method::kRk4, 4);
  // Halving h divides the global error by 2^4 = 16 (within the asymptotic regime).
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.5);
  EXPECT_NEAR(std::log2(e2 / e4), 4.0, 0.5);
}

TEST(FixedStepPlant, EulerConvergesAtFirstOrder) {
  const double e4 = plant_error(IntegratorParams::Method::kEuler, 4);
  const double e8 = plant_error(IntegratorParams::Method::kEuler, 8);
  const double e16 = plant_error(IntegratorParams::Method::kEuler, 16);
  EXPECT_NEAR(std::log2(e4 / e8), 1.0, 0.15);
  EXPECT_NEAR(std::log2(e8 / e16), 1.0, 0.15);
}

TEST(FixedStepPlant, RejectsBadSettings) {
  IntegratorParams p;
  p.method = IntegratorParams::Method::kRk4;
  p.substeps = 0;
  EXPECT_THROW(FixedStepPlant(ArmDynamics(puma560()), p, JointVec::Zero(), JointVec::Zero(), 0.0),
               std::invalid_argument);
  p.substeps = 1;
  p.method = IntegratorParams::Method::kAdams;
  EXPECT_THROW(FixedStepPlant(ArmDynamics(puma560()), p, JointVec::Zero(), JointVec::Zero(), 0.0),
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

// Scales of zero on both kinds of friction are the frictionless plant; a larger Coulomb scale
// makes the uncompensated error larger (friction is unmodelled by default).
TEST(FrictionScales, ZeroScalesAreTheFrictionlessPlantAndLargerScalesHurt) {
  RunConfig zero;
  set_parameter(zero, "model.coulomb_scale", "0");
  set_parameter(zero, "model.viscous_scale", "0");
  RunConfig none;
  none.plant_friction = false;
  const RunResult a = run_closed_loop(zero), b = run_closed_loop(none);
  EXPECT_NEAR(a.metrics.position.sum_squared() / b.metrics.position.sum_squared(), 1.0, 1e-9);
  EXPECT_NEAR(a.metrics.velocity.sum_squared() / b.metrics.velocity.sum_squared(), 1.0, 1e-9);

  RunConfig base, more;
  set_parameter(more, "model.coulomb_scale", "2");
  const RunResult r1 = run_closed_loop(base), r2 = run_closed_loop(more);
  EXPECT_GT(r2.metrics.velocity.sum_squared(), 1.5 * r1.metrics.velocity.sum_squared());
  RunConfig per_joint;
  set_parameter(per_joint, "model.viscous_scale", "1,2,0.5");
  EXPECT_EQ(get_parameter(per_joint, "model.viscous_scale"), "1,2,0.5");
  set_parameter(per_joint, "model.viscous_scale", "-1");
  EXPECT_THROW(validate(per_joint), ConfigError);
}

// rk4x2 is RK4 with two steps per sample, to the bit.
TEST(FixedStepPlant, Rk4x2IsRk4WithTwoStepsPerSample) {
  const JointVec q0(0.3, -0.4, 2.9), qd0(0.5, -0.3, 0.8), tau(5.0, -20.0, 3.0);
  IntegratorParams named, counted;
  named.method = IntegratorParams::Method::kRk4x2;
  counted.method = IntegratorParams::Method::kRk4;
  counted.substeps = 2;
  FixedStepPlant a(ArmDynamics(puma560()), named, q0, qd0, 0.0);
  FixedStepPlant b(ArmDynamics(puma560()), counted, q0, qd0, 0.0);
  for (int k = 1; k <= 50; ++k) {
    ASSERT_TRUE(a.advance(tau, k * 1e-3));
    ASSERT_TRUE(b.advance(tau, k * 1e-3));
  }
  EXPECT_EQ(a.q(), b.q());
  EXPECT_EQ(a.qd(), b.qd());
  EXPECT_EQ(a.rhs_evaluations(), 400);
  named.substeps = 3;  // does not apply to rk4x2 (so a grid over both keys runs rk4x2 once)
  FixedStepPlant c(ArmDynamics(puma560()), named, q0, qd0, 0.0);
  ASSERT_TRUE(c.advance(tau, 1e-3));
  EXPECT_EQ(c.rhs_evaluations(), 8);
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
       {std::pair{IntegratorParams::Method::kRk4x2, 1},
        std::pair{IntegratorParams::Method::kRk4, 1}, std::pair{IntegratorParams::Method::kRk4, 3},
        std::pair{IntegratorParams::Method::kEuler, 8},
        std::pair{IntegratorParams::Method::kEuler, 5}}) {
    IntegratorParams p;
    p.method = method;
    p.substeps = substeps;
    p.error_estimate = true;
    FixedStepPlant fixed(ArmDynamics(plant), p, q0, qd0, 0.0);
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
    EXPECT_GT(truth, 1.0) << to_string(method) << " " << substeps;  // far above the reference's own
    EXPECT_NEAR(fixed.error_estimate_rms() / truth, 1.0, 0.05)
        << to_string(method) << " " << substeps;
    EXPECT_EQ(fixed.rhs_evaluations(),
              (method == IntegratorParams::Method::kEuler ? 1 : 4) *
                  (method == IntegratorParams::Method::kRk4x2 ? 2 : substeps));
  }
}

}  // namespace
}  // namespace rct
