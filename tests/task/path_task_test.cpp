// The path task (the circle, and the figure eight where it differs): geometry, IK consistency, and
// derivatives by finite differences.
#include "rct/task/path_task.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

#include "rct/robot/kinematics.hpp"
#include "rct/robot/numerical_ik.hpp"

namespace rct {
namespace {

TEST(PathTask, HasTheStatedDiameterTiltAndPeriod) {
  const PathParams p;
  const PathTask task(puma560(), p);
  const Vec3 n = task.normal();
  // Tilted 45 deg out of the horizontal plane.
  EXPECT_NEAR(std::acos(std::abs(n.dot(Vec3::UnitZ()))) * 180 / std::numbers::pi, 45.0, 1e-12);
  double max_d = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double t = 4.0 * k / 400;
    const Vec3 x = task.cartesian(t).x;
    EXPECT_NEAR((x - p.centre_m).norm(), 0.15, 1e-15);         // radius
    EXPECT_NEAR((x - p.centre_m).dot(n), 0.0, 1e-15);          // in the plane
    EXPECT_LT((task.cartesian(t + 4.0).x - x).norm(), 1e-12);  // period 4 s
    for (int j = 0; j < 400; ++j)
      max_d = std::max(max_d, (task.cartesian(4.0 * j / 400).x - x).norm());
  }
  EXPECT_NEAR(max_d, 0.30, 1e-12);
  // Not periodic at half the period.
  EXPECT_GT((task.cartesian(2.0).x - task.cartesian(0.0).x).norm(), 0.29);
}

TEST(PathTask, ForwardKinematicsOfTheIkIsThePath) {
  const Chain3 chain = puma560();
  const PathTask task(chain, {});
  for (int k = 0; k <= 8000; ++k) {
    const double t = k * 1e-3;
    const JointReference r = task.joint(t);
    EXPECT_LT((end_point(chain, r.q) - task.cartesian(t).x).norm(), 1e-12) << "t = " << t;
  }
}

TEST(PathTask, JointPathIsContinuousThroughPlusMinusPi) {
  // On the default branch q3 passes -pi; the IK must not jump by 2 pi there.
  const PathTask task(puma560(), {});
  JointVec prev = task.joint(0.0).q;
  for (int k = 1; k <= 8000; ++k) {
    const JointVec q = task.joint(k * 1e-3).q;
    EXPECT_LT((q - prev).cwiseAbs().maxCoeff(), 2e-3) << "t = " << k * 1e-3;
    prev = q;
  }
}

TEST(PathTask, JointVelocityAndAccelerationMatchFiniteDifferences) {
  const PathTask task(puma560(), {});
  constexpr double h = 1e-5;
  for (int k = 0; k < 200; ++k) {
    const double t = 0.02 * k;
    const JointReference r = task.joint(t);
    const JointReference rp = task.joint(t + h), rm = task.joint(t - h);
    EXPECT_LT((r.qd - (rp.q - rm.q) / (2 * h)).norm(), 1e-7) << "t = " << t;
    EXPECT_LT((r.qdd - (rp.qd - rm.qd) / (2 * h)).norm(), 1e-6) << "t = " << t;
    EXPECT_LT((r.qdd - (rp.q - 2 * r.q + rm.q) / (h * h)).norm(), 1e-3) << "t = " << t;
  }
}

TEST(PathTask, RejectsBadParametersAndUnreachablePaths) {
  PathParams p;
  p.diameter_m = -0.1;
  EXPECT_THROW(PathTask(puma560(), p), std::invalid_argument);
  p = {};
  p.period_s = 0.0;
  EXPECT_THROW(PathTask(puma560(), p), std::invalid_argument);
  p = {};
  p.centre_m = Vec3(1.5, 0.0, 0.0);
  EXPECT_THROW(PathTask(puma560(), p), UnreachableTarget);
}

}  // namespace
}  // namespace rct

namespace rct {
namespace {

// The second task: Gerono's figure eight in the same tilted plane.
TEST(FigureEightTask, IsTheLemniscateInThePlaneWithConsistentDerivatives) {
  PathParams p;
  p.shape = PathShape::kFigureEight;
  const PathTask task(puma560(), p);
  const Vec3 n = task.normal();
  const double r = 0.5 * p.diameter_m;
  double max_u = 0.0, max_v = 0.0;
  for (int k = 0; k < 800; ++k) {
    const double t = 4.0 * k / 800;
    const CartesianReference c = task.cartesian(t);
    const Vec3 d = c.x - p.centre_m;
    EXPECT_NEAR(d.dot(n), 0.0, 1e-15);
    const double x = d.dot(task.u()) / r, y = d.dot(task.v()) / r;
    EXPECT_NEAR(y * y, x * x * (1 - x * x), 1e-12);  // Gerono: y^2 = x^2 (1 - x^2) (r = 1)
    max_u = std::max(max_u, std::abs(x));
    max_v = std::max(max_v, std::abs(y));
    EXPECT_LT((task.cartesian(t + 4.0).x - c.x).norm(), 1e-12);
    constexpr double h = 1e-5;
    const CartesianReference a = task.cartesian(t - h), b = task.cartesian(t + h);
    EXPECT_LT((c.xd - (b.x - a.x) / (2 * h)).norm(), 1e-8);
    EXPECT_LT((c.xdd - (b.xd - a.xd) / (2 * h)).norm(), 1e-7);
  }
  EXPECT_NEAR(max_u, 1.0, 1e-4);
  EXPECT_NEAR(max_v, 0.5, 1e-4);
  EXPECT_LT((task.cartesian(0.0).x - p.centre_m).norm(), 1e-15);  // starts at the crossing
  EXPECT_LT((task.cartesian(2.0).x - p.centre_m).norm(), 1e-12);  // and crosses it at P/2
  EXPECT_EQ(parse_path_shape("figure8"), PathShape::kFigureEight);
  EXPECT_THROW(parse_path_shape("square"), std::invalid_argument);
}

// The PUMA with a shoulder offset a1 and its last twist at -80 deg: no analytic solution.
Chain3 skewed_arm() {
  Chain3 c = puma560();
  c.links[0].a_m = 0.05;
  c.links[2].alpha_rad = -80 * std::numbers::pi / 180;
  return c;
}

TEST(NumericalIkTask, OnThePumaItIsTheAnalyticReference) {
  const Chain3 arm = puma560();
  const PathTask analytic(arm, {});
  PathParams p;
  p.ik = IkMethod::kNumerical;
  p.ik_start_rad = analytic.joint(0.0).q + Vec3(0.2, -0.2, 0.2);
  const PathTask numerical(arm, p);
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 4e-3;  // two cycles
    const JointReference a = analytic.joint(t), n = numerical.joint(t);
    ASSERT_LT((a.q - n.q).cwiseAbs().maxCoeff(), 1e-10) << t;
    ASSERT_LT((a.qd - n.qd).cwiseAbs().maxCoeff(), 1e-9) << t;
    ASSERT_LT((a.qdd - n.qdd).cwiseAbs().maxCoeff(), 1e-8) << t;
  }
}

TEST(NumericalIkTask, AnArmWithoutAClosedFormFollowsThePathSmoothly) {
  const Chain3 arm = skewed_arm();
  ASSERT_FALSE(puma_geometry_mismatch(arm).empty());
  for (const PathShape shape : {PathShape::kCircle, PathShape::kFigureEight}) {
    PathParams p;
    p.shape = shape;
    p.ik_start_rad = Vec3(0.5, 1.0, -2.5);
    ASSERT_TRUE(solves_numerically(arm, p));
    const PathTask task(arm, p);
    constexpr double h = 1e-5;
    for (int k = 0; k <= 1600; ++k) {
      const double t = k * 5e-3;  // two cycles, across the seeds and the cycle boundary
      SCOPED_TRACE(std::string(to_string(shape)) + " at t = " + std::to_string(t));
      const JointReference r = task.joint(t);
      ASSERT_LE((end_point(arm, r.q) - task.cartesian(t).x).norm(), kIkTolerance_m);
      const JointReference before = task.joint(t - h), after = task.joint(t + h);
      EXPECT_LT(((after.q - before.q) / (2 * h) - r.qd).cwiseAbs().maxCoeff(), 1e-5);
      EXPECT_LT(((after.qd - before.qd) / (2 * h) - r.qdd).cwiseAbs().maxCoeff(), 1e-4);
    }
  }
}

TEST(NumericalIkTask, RefusesTheAnalyticSolutionOnAnotherGeometryAndAnUnreachableStart) {
  PathParams analytic;
  analytic.ik = IkMethod::kAnalytic;
  EXPECT_THROW(PathTask(skewed_arm(), analytic), std::invalid_argument);
  PathParams far;
  far.centre_m = Vec3(1.5, 0.0, 0.0);  // beyond the arm's 0.864 m
  try {
    PathTask task(skewed_arm(), far);
    FAIL() << "accepted";
  } catch (const UnreachableTarget& e) {
    EXPECT_NE(std::string(e.what()).find("does not reach the path's start"), std::string::npos)
        << e.what();
  }
}

// A horizontal circle about the base axis winds joint 1 once a cycle: q_d cannot repeat. The
// analytic solution jumps a turn half way (within pi of its start), the numerical one would at
// the cycle's end; both are refused before a run, where they diverged before.
TEST(PathTask, APathThatWindsAJointAroundIsRefused) {
  PathParams around;
  around.centre_m = Vec3(0.0, 0.0, 0.2);
  around.diameter_m = 0.9;
  around.tilt_deg = 0.0;
  for (const IkMethod ik : {IkMethod::kAnalytic, IkMethod::kNumerical}) {
    SCOPED_TRACE(to_string(ik));
    around.ik = ik;
    around.ik_start_rad = Vec3(0.0, 0.8, -2.8);
    try {
      PathTask task(puma560(), around);
      FAIL() << "accepted";
    } catch (const UnreachableTarget& e) {
      EXPECT_NE(std::string(e.what()).find("joint 1"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("q_d"), std::string::npos) << e.what();
    }
  }
}

// The singularity margin is relative to the arm's size: the PUMA scaled by 0.3, on its task scaled
// by 0.3, is the same geometry and is accepted (|det J| is 0.027 of the PUMA's).
TEST(PathTask, TheSingularityMarginScalesWithTheArm) {
  Chain3 small = puma560();
  for (LinkParams& l : small.links) {
    l.a_m *= 0.3;
    l.d_m *= 0.3;
  }
  small.end_point_m *= 0.3;
  PathParams p;
  p.centre_m *= 0.3;
  p.diameter_m *= 0.3;
  const PathTask big(puma560(), PathParams{}), scaled(small, p);
  for (int k = 0; k < 100; ++k) {
    const double t = 0.04 * k;
    EXPECT_LT((scaled.joint(t).q - big.joint(t).q).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// A path file's text: the default circle's end points (or joint angles) at n even times, closed.
std::string sampled_circle_file(int n, bool joints) {
  const PathTask circle(puma560(), {});
  std::ostringstream s;
  s.precision(17);
  s << (joints ? "t,q_1,q_2,q_3\n" : "t,x,y,z\n");
  for (int i = 0; i <= n; ++i) {
    const double t = 4.0 * (i % n) / n;
    const Vec3 v = joints ? Vec3(circle.joint(t).q) : circle.cartesian(t).x;
    s << 4.0 * i / n << "," << v.x() << "," << v.y() << "," << v.z() << "\n";
  }
  return s.str();
}

PathParams file_path(const std::string& text) {
  PathParams p;
  p.shape = PathShape::kFile;
  p.file = std::make_shared<const PathFile>(parse_path_file(text, "circle.csv"));
  return p;
}

// Waypoints of the circle every 1/64 of a cycle: the spline's end point is the circle to its
// interpolation error (5/384 h^4 max|x''''| = 1.8e-7 m at h = 1/16 s, r w^4 = 0.91 m/s^4), and the
// joint reference is the circle's to the same order; the IK of the spline's points is exact.
TEST(PathFileTask, WaypointsSampledFromTheCircleFollowTheCircle) {
  const PathTask circle(puma560(), {}), file(puma560(), file_path(sampled_circle_file(64, false)));
  EXPECT_FALSE(follows_joint_file(file.params()));
  double dx = 0.0, dq = 0.0, dqd = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 8e-3;  // two cycles
    dx = std::max(dx, (file.cartesian(t).x - circle.cartesian(t).x).norm());
    const JointReference a = file.joint(t), b = circle.joint(t);
    dq = std::max(dq, (a.q - b.q).cwiseAbs().maxCoeff());
    dqd = std::max(dqd, (a.qd - b.qd).cwiseAbs().maxCoeff());
    ASSERT_LT((end_point(puma560(), a.q) - file.cartesian(t).x).norm(), 1e-12) << t;
  }
  EXPECT_LT(dx, 2e-7);
  EXPECT_GT(dx, 1e-9);  // it is the spline, not the circle
  EXPECT_LT(dq, 2e-6);
  EXPECT_LT(dqd, 2e-5);
}

TEST(PathFileTask, AWaypointPathsJointDerivativesMatchFiniteDifferences) {
  PathParams p = file_path(sampled_circle_file(16, false));
  for (const IkMethod ik : {IkMethod::kAnalytic, IkMethod::kNumerical}) {
    p.ik = ik;
    p.ik_start_rad = PathTask(puma560(), {}).joint(0.0).q + Vec3(0.1, 0.1, -0.1);
    const PathTask task(puma560(), p);
    constexpr double h = 1e-5;
    for (int k = 0; k <= 800; ++k) {
      const double t = k * 1e-2 + 1e-3;
      const JointReference r = task.joint(t), l = task.joint(t - h), u = task.joint(t + h);
      ASSERT_LT(((u.q - l.q) / (2 * h) - r.qd).cwiseAbs().maxCoeff(), 1e-5) << t;
      ASSERT_LT(((u.qd - l.qd) / (2 * h) - r.qdd).cwiseAbs().maxCoeff(), 1e-4) << t;
    }
  }
}

// A joint file is followed as written (its knots exactly), and its end point is its kinematics.
TEST(PathFileTask, AJointFileIsFollowedAsWrittenAndItsCartesianIsItsKinematics) {
  const PathParams p = file_path(sampled_circle_file(32, true));
  const PathTask task(puma560(), p), circle(puma560(), {});
  EXPECT_TRUE(follows_joint_file(task.params()));
  const PeriodicSpline& s = p.file->spline;
  for (std::size_t i = 0; i < s.knots().size(); ++i)
    for (int j = 0; j < kJoints; ++j)
      EXPECT_EQ(task.joint(s.knots()[i]).q[j], s.values()(Eigen::Index(i), j));
  constexpr double h = 1e-5;
  for (int k = 0; k < 400; ++k) {
    const double t = k * 2e-2 + 3e-3;
    const CartesianReference x = task.cartesian(t), l = task.cartesian(t - h),
                             u = task.cartesian(t + h);
    ASSERT_LT((x.x - end_point(puma560(), task.joint(t).q)).norm(), 1e-15) << t;
    ASSERT_LT(((u.x - l.x) / (2 * h) - x.xd).norm(), 1e-7) << t;
    ASSERT_LT(((u.xd - l.xd) / (2 * h) - x.xdd).norm(), 1e-6) << t;
    ASSERT_LT((x.x - circle.cartesian(t).x).norm(), 1e-5)
        << t;  // the circle, to the spline's error
  }
}

// A bump 3 ms wide in joint 1 (rows every millisecond, 0.6 rad at t = 2.002 s), between two of
// 720 even checks (2.0 and 2.0056 s: they see 0.001 rad and less), is still checked: the checks
// are four per row interval.
TEST(PathFileTask, ANarrowBumpBetweenCoarseChecksIsChecked) {
  std::ostringstream text;
  text << "t,q_1,q_2,q_3\n";
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * 1e-3, u = (t - 2.002) / 0.0008;
    text << (k == 4000 ? 4.0 : t) << "," << (k == 4000 ? 0.0 : 0.6 * std::exp(-u * u))
         << ",-0.5,1\n";
  }
  PathParams p;
  p.shape = PathShape::kFile;
  p.file = std::make_shared<const PathFile>(parse_path_file(text.str(), "bump.csv"));
  Chain3 limited = puma560();
  limited.links[0].q_max_rad = 0.5;
  EXPECT_NO_THROW(PathTask(puma560(), p));
  try {
    PathTask task(limited, p);
    FAIL() << "accepted";
  } catch (const UnreachableTarget& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bump.csv leaves joint 1's range"), std::string::npos) << what;
    EXPECT_NE(what.find("(bump.csv lines 20"), std::string::npos) << what;  // rows near t = 2
  }
}

TEST(PathFileTask, RefusesAnotherPeriodAnotherJointCountAndALimitNamingTheRows) {
  const auto refusal = [](const PathParams& p) -> std::string {
    try {
      PathTask task(puma560(), p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(accepted)";
  };
  PathParams p = file_path(sampled_circle_file(16, true));
  p.period_s = 5.0;
  EXPECT_EQ(refusal(p),
            "circle.csv's cycle lasts 4 s (its last row's t), but task.period_s is 5 s: set "
            "task.period_s = 4");
  PathParams two;
  two.shape = PathShape::kFile;
  two.file = std::make_shared<const PathFile>(
      parse_path_file("# two joints\nt,q_1,q_2\n0,0,0\n1,1,1\n2,0,0\n", "two.csv"));
  two.period_s = 2.0;
  EXPECT_EQ(refusal(two), "two.csv:2: 2 joint angles a row; the arm has 3 joints");
  for (const bool joints : {true, false}) {
    Chain3 limited = puma560();
    limited.links[1].q_max_rad = PathTask(puma560(), {}).joint(0.0).q[1] + 0.01;
    try {
      PathTask task(limited, file_path(sampled_circle_file(16, joints)));
      FAIL() << "accepted";
    } catch (const UnreachableTarget& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("circle.csv leaves joint 2's range"), std::string::npos) << what;
      EXPECT_NE(what.find("(circle.csv lines "), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace rct
