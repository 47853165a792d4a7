// The PID computed-torque scheme (schemes/pid.cpp): its integral and anti-windup against hand
// computation, its effect in the loop, and its keys' bad values.
#include "rct/schemes/pid.hpp"

#include <gtest/gtest.h>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/control/compensator.hpp"
#include "rct/schemes/scheme.hpp"

namespace rct {
namespace {

TEST(Pid, IntegratesTheErrorAndClampsIt) {
  RunConfig cfg;
  cfg.scheme = "pid";
  cfg.block<PidParams>().ki = Vec3(100.0, 200.0, 300.0);
  cfg.block<PidParams>().integral_limit_rad_s = 2e-3;
  const auto scheme = schemes().make("pid");
  EXPECT_EQ(scheme->network(), nullptr);
  const auto comp = make_compensator(*scheme, cfg, run_controller(cfg));
  const JointReference ref{JointVec::Zero(kJoints), JointVec::Zero(kJoints),
                           JointVec::Zero(kJoints)};  // Eigen leaves {} unset
  const JointVec q = JointVec::Zero(kJoints), qd = JointVec::Zero(kJoints);
  const TrackingError err{Vec3(0.5, -1.0, 0.25), JointVec::Zero(kJoints), JointVec::Zero(kJoints)};
  const double T = 1e-3;
  Compensation c(kJoints);
  comp->compensate(SampleView{0, 0.0, T, ref, q, qd, err, cfg.gains}, c);
  // z = T e = (5e-4, -1e-3, 2.5e-4); phi_a = K_I z.
  EXPECT_DOUBLE_EQ(c.phi_a[0], 100.0 * 5e-4);
  EXPECT_DOUBLE_EQ(c.phi_a[1], 200.0 * -1e-3);
  EXPECT_DOUBLE_EQ(c.phi_a[2], 300.0 * 2.5e-4);
  comp->compensate(SampleView{1, T, T, ref, q, qd, err, cfg.gains}, c);
  EXPECT_DOUBLE_EQ(c.phi_a[0], 100.0 * 1e-3);
  EXPECT_DOUBLE_EQ(c.phi_a[1], 200.0 * -2e-3);  // at the clamp
  for (int k = 2; k < 10; ++k)
    comp->compensate(SampleView{k, k * T, T, ref, q, qd, err, cfg.gains}, c);
  EXPECT_DOUBLE_EQ(c.phi_a[0], 100.0 * 2e-3);  // clamped from sample 4 on
  EXPECT_DOUBLE_EQ(c.phi_a[1], 200.0 * -2e-3);
  EXPECT_DOUBLE_EQ(c.phi_a[2], 300.0 * 2e-3);
  EXPECT_EQ(c.phi_d, JointVec::Zero(kJoints));
  EXPECT_EQ(c.phi_tau, JointVec::Zero(kJoints));
}

// K_I's default is a quarter of each joint's Routh–Hurwitz bound K_D K_P of the run's own gains
// (here unequal per joint), read from the compensation; "auto" reads back as itself, a number
// replaces it, and a word that is neither is refused naming both.
TEST(Pid, ItsDefaultKiIsAQuarterOfEachJointsBound) {
  RunConfig cfg;
  set_parameter(cfg, "scheme", "pid");
  EXPECT_EQ(get_parameter(cfg, "pid.ki"), "auto");
  set_parameter(cfg, "gains.kp", "100,400,900");
  set_parameter(cfg, "gains.kd", "20,40,60");
  const auto comp = make_compensator(*schemes().make("pid"), cfg, run_controller(cfg));
  const JointReference ref{JointVec::Zero(kJoints), JointVec::Zero(kJoints),
                           JointVec::Zero(kJoints)};
  const JointVec zero = JointVec::Zero(kJoints);
  const TrackingError err{Vec3(1e-3, 1e-3, 1e-3), zero, zero};
  Compensation c(kJoints);
  comp->compensate(SampleView{0, 0.0, 1e-3, ref, zero, zero, err, cfg.gains}, c);
  // z = T e = 1e-6 on every joint; K_I = K_D K_P / 4 = (500, 4000, 13500).
  EXPECT_DOUBLE_EQ(c.phi_a[0], 500.0 * 1e-6);
  EXPECT_DOUBLE_EQ(c.phi_a[1], 4000.0 * 1e-6);
  EXPECT_DOUBLE_EQ(c.phi_a[2], 13500.0 * 1e-6);
  set_parameter(cfg, "pid.ki", "70");
  EXPECT_EQ(get_parameter(cfg, "pid.ki"), "70");
  set_parameter(cfg, "pid.ki", " auto ");
  EXPECT_FALSE(cfg.block<PidParams>().ki);
  try {
    set_parameter(cfg, "pid.ki", "automatic");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pid.ki: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(
                  "'automatic': expected auto, or 1 number or one per joint, >= 0"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(
      {
        set_parameter(cfg, "pid.ki", "-1");
        validate(cfg);
      },
      ConfigError);
}

TEST(Pid, IntegralActionCutsTheUncompensatedError) {
  RunConfig unc;
  unc.scheme = "uncompensated";
  RunConfig pid = unc;
  pid.scheme = "pid";
  pid.block<PidParams>().ki =
      JointVec::Constant(kJoints, 1e4);  // below K_D K_P = 31250: stable at the high gains
  pid.block<PidParams>().integral_limit_rad_s = 1.0;
  const RunResult a = run_closed_loop(unc), b = run_closed_loop(pid);
  ASSERT_FALSE(b.diverged) << b.message;
  EXPECT_LT(b.metrics.position.sum_squared(), 0.1 * a.metrics.position.sum_squared());
  // Deterministic.
  EXPECT_EQ(run_closed_loop(pid).metrics.position.sum_squared(), b.metrics.position.sum_squared());
}

}  // namespace
}  // namespace rct
