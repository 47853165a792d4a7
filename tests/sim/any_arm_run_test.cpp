// The closed loop on an arm of any joint count (2, 6 and 7: the shipped arms other than the
// paper's): the per-joint keys sized by the robot, the ideal error response of a perfect model
// (eq. 5, per joint), every scheme running and learning, the time series' columns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/experiment/config_file.hpp"
#include "rct/experiment/run_output.hpp"
#include "rct/robot/kinematics.hpp"
#include "rct/schemes/scheme.hpp"
#include "shipped_arm_tasks.hpp"

namespace rct {
namespace {

using test::arm_name;
using test::ArmCase;
using test::on_arm;

const std::string kRobots = std::string(RCT_SOURCE_DIR) + "/robots/";

class AnyArmRun : public ::testing::TestWithParam<ArmCase> {};

TEST_P(AnyArmRun, PerJointKeysHaveOneNumberPerJointOfTheRobot) {
  const ArmCase& a = GetParam();
  const RunConfig c = on_arm(a);
  EXPECT_EQ(c.joints(), a.joints);
  EXPECT_EQ(c.dynamics, DynamicsForm::kRne);  // the closed form is the PUMA-3's
  for (const ParameterRow<RunConfig>& r : parameter_rows()) {
    if (!r.per_joint || r.key == "pid.ki") continue;  // pid.ki: auto, or as given
    const JointVec v = parse_joint_values(r.get(c), c.joints());
    EXPECT_EQ(v.size(), a.joints) << r.key << " = " << r.get(c);
  }
  EXPECT_EQ(c.gains.kp, JointVec::Constant(a.joints, 625.0));
  EXPECT_EQ(get_parameter(c, "gains.kp"), "625");
  EXPECT_EQ(get_parameter(c, "sensing.encoder_counts"),
            std::string(a.joints == 2   ? "0,0"
                        : a.joints == 6 ? "0,0,0,0,0,0"
                                        : "0,0,0,0,0,0,0"));
  // One number set after the robot fills every joint; a list of another count is refused by name.
  RunConfig d = c;
  set_parameter(d, "gains.kd", "30");
  EXPECT_EQ(d.gains.kd, JointVec::Constant(a.joints, 30.0));
  set_parameter(d, "sim.q0_offset_rad", "0.1,0.2,0.3");
  try {
    validate(d);
    FAIL() << "accepted three offsets";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "sim.q0_offset_rad: 3 numbers for an arm of " +
                                         std::to_string(a.joints) +
                                         " joints (one number sets every joint)");
  }
  // A list of the robot's count set before the robot is kept; a uniform one is refitted.
  RunConfig e;
  std::string list;
  for (int i = 0; i < a.joints; ++i) list += (i ? "," : "") + std::to_string(100 + i);
  set_parameter(e, "servo.torque_limit_nm", list);
  set_parameter(e, "model_error.mass_scale", "0.7");
  set_parameter(e, "robot", kRobots + a.file);
  EXPECT_EQ(e.actuation.torque_limit_nm[a.joints - 1], 100.0 + a.joints - 1);
  EXPECT_EQ(e.model_error.mass_scale, JointVec::Constant(a.joints, 0.7));
}

// The robot chooses the dynamics form until model.dynamics is set, in either order; pid.ki, a
// block's key, is refitted and checked by the robot's count like the others.
TEST(AnyArmKeys, TheDynamicsFormAndPidKiDoNotDependOnTheKeysOrder) {
  const std::string panda = kRobots + "panda.toml";
  RunConfig c;
  set_parameter(c, "robot", panda);
  EXPECT_EQ(c.dynamics, DynamicsForm::kRne);
  set_parameter(c, "robot", "puma560-3");
  EXPECT_EQ(c.dynamics, DynamicsForm::kClosedForm);  // the built-in arm gets it back
  for (const bool dynamics_first : {true, false}) {
    RunConfig d;
    if (dynamics_first) set_parameter(d, "model.dynamics", "closed_form");
    set_parameter(d, "robot", panda);
    if (!dynamics_first) set_parameter(d, "model.dynamics", "closed_form");
    try {
      validate(d);
      FAIL() << "the closed form was accepted for the Panda";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("model.dynamics: the closed form does not describe"),
                std::string::npos)
          << e.what();
    }
  }
  // model.dynamics = auto hands the choice back to the robot (a result's parameters rerun on
  // another arm).
  RunConfig back;
  set_parameter(back, "model.dynamics", "closed_form");
  set_parameter(back, "robot", panda);
  set_parameter(back, "model.dynamics", "auto");
  EXPECT_EQ(back.dynamics, DynamicsForm::kRne);
  validate(back);
  // A file's list equal on every joint is that number on every joint, before or after the robot.
  for (const bool robot_first : {true, false}) {
    std::vector<Assignment> keys = {{"sim.q0_offset_rad", "0,0,0", "f.toml:2"}};
    keys.insert(robot_first ? keys.begin() : keys.end(), {"robot", panda, "f.toml:1"});
    RunConfig f;
    apply_assignments(f, keys);
    EXPECT_EQ(f.q0_offset_rad, JointVec::Zero(7));
    validate(f);
  }
  RunConfig p;
  set_parameter(p, "scheme", "pid");
  set_parameter(p, "pid.ki", "5,5,5");
  set_parameter(p, "robot", kRobots + "planar2.toml");
  EXPECT_EQ(get_parameter(p, "pid.ki"), "5");
  set_parameter(p, "pid.ki", "1,2,3");
  try {
    validate(p);
    FAIL() << "three pid.ki for two joints";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "pid.ki: 3 numbers for an arm of 2 joints (one number sets every joint)");
  }
}

// A perfect nominal model and no friction: every joint's error obeys eps'' + K_D eps' + K_P eps
// = 0 (eq. 5), critically damped, eps(t) = e0 (1 + w t) e^{-wt}, to the sampling's O(w T).
TEST_P(AnyArmRun, APerfectModelsErrorFollowsTheIdealSecondOrderEquationOnEveryJoint) {
  RunConfig c = on_arm(GetParam());
  const int n = c.joints();
  set_parameter(c, "model_error.mass_scale", "1");
  set_parameter(c, "model_error.inertia_scale", "1");
  set_parameter(c, "model.friction", "false");
  JointVec e0(n);
  for (int i = 0; i < n; ++i) e0[i] = 0.01 * (i % 2 ? -1.0 : 1.0) * (1.0 + 0.3 * i);
  c.q0_offset_rad = -e0;  // eps = q_d - q
  c.cycles = c.measure_cycle = 1;
  const double w = std::sqrt(c.gains.kp[0]);
  struct Errors : SampleObserver {
    double w;
    JointVec e0;
    double dev = 0;
    void on_sample(const SampleRecord& r) override {
      const JointVec expected = e0 * (1 + w * r.t_s) * std::exp(-w * r.t_s);
      dev = std::max(dev, (r.ref->q - r.q - expected).cwiseAbs().maxCoeff());
    }
  } errors;
  errors.w = w;
  errors.e0 = e0;
  const RunResult r = run_closed_loop(c, &errors);
  ASSERT_FALSE(r.diverged) << r.message;
  EXPECT_LT(errors.dev, 2.0 * w * c.sample_time_s * e0.cwiseAbs().maxCoeff());
  EXPECT_GT(errors.dev, 0.0);
}

// The reference of an arm of other than three joints is the spline through the IK solutions at
// the checked points: between its knots (t = P (k + 1/2) / 720) its end point stays on the path,
// and its q_d, qd_d, qdd_d agree with each other (central differences) and with the path's speed
// (J qd_d = xd).
TEST_P(AnyArmRun, TheSplinedReferenceStaysOnThePathBetweenItsKnots) {
  const RunConfig c = on_arm(GetParam());
  const PathTask task(c.arm, c.task);
  const double P = c.task.period_s, h = 1e-5;
  double off_path = 0, off_speed = 0, fd_qd = 0, fd_qdd = 0;
  for (int k = 0; k < 720; k += 7) {
    const double t = P * (k + 0.5) / 720;
    const CartesianReference x = task.cartesian(t);
    const JointReference r = task.joint(t), before = task.joint(t - h), after = task.joint(t + h);
    std::visit(
        [&](const auto& arm) {
          constexpr int N = chain_joints<std::decay_t<decltype(arm)>>::value;
          ChainFrames<N> f;
          forward_kinematics(arm, VecN<N>(r.q), f);
          off_path = std::max(off_path, (end_point(arm, f) - x.x).norm());
          off_speed =
              std::max(off_speed, (position_jacobian(arm, f) * VecN<N>(r.qd) - x.xd).norm());
        },
        c.arm);
    fd_qd = std::max(fd_qd, ((after.q - before.q) / (2 * h) - r.qd).cwiseAbs().maxCoeff());
    fd_qdd = std::max(fd_qdd, ((after.qd - before.qd) / (2 * h) - r.qdd).cwiseAbs().maxCoeff());
  }
  std::printf("%s: off the path %.3g m, off its speed %.3g m/s, qd %.3g, qdd %.3g\n",
              GetParam().file, off_path, off_speed, fd_qd, fd_qdd);
  EXPECT_LT(off_path, 1e-9);
  EXPECT_LT(off_speed, 1e-6);
  EXPECT_LT(fd_qd, 1e-7);
  EXPECT_LT(fd_qdd, 1e-4);
}

// The Panda as a URDF and as its DH file: the same run to rounding (the placements of a URDF's
// joints against the modified DH rows).
TEST(AnyArmRunFiles, ThePandasUrdfRunsAsItsDhFile) {
  const test::ArmCase& panda = test::shipped_arm_cases().back();
  ASSERT_STREQ(panda.file, "panda.toml");
  RunConfig dh = on_arm(panda), urdf = dh;
  set_parameter(urdf, "robot", kRobots + "panda.urdf");
  for (RunConfig* c : {&dh, &urdf}) {
    set_parameter(*c, "scheme", "B");
    c->cycles = c->measure_cycle = 1;
  }
  const double a = run_closed_loop(dh).metrics.position.sum_squared();
  const double b = run_closed_loop(urdf).metrics.position.sum_squared();
  EXPECT_NEAR(a, b, 1e-9 * a);
}

class AnyArmScheme : public ::testing::TestWithParam<std::tuple<ArmCase, std::string>> {};

// Every registered scheme runs two cycles on the arm without diverging, writes a time series of
// one column per joint, and (but the uncompensated) lowers E_p (the adaptive laws at on_arm's
// gains).
TEST_P(AnyArmScheme, RunsLearnsAndWritesOneColumnPerJoint) {
  const auto& [a, scheme] = GetParam();
  RunConfig c = on_arm(a);
  const RunResult u = run_closed_loop(c);
  set_parameter(c, "scheme", scheme);
  TimeseriesCsv series(c.joints(), timeseries_network_outputs(c), 100);
  const RunResult r = run_closed_loop(c, &series);
  ASSERT_FALSE(r.diverged) << r.message;
  const std::string header = series.text().substr(0, series.text().find('\n'));
  const std::string last = "q_" + std::to_string(a.joints) + ",";
  EXPECT_NE(header.find(last), std::string::npos) << header;
  EXPECT_EQ(header.find("q_" + std::to_string(a.joints + 1) + ","), std::string::npos) << header;
  const double ep = r.metrics.position.sum_squared(), ep_u = u.metrics.position.sum_squared();
  std::printf("%s %s: E_p %.3g (uncompensated %.3g)\n", a.file, scheme.c_str(), ep, ep_u);
  if (scheme == "uncompensated")
    EXPECT_EQ(ep, ep_u);
  else
    EXPECT_LT(ep, ep_u);
}

std::vector<std::string> every_scheme() {
  std::vector<std::string> v;
  for (const auto* e : schemes().entries())
    if (e->name.rfind("test-", 0) != 0) v.push_back(e->name);
  return v;
}

INSTANTIATE_TEST_SUITE_P(ShippedArms, AnyArmRun, ::testing::ValuesIn(test::shipped_arm_cases()),
                         [](const auto& i) { return arm_name(i.param); });
INSTANTIATE_TEST_SUITE_P(ShippedArms, AnyArmScheme,
                         ::testing::Combine(::testing::ValuesIn(test::shipped_arm_cases()),
                                            ::testing::ValuesIn(every_scheme())),
                         [](const auto& i) {
                           return arm_name(std::get<0>(i.param)) + "_" + std::get<1>(i.param);
                         });

}  // namespace
}  // namespace rct
