// Robot files: the shipped PUMA file is the built-in arm (and a run on it gives the built-in's
// bits), every refusal names its file, line and key, and an arm that is not the PUMA either runs
// (the generic dynamics) or is refused before the run with the reason.
#include "rct/robot_file/robot_file.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <numbers>
#include <random>
#include <regex>
#include <sstream>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/robot/arm_dynamics.hpp"
#include "rct/robot/chain_dynamics.hpp"
#include "rct/robot/kinematics.hpp"
#include "rct/robot_file/robot_format.hpp"
#include "rct/task/path_task.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

const std::string kShipped = std::string(RCT_SOURCE_DIR) + "/robots/puma560-3.toml";

std::string shipped_text() {
  const auto text = read_text_file(kShipped);
  if (!text) throw std::runtime_error("cannot read " + kShipped);
  return *text;
}

// The shipped file with `from` replaced by `to` (once; the test fails if `from` is absent).
std::string edited(const std::string& from, const std::string& to) {
  std::string s = shipped_text();
  const std::size_t at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("no '" + from + "' in the shipped file");
  return s.replace(at, from.size(), to);
}

std::string refusal(const std::string& text) {
  try {
    parse_robot(text, "arm.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(RobotFile, ShippedPumaIsTheBuiltInArmFieldByField) {
  const Chain3 file = std::get<Chain3>(robot_arm(kShipped));
  const Chain3 built_in = puma560();
  for (int i = 0; i < kJoints; ++i) {
    const LinkParams& f = file.links[i];
    const LinkParams& b = built_in.links[i];
    SCOPED_TRACE("joint " + std::to_string(i + 1));
    // Bit for bit: alpha_deg = +-90 must give pi / 2 exactly, as the built-in writes it.
    EXPECT_EQ(f.a_m, b.a_m);
    EXPECT_EQ(f.alpha_rad, b.alpha_rad);
    EXPECT_EQ(f.d_m, b.d_m);
    EXPECT_EQ(f.theta_offset_rad, b.theta_offset_rad);
    EXPECT_EQ(f.q_min_rad, b.q_min_rad);  // both unlimited: the file's qlim lines are comments
    EXPECT_EQ(f.q_max_rad, b.q_max_rad);
    EXPECT_EQ(f.mass_kg, b.mass_kg);
    EXPECT_EQ(f.com_m, b.com_m);
    EXPECT_EQ(f.inertia_kgm2, b.inertia_kgm2);
    EXPECT_EQ(f.motor_inertia_kgm2, b.motor_inertia_kgm2);
    EXPECT_EQ(f.gear_ratio, b.gear_ratio);
    EXPECT_EQ(f.viscous_motor, b.viscous_motor);
    EXPECT_EQ(f.coulomb_pos_motor, b.coulomb_pos_motor);
    EXPECT_EQ(f.coulomb_neg_motor, b.coulomb_neg_motor);
  }
  EXPECT_EQ(file.gravity_mps2, built_in.gravity_mps2);
  EXPECT_EQ(file.end_point_m, built_in.end_point_m);
}

Mat3 rot_x(double a) {
  Mat3 r;
  r << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return r;
}

// The built-in arm as Craig's modified DH table. Row i takes (a, alpha) of standard row i - 1, the
// modified frame i is the standard one moved back by Rx(alpha_i)^-1 Tx(a_i)^-1, so each link's
// centre of mass and inertia, and the end point, are written in it.
std::string modified_dh_text() {
  const Chain3 arm = puma560();
  std::ostringstream t;
  t.precision(17);
  const auto triple = [&t](const Vec3& v) {
    t << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  };
  const LinkParams& last = arm.links[2];
  t << "name = \"PUMA 560 links 1-3, modified DH\"\nconvention = \"modified\"\nend_point_m = ";
  triple(rot_x(last.alpha_rad) * arm.end_point_m + Vec3(last.a_m, 0, 0));
  t << "\n";
  for (int i = 0; i < kJoints; ++i) {
    const LinkParams& l = arm.links[i];
    const Mat3 r = rot_x(l.alpha_rad);
    const Vec3 com = r * l.com_m + Vec3(l.a_m, 0, 0);
    const Mat3 in = r * l.inertia_kgm2 * r.transpose();
    t << "[[joint]]\na_m = " << (i ? arm.links[i - 1].a_m : 0.0)
      << "\nalpha_rad = " << (i ? arm.links[i - 1].alpha_rad : 0.0) << "\nd_m = " << l.d_m
      << "\nmass_kg = " << l.mass_kg << "\ncom_m = ";
    triple(com);
    t << "\ninertia_kgm2 = [" << in(0, 0) << ", " << in(1, 1) << ", " << in(2, 2) << ", "
      << in(0, 1) << ", " << in(1, 2) << ", " << in(0, 2)
      << "]\nmotor_inertia_kgm2 = " << l.motor_inertia_kgm2 << "\ngear_ratio = " << l.gear_ratio
      << "\nviscous_motor = " << l.viscous_motor << "\ncoulomb_motor = [" << l.coulomb_pos_motor
      << ", " << l.coulomb_neg_motor << "]\n";
  }
  return t.str();
}

// The end point by the modified table's own transforms, composed here (the independent truth).
Vec3 modified_dh_end_point(const std::string& text, const JointVec& q) {
  const toml::table doc = toml::parse(text);
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  int i = 0;
  for (const toml::node& n : *doc["joint"].as_array()) {
    const toml::table& j = *n.as_table();
    t = t * Eigen::AngleAxisd(j["alpha_rad"].value<double>().value(), Vec3::UnitX()) *
        Eigen::Translation3d(j["a_m"].value<double>().value(), 0, 0) *
        Eigen::AngleAxisd(q[i++], Vec3::UnitZ()) *
        Eigen::Translation3d(0, 0, j["d_m"].value<double>().value());
  }
  const toml::array& e = *doc["end_point_m"].as_array();
  return t * Vec3(e[0].value<double>().value(), e[1].value<double>().value(),
                  e[2].value<double>().value());
}

TEST(RobotFile, AModifiedDhTableIsTheSameArm) {
  const std::string text = modified_dh_text();
  const Chain3 read = parse_robot(text, "mdh.toml");
  const Chain3 built_in = puma560();
  const ChainDynamics<kJoints> a(read), b(built_in);
  std::mt19937_64 rng(3);
  for (int k = 0; k < 50; ++k) {
    const JointVec q = test::random_vec(rng, 3.0), qd = test::random_vec(rng, 2.0);
    EXPECT_LT((end_point(read, q) - modified_dh_end_point(text, q)).norm(), 1e-14);
    EXPECT_LT((end_point(read, q) - end_point(built_in, q)).norm(), 1e-14);
    const auto sa = a.state(q), sb = b.state(q);
    EXPECT_LT((a.mass_matrix(sa) - b.mass_matrix(sb)).norm(), 1e-12 * b.mass_matrix(sb).norm());
    EXPECT_LT((a.bias(sa, qd) - b.bias(sb, qd)).norm(), 1e-12 * b.bias(sb, qd).norm());
    EXPECT_EQ(a.friction(qd), b.friction(qd));
  }
  // Read as the standard table it is not, it is another arm: the test can tell them apart.
  std::string as_standard = text;
  as_standard.replace(as_standard.find("convention = \"modified\""), 23,
                      "convention = \"standard\"");
  const JointVec q = Vec3(0.3, 0.8, -2.0);
  EXPECT_GT((end_point(parse_robot(as_standard, "sdh.toml"), q) - end_point(built_in, q)).norm(),
            0.01);
}

// The first row's a_0 and alpha_0 place frame 0 away from the base: the table's own transforms,
// composed in the test, give the end point; the PUMA's closed forms refuse the moved base.
TEST(RobotFile, AModifiedTableWithABaseTransformMovesTheBase) {
  std::string text = modified_dh_text();
  text.replace(text.find("alpha_rad = 0\n"), 13, "alpha_rad = 0.5");
  text.replace(text.find("a_m = 0\n"), 7, "a_m = 0.12");
  const Chain3 read = parse_robot(text, "mdh.toml");
  EXPECT_EQ(read.base_m, Vec3(0.12, 0.0, 0.0));
  std::mt19937_64 rng(4);
  for (int k = 0; k < 20; ++k) {
    const JointVec q = test::random_vec(rng, 3.0);
    EXPECT_LT((end_point(read, q) - modified_dh_end_point(text, q)).norm(), 1e-14);
  }
  EXPECT_EQ(closed_form_mismatch(read), "its base frame is moved");
  EXPECT_EQ(puma_geometry_mismatch(read), "its base frame is moved");
}

TEST(RobotFile, DegreesAreExactAtRightAngles) {
  constexpr double pi = std::numbers::pi;
  EXPECT_EQ(degrees_to_radians(90), pi / 2);
  EXPECT_EQ(degrees_to_radians(-90), -pi / 2);
  EXPECT_EQ(degrees_to_radians(180), pi);
  EXPECT_EQ(degrees_to_radians(0), 0.0);
  EXPECT_NEAR(degrees_to_radians(45), pi / 4, 1e-16);
  EXPECT_NEAR(degrees_to_radians(-225), -1.25 * pi, 1e-15);
}

TEST(RobotFile, ARunOnTheShippedFileGivesTheBuiltInBits) {
  for (const char* shape : {"circle", "figure8"})
    for (const char* scheme : {"uncompensated", "A"}) {
      SCOPED_TRACE(std::string(scheme) + " on the " + shape);
      RunConfig built_in;
      set_parameter(built_in, "scheme", scheme);
      set_parameter(built_in, "task.shape", shape);
      RunConfig file = built_in;
      set_parameter(file, "robot", kShipped);
      validate(file);
      const RunResult a = run_closed_loop(built_in), b = run_closed_loop(file);
      EXPECT_EQ(a.metrics.position.sum_squared(), b.metrics.position.sum_squared());
      EXPECT_EQ(a.metrics.velocity.sum_squared(), b.metrics.velocity.sum_squared());
      EXPECT_EQ(a.metrics.cartesian.sum_squared(), b.metrics.cartesian.sum_squared());
      EXPECT_EQ(a.rhs_evaluations, b.rhs_evaluations);
      EXPECT_EQ(get_parameter(file, "robot"), kShipped);
    }
}

// The line of the first `needle` in the shipped file (1-based), where an edit below lands.
std::string line_of(const std::string& needle) {
  const std::string text = shipped_text();
  const std::size_t at = text.find(needle);
  if (at == std::string::npos) throw std::logic_error("no '" + needle + "' in the shipped file");
  return std::to_string(1 + std::count(text.begin(), text.begin() + long(at), '\n'));
}

TEST(RobotFile, RefusalsNameFileLineAndKey) {
  const auto at = [](const std::string& needle) { return "^arm\\.toml:" + line_of(needle) + ": "; };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {edited("mass_kg = 17.4", "mass_kg = -17.4"),
       at("mass_kg = 17.4") + R"(joint\[2\]\.mass_kg: must be >= 0$)"},
      {edited("[0.13, 0.524, 0.539, 0.0, 0.0, 0.0]", "[0.13, 0.524, 0.539, 0.9, 0.0, 0.0]"),
       at("[0.13, 0.524") + R"(joint\[2\]\.inertia_kgm2: is not positive semi-definite .*)"},
      {edited("[0.13, 0.524, 0.539, 0.0, 0.0, 0.0]", "[0.13, 0.524, 0.539]"),
       at("[0.13, 0.524") + R"(joint\[2\]\.inertia_kgm2: expected six numbers .*)"},
      {edited("inertia_kgm2 = [0.066, 0.086, 0.0125, 0.0, 0.0, 0.0]", ""),
       R"(^arm\.toml:\d+: joint\[3\]: needs a_m, d_m, mass_kg, com_m and inertia_kgm2$)"},
      {edited("mass_kg = 4.8", "mass = 4.8"),
       at("mass_kg = 4.8") + R"(unknown key 'joint\[3\]\.mass' .*)"},
      {edited("alpha_deg = 0\n", "alpha_deg = 0\nalpha_rad = 0\n"),
       R"(^arm\.toml:\d+: joint\[2\]: gives both alpha_rad and alpha_deg; give one$)"},
      {edited("alpha_deg = 0\n", ""),
       R"(^arm\.toml:\d+: joint\[2\]: needs alpha_rad or alpha_deg$)"},
      {edited("# limits_deg = [-45, 225]", "limits_deg = [225, -45]"),
       at("# limits_deg = [-45, 225]") +
           R"(joint\[2\]\.limits_deg: the lowest angle must be below the highest$)"},
      {edited("gear_ratio = 107.815", "gear_ratio = 0"),
       at("gear_ratio = 107.815") + R"(joint\[2\]\.gear_ratio: must not be 0$)"},
      {edited("coulomb_motor = [0.126, -0.071]", "coulomb_motor = [-0.126, 0.071]"),
       at("coulomb_motor = [0.126") +
           R"(joint\[2\]\.coulomb_motor: expected Tc\+ >= 0 and Tc- <= 0$)"},
      {edited("gravity_mps2 = [0.0, 0.0, -9.81]", "gravity_mps2 = [0.0, -9.81]"),
       at("gravity_mps2") + R"(gravity_mps2: expected three numbers .*)"},
      {edited("name = \"PUMA 560, links 1-3\"", "name = 3"),
       at("name = ") + R"(name: expected a string$)"},
      {edited("name = \"PUMA 560, links 1-3\"\n", ""), R"(^arm\.toml: needs name$)"},
      {"name = \"x\"\n", R"(^arm\.toml: needs \[\[joint\]\] tables, one per joint, or urdf$)"},
      {"name = \"x\"\njoint = 3\n", R"(^arm\.toml:2: joint: expected \[\[joint\]\] tables$)"},
      {"name = \"x\"\n[[joint]\n", R"(^arm\.toml:2: .*)"},
  };
  for (const auto& [text, pattern] : cases) {
    const std::string why = refusal(text);
    EXPECT_TRUE(std::regex_match(why, std::regex(pattern))) << why << "\n  expected " << pattern;
  }
}

// The simulation's three joints are a refusal, not a silent truncation; a file of 2 to 7 joints
// is read as an arm (rct model), one of 1 or 8 is refused by every reader.
TEST(RobotFile, RefusesAnotherJointCount) {
  const std::string text = shipped_text();
  const std::string joint = text.substr(text.rfind("[[joint]]"));
  const std::string two = text.substr(0, text.rfind("[[joint]]"));
  EXPECT_TRUE(std::regex_match(
      refusal(two), std::regex(R"(^arm\.toml:\d+: joint: 2 joints; rct simulates arms of three )"
                               R"(joints so far \(rct model reads arms of 2 to 7\)$)")))
      << refusal(two);
  EXPECT_EQ(parse_robot_description(two, "arm.toml").joints(), 2);
  const std::string one = text.substr(0, text.find("[[joint]]", text.find("[[joint]]") + 1));
  std::string eight = text;
  for (int i = 0; i < 5; ++i) eight += "\n" + joint;
  for (const std::string& t : {one, eight}) {
    try {
      parse_robot_description(t, "arm.toml");
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& e) {
      EXPECT_TRUE(std::regex_match(
          e.what(), std::regex(R"(^arm\.toml:\d+: joint: [18] joints; rct reads arms of 2 to 7$)")))
          << e.what();
    }
  }
}

TEST(RobotFile, RefusesAnArmWithAJointThatMovesNothing) {
  // Joint 3 moves a massless, inertia-free link and no rotor: D is singular.
  std::string text = edited("mass_kg = 4.8", "mass_kg = 0.0");
  text.replace(text.find("[0.066, 0.086, 0.0125, 0.0, 0.0, 0.0]"), 37,
               "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]");
  const std::size_t rotor = text.rfind("motor_inertia_kgm2 = 200e-6");
  text.replace(rotor, 27, "motor_inertia_kgm2 = 0.0");
  EXPECT_TRUE(std::regex_match(
      refusal(text),
      std::regex(R"(^arm\.toml: joint\[3\] moves almost no inertia at q = \(0, 0, 0\) rad: .*)")))
      << refusal(text);
}

// Singular only somewhere on the path: joint 1 moves nothing but link 2, a point mass, and that
// mass lies on joint 1's axis at t = 100/720 of the cycle. The file passes its own check (D is
// regular at the reader's two configurations); the run's assembly refuses it, naming joint and t.
TEST(RobotFile, AJointThatMovesNoInertiaOnThePathIsRefusedBeforeTheRun) {
  const double t = 4.0 * 100 / 720;
  const JointVec q = PathTask(puma560(), PathParams{}).joint(t).q;
  ChainFrames<kJoints> f;
  forward_kinematics(puma560(), q, f);
  const Vec3 com = f.rotation[2].transpose() * (Vec3(0, 0, 0.1) - f.origin[2]);
  std::ostringstream c;
  c.precision(17);
  c << "com_m = [" << com.x() << ", " << com.y() << ", " << com.z() << "]";
  std::string text = edited("inertia_kgm2 = [0.0, 0.35, 0.0, 0.0, 0.0, 0.0]",
                            "inertia_kgm2 = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]");
  text.replace(text.find("motor_inertia_kgm2 = 200e-6"), 27, "motor_inertia_kgm2 = 0.0");
  text.replace(text.find("com_m = [-0.3638, 0.006, 0.2275]"), 32, c.str());
  text.replace(text.find("[0.13, 0.524, 0.539, 0.0, 0.0, 0.0]"), 35,
               "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]");
  text.replace(text.find("mass_kg = 4.8"), 13, "mass_kg = 0.0");
  text.replace(text.find("[0.066, 0.086, 0.0125, 0.0, 0.0, 0.0]"), 37,
               "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]");
  test::ScratchDir dir("robot-file");
  const std::string path = (dir / "on-axis.toml").string();
  write_file_atomically(path, text);
  RunConfig cfg;
  set_parameter(cfg, "robot", path);
  validate(cfg);
  try {
    run_closed_loop(cfg);
    FAIL() << "ran";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "robot " + path + ": joint 1 moves almost no inertia at t = " + format_double(t) +
                  " s on the path (D(q) is singular there)");
  }
}

TEST(RobotFile, ARobotParameterThatNamesNoFileIsOneLine) {
  RunConfig c;
  try {
    set_parameter(c, "robot", "no/such/arm.toml");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "robot: cannot read robot file 'no/such/arm.toml' (a path, or the built-in "
                 "puma560-3)");
  }
  test::ScratchDir dir("robot-file");
  EXPECT_THROW(
      {
        try {
          set_parameter(c, "robot", dir.path().string());
        } catch (const ConfigError& e) {
          EXPECT_EQ(std::string(e.what()),
                    "robot: robot file '" + dir.path().string() + "' is a directory");
          throw;
        }
      },
      ConfigError);
}

// The generic formulation takes what the closed form cannot: gravity along x0 (a wall-mounted
// PUMA). Such a robot selects it; the closed form asked for after the robot is refused before the
// run, naming the setting that fixes it.
TEST(RobotFile, AnArmOutsideTheClosedFormRunsOnTheGenericDynamics) {
  test::ScratchDir dir("robot-file");
  const std::string path = (dir / "wall.toml").string();
  write_file_atomically(
      path, edited("gravity_mps2 = [0.0, 0.0, -9.81]", "gravity_mps2 = [-9.81, 0.0, 0.0]"));
  RunConfig c;
  set_parameter(c, "robot", path);
  EXPECT_EQ(c.dynamics, DynamicsForm::kRne);
  set_parameter(c, "model.dynamics", "closed_form");
  try {
    validate(c);
    FAIL() << "the closed form was accepted for gravity along x0";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("model.dynamics = rne"), std::string::npos) << e.what();
  }
  set_parameter(c, "model.dynamics", "rne");
  validate(c);
  const RunResult r = run_closed_loop(c);
  EXPECT_FALSE(r.diverged) << r.message;
  EXPECT_GT(r.metrics.position.sum_squared(), 0.0);
}

// An arm the closed form and the analytic IK do not describe (a shoulder offset a1, the last
// twist at -80 deg) runs on the generic dynamics and the numerical IK; asking for the analytic
// solution is refused before the run, naming the arm and why.
TEST(RobotFile, AnArmOfAnotherGeometryRunsOnTheNumericalInverseKinematics) {
  test::ScratchDir dir("robot-file");
  const std::string path = (dir / "skewed.toml").string();
  std::string text =
      edited("a_m = 0.0\nd_m = 0.0\nalpha_deg = 90", "a_m = 0.05\nd_m = 0.0\nalpha_deg = 90");
  text.replace(text.find("alpha_deg = -90"), 15, "alpha_deg = -80");
  write_file_atomically(path, text);
  RunConfig c;
  set_parameter(c, "robot", path);
  set_parameter(c, "model.dynamics", "rne");
  set_parameter(c, "task.ik_start_rad", "0.5,1.0,-2.5");
  set_parameter(c, "task.ik", "analytic");
  try {
    validate(c);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(std::regex_match(
        std::string(e.what()),
        std::regex(
            "^task\\.ik: the analytic solution needs the PUMA's geometry, and .*skewed\\.toml "
            "is not of it: .*")))
        << e.what();
  }
  set_parameter(c, "task.ik", "auto");
  validate(c);
  for (const char* scheme : {"uncompensated", "B"}) {
    set_parameter(c, "scheme", scheme);
    const RunResult r = run_closed_loop(c);
    EXPECT_FALSE(r.diverged) << scheme << ": " << r.message;
    EXPECT_GT(r.metrics.position.sum_squared(), 0.0);
  }
}

TEST(RobotFile, APathLeavingAJointsRangeIsRefusedAndOneInsideStartsInsideIt) {
  Chain3 arm = puma560();  // with Corke's qlim, which the shipped file has as comments
  const double deg = std::numbers::pi / 180, qlim[3][2] = {{-160, 160}, {-45, 225}, {-225, 45}};
  for (int i = 0; i < kJoints; ++i) {
    arm.links[i].q_min_rad = qlim[i][0] * deg;
    arm.links[i].q_max_rad = qlim[i][1] * deg;
  }
  PathParams figure8;
  figure8.shape = PathShape::kFigureEight;
  // The unlimited arm solves the figure eight with q3 in (140, 193) deg; Corke's elbow range is
  // -225..45 deg, so the limited arm's path starts a turn lower and stays inside.
  const PathTask inside(arm, figure8);
  for (int k = 0; k <= 400; ++k) {
    const JointVec q = inside.joint(figure8.period_s * k / 400).q;
    for (int i = 0; i < kJoints; ++i) {
      EXPECT_GE(q[i], arm.links[i].q_min_rad);
      EXPECT_LE(q[i], arm.links[i].q_max_rad);
    }
  }
  Chain3 narrow = arm;
  narrow.links[0].q_max_rad = 30 * std::numbers::pi / 180;  // the circle's q1 reaches 49.6 deg
  try {
    PathTask task(narrow, PathParams{});
    FAIL() << "accepted";
  } catch (const UnreachableTarget& e) {
    EXPECT_TRUE(std::regex_match(
        std::string(e.what()),
        std::regex(
            R"(^circle leaves joint 1's range \[-160, 30\] deg at t = .* s \(q1 = .* deg\)$)")))
        << e.what();
  }
}

}  // namespace
}  // namespace rct
