// URDF robot descriptions: the shipped URDFs are the arms their TOML twins describe (the Panda's
// modified DH file, the paper's three links, whose runs they reproduce); an arm of general joint
// placements (tilted axes, a moved base, a fixed joint inside the chain) has the kinematics,
// potential and kinetic energy computed here straight from the URDF's own transforms; every
// refusal names the file, the element and why. KDL checks the dynamics independently
// (kdl_dynamics_test.cpp).
#include "rct/robot_file/urdf_file.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/robot/arm_terms.hpp"
#include "rct/robot_file/robot_file.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

const std::string kRobots = std::string(RCT_SOURCE_DIR) + "/robots/";

Eigen::VectorXd random_vector(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

std::string refusal(const std::string& xml, const UrdfOptions& options = {}) {
  try {
    parse_urdf(xml, "arm.urdf", options);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("no '" + from + "'");
  return s.replace(at, from.size(), to);
}

void expect_same_terms(const ArmDescription& a, const ArmDescription& b, double tol) {
  ASSERT_EQ(a.joints(), b.joints());
  std::mt19937 rng(5);
  for (int k = 0; k < 25; ++k) {
    const Eigen::VectorXd q = random_vector(rng, a.joints(), -2.5, 2.5),
                          qd = random_vector(rng, a.joints(), -1.5, 1.5);
    const ArmTerms s = arm_terms(a, q, qd, true, true), t = arm_terms(b, q, qd, true, true);
    EXPECT_LT(max_abs(s.D - t.D), tol);
    EXPECT_LT(max_abs(s.Cqd - t.Cqd), tol);
    EXPECT_LT(max_abs(s.G - t.G), tol);
    EXPECT_LT(max_abs(s.F - t.F), tol);
    EXPECT_LT((s.x - t.x).norm(), tol);
  }
}

TEST(Urdf, ThePandaUrdfIsThePandaFile) {
  const ArmDescription urdf = robot_description(kRobots + "panda.urdf");
  EXPECT_EQ(urdf.joints(), 7);
  ArmDescription dh = robot_description(kRobots + "panda.toml");
  // The URDF's end point is its flange link's origin; the TOML's sits 0.107 m along z7.
  EXPECT_EQ(dh.end_point_m, Vec3(0.0, 0.0, 0.107));
  expect_same_terms(urdf, dh, 1e-10);
  EXPECT_EQ(urdf.links[3].q_min_rad, -3.0718);
  EXPECT_EQ(urdf.links[3].q_max_rad, -0.0698);
}

// Franka's URDFs carry the hand: two prismatic fingers branch off it. Ended at the hand, the arm is
// the seven joints with the hand and fingers (at zero) on link 7; without an end link, the branch
// is refused with the remedy.
TEST(Urdf, AHandBeyondTheEndLinkIsHeldAtZero) {
  std::string xml = *read_text_file(kRobots + "panda.urdf");
  const std::string finger =
      "<joint name=\"panda_finger_joint%\" type=\"prismatic\"><parent link=\"panda_hand\"/>"
      "<child link=\"panda_leftfinger%\"/><origin xyz=\"0 0 0.0584\"/><axis xyz=\"0 1 0\"/>"
      "<limit lower=\"0\" upper=\"0.04\" effort=\"20\" velocity=\"0.2\"/></joint>"
      "<link name=\"panda_leftfinger%\"><inertial><mass value=\"0.015\"/><inertia ixx=\"2e-6\" "
      "iyy=\"2e-6\" izz=\"1e-6\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>";
  std::string hand =
      "<joint name=\"panda_hand_joint\" type=\"fixed\"><parent link=\"panda_link8\"/><child "
      "link=\"panda_hand\"/><origin rpy=\"0 0 -0.785398163397\"/></joint><link "
      "name=\"panda_hand\"><inertial><origin xyz=\"0 0 0.04\"/><mass value=\"0.73\"/><inertia "
      "ixx=\"0.001\" iyy=\"0.0025\" izz=\"0.0017\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
      "</link>";
  for (const char* side : {"1", "2"}) {
    std::string f = finger;
    for (std::size_t at; (at = f.find('%')) != std::string::npos;) f.replace(at, 1, side);
    hand += f;
  }
  xml.replace(xml.find("</robot>"), 8, hand + "</robot>");
  EXPECT_EQ(refusal(xml),
            "arm.urdf: link 'panda_hand': branches into 2 moving branches "
            "(panda_finger_joint1, panda_finger_joint2): rct reads serial chains; name the link to "
            "end at (end_link): the joints beyond it are held at zero");
  UrdfOptions at_hand;
  at_hand.end_link = "panda_hand";
  const ArmDescription arm = parse_urdf(xml, "panda-hand.urdf", at_hand);
  const ArmDescription bare = robot_description(kRobots + "panda.urdf");
  ASSERT_EQ(arm.joints(), 7);
  EXPECT_NEAR(arm.links[6].mass_kg, bare.links[6].mass_kg + 0.73 + 2 * 0.015, 1e-14);
  // The hand's frame is the flange's turned about z: the same end point.
  std::mt19937 rng(2);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = random_vector(rng, 7, -2.5, 2.5), zero = Eigen::VectorXd::Zero(7);
    EXPECT_LT(
        (arm_terms(arm, q, zero, true, true).x - arm_terms(bare, q, zero, true, true).x).norm(),
        1e-14);
  }
}

TEST(Urdf, ThePumaUrdfIsTheBuiltInArmAndRunsAsIt) {
  const std::string file = kRobots + "puma560-3-urdf.toml";
  expect_same_terms(robot_description(file), describe_arm(puma560()), 1e-12);
  RunConfig urdf;
  set_parameter(urdf, "robot", file);
  EXPECT_EQ(urdf.dynamics, DynamicsForm::kRne);  // the robot selects it
  set_parameter(urdf, "model.dynamics", "closed_form");
  try {
    validate(urdf);
    FAIL() << "the closed form was accepted for a URDF's placed joints";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("placed by a general transform"), std::string::npos)
        << e.what();
  }
  for (const char* scheme : {"uncompensated", "A"}) {
    SCOPED_TRACE(scheme);
    RunConfig built_in;
    set_parameter(built_in, "scheme", scheme);
    set_parameter(built_in, "model.dynamics", "rne");
    RunConfig c = built_in;
    set_parameter(c, "robot", file);
    // The URDF arm's path is solved numerically (its joints are placed), from near the analytic
    // branch the built-in takes (right shoulder, elbow up); from 0 it lands on elbow down.
    set_parameter(c, "task.ik_start_rad", "0.45,0.86,-2.94");
    validate(c);
    const RunResult a = run_closed_loop(built_in), b = run_closed_loop(c);
    ASSERT_FALSE(b.diverged) << b.message;
    // The same physics to rounding (the placements' products are not the DH rows' bits).
    for (const auto& [x, y] :
         {std::pair{a.metrics.position.sum_squared(), b.metrics.position.sum_squared()},
          std::pair{a.metrics.velocity.sum_squared(), b.metrics.velocity.sum_squared()},
          std::pair{a.metrics.cartesian.sum_squared(), b.metrics.cartesian.sum_squared()}})
      EXPECT_NEAR(y, x, 1e-8 * x);
  }
}

// --- an arm of general placements, against the URDF's own transforms ---

struct Frame {
  Mat3 r = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  Frame operator*(const Frame& o) const { return {r * o.r, r * o.p + p}; }
};

Frame origin(const Vec3& xyz, const Vec3& rpy) {
  // URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Mat3 r =
      (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
          .toRotationMatrix();
  return {r, xyz};
}

// One element of the chain below, in URDF order: a joint's origin and axis (fixed: no axis), then
// the child link's mass, centre of mass, inertial rotation and principal inertias.
struct Step {
  Vec3 xyz, rpy, axis;  // axis zero: a fixed joint
  double mass;
  Vec3 com, inertial_rpy, inertia;
};

const std::vector<Step>& tilted_steps() {
  static const std::vector<Step> steps{
      {{0.1, -0.05, 0.3},
       {0.2, -0.1, 0.4},
       {0, 0, 0},
       0.0,
       {0, 0, 0},
       {0, 0, 0},
       {0, 0, 0}},  // the base, moved
      {{0, 0, 0.1}, {0, 0, 0}, {0, 1, 0}, 2.0, {0.05, 0, 0.1}, {0.3, 0, 0}, {0.02, 0.03, 0.01}},
      {{0.3, 0, 0}, {0, 0.5, 0}, {1, 0, 0}, 1.5, {0.1, 0.02, 0}, {0, 0, 0.7}, {0.01, 0.02, 0.015}},
      {{0.2, 0.1, 0},
       {0.1, 0.2, 0.3},
       {0, 0, 0},
       0.8,
       {0, 0.05, 0},
       {0, 0, 0},
       {0.004, 0.002, 0.003}},
      {{0, 0.1, 0.05},
       {-0.4, 0, 0},
       {0, 0.6, 0.8},
       1.2,
       {0, 0, 0.1},
       {0.1, 0.2, 0},
       {0.01, 0.01, 0.005}},
      {{0.15, 0, 0}, {0, 0, 0.9}, {0, 0, -1}, 0.7, {0.03, 0, 0}, {0, 0, 0}, {0.003, 0.004, 0.002}},
      {{0.05, 0.02, 0.01},
       {0.3, 0.3, 0},
       {0, 0, 0},
       0.0,
       {0, 0, 0},
       {0, 0, 0},
       {0, 0, 0}},  // the tool frame
  };
  return steps;
}

std::string vec_text(const Vec3& v) {
  std::ostringstream s;
  s.precision(17);
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

std::string urdf_of(const std::vector<Step>& steps) {
  std::ostringstream s;
  s << "<robot name=\"tilted\">\n<link name=\"l0\"/>\n";
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& st = steps[i];
    const bool fixed = st.axis.isZero();
    s << "<joint name=\"j" << i + 1 << "\" type=\"" << (fixed ? "fixed" : "revolute") << "\">"
      << "<parent link=\"l" << i << "\"/><child link=\"l" << i + 1 << "\"/>"
      << "<origin xyz=\"" << vec_text(st.xyz) << "\" rpy=\"" << vec_text(st.rpy) << "\"/>";
    if (!fixed)
      s << "<axis xyz=\"" << vec_text(st.axis) << "\"/>"
        << "<limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/>";
    s << "</joint>\n<link name=\"l" << i + 1 << "\">";
    if (st.mass > 0)
      s << "<inertial><origin xyz=\"" << vec_text(st.com) << "\" rpy=\""
        << vec_text(st.inertial_rpy) << "\"/><mass value=\"" << st.mass << "\"/>"
        << "<inertia ixx=\"" << std::setprecision(17) << st.inertia.x() << "\" iyy=\""
        << st.inertia.y() << "\" izz=\"" << st.inertia.z()
        << "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
    s << "</link>\n";
  }
  s << "</robot>\n";
  return s.str();
}

std::string tilted_urdf() { return urdf_of(tilted_steps()); }

// Every link's frame for joint angles q, by the URDF's definition: origin, then a turn about the
// axis.
std::vector<Frame> urdf_frames(const Eigen::VectorXd& q) {
  std::vector<Frame> frames;
  Frame at;
  int k = 0;
  for (const Step& st : tilted_steps()) {
    at = at * origin(st.xyz, st.rpy);
    if (!st.axis.isZero())
      at = at *
           Frame{Eigen::AngleAxisd(q[k++], st.axis.normalized()).toRotationMatrix(), Vec3::Zero()};
    frames.push_back(at);
  }
  return frames;
}

// Potential and kinetic energy straight from those frames (velocities by central differences).
double potential(const Eigen::VectorXd& q, const Vec3& g) {
  const std::vector<Frame> f = urdf_frames(q);
  double v = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i)
    v -= tilted_steps()[i].mass * g.dot(f[i].p + f[i].r * tilted_steps()[i].com);
  return v;
}

double kinetic(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const double h = 1e-6;
  const std::vector<Frame> fp = urdf_frames(q + h * qd), fm = urdf_frames(q - h * qd),
                           f0 = urdf_frames(q);
  double t = 0.0;
  for (std::size_t i = 0; i < f0.size(); ++i) {
    const Step& st = tilted_steps()[i];
    if (st.mass == 0.0) continue;
    const Vec3 v = ((fp[i].p + fp[i].r * st.com) - (fm[i].p + fm[i].r * st.com)) / (2 * h);
    const Mat3 w = (fp[i].r - fm[i].r) / (2 * h) * f0[i].r.transpose();  // skew(omega)
    const Vec3 omega(w(2, 1), w(0, 2), w(1, 0));
    const Mat3 ri = f0[i].r * origin(Vec3::Zero(), st.inertial_rpy).r;
    const Mat3 inertia = ri * st.inertia.asDiagonal() * ri.transpose();
    t += 0.5 * st.mass * v.squaredNorm() + 0.5 * omega.dot(inertia * omega);
  }
  return t;
}

TEST(Urdf, GeneralPlacementsHaveTheUrdfsKinematicsAndEnergies) {
  UrdfOptions options;
  options.end_point_m = Vec3(0.02, -0.01, 0.03);
  options.gravity_mps2 = Vec3(0.5, -1.0, -9.7);
  const ArmDescription arm = parse_urdf(tilted_urdf(), "tilted.urdf", options);
  ASSERT_EQ(arm.joints(), 4);
  std::mt19937 rng(3);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = random_vector(rng, 4, -2.5, 2.5), qd = random_vector(rng, 4, -1, 1);
    const ArmTerms t = arm_terms(arm, q, qd, true, true);
    const Frame tool = urdf_frames(q).back();
    EXPECT_LT((t.x - (tool.p + tool.r * options.end_point_m)).norm(), 1e-14);
    Eigen::VectorXd g(4);
    for (int i = 0; i < 4; ++i) {
      const Eigen::VectorXd e = 1e-6 * Eigen::VectorXd::Unit(4, i);
      g[i] =
          (potential(q + e, options.gravity_mps2) - potential(q - e, options.gravity_mps2)) / 2e-6;
    }
    EXPECT_LT(max_abs(t.G - g), 1e-7);
    EXPECT_NEAR(0.5 * qd.dot(t.D * qd), kinetic(q, qd), 1e-8);
  }
}

// A fixed joint merges its link into the one before it: the same arm with l4's inertial moved by
// hand onto l3 (combined in the test: parallel axes, the sum's principal axes as the inertial's
// rpy) has the same dynamics.
TEST(Urdf, AFixedLinkIsMergedIntoItsParent) {
  std::vector<Step> steps = tilted_steps();
  Step &l3 = steps[2], &l4 = steps[3];
  const Frame to_l3 = origin(l4.xyz, l4.rpy);
  const Vec3 c3 = l3.com, c4 = to_l3.p + to_l3.r * l4.com;
  const Mat3 r3 = origin(Vec3::Zero(), l3.inertial_rpy).r,
             r4 = to_l3.r * origin(Vec3::Zero(), l4.inertial_rpy).r;
  const double m = l3.mass + l4.mass;
  const Vec3 c = (l3.mass * c3 + l4.mass * c4) / m;
  const Mat3 inertia = r3 * l3.inertia.asDiagonal() * r3.transpose() +
                       r4 * l4.inertia.asDiagonal() * r4.transpose() +
                       point_mass_inertia(l3.mass, c3 - c) + point_mass_inertia(l4.mass, c4 - c);
  const Eigen::SelfAdjointEigenSolver<Mat3> principal(inertia);
  Mat3 axes = principal.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) *= -1.0;
  const Vec3 ypr = axes.eulerAngles(2, 1, 0);
  l3 = {l3.xyz, l3.rpy, l3.axis, m, c, {ypr[2], ypr[1], ypr[0]}, principal.eigenvalues()};
  l4.mass = 0.0;
  const ArmDescription arm = parse_urdf(tilted_urdf(), "tilted.urdf"),
                       by_hand = parse_urdf(urdf_of(steps), "by-hand.urdf");
  EXPECT_NEAR(arm.links[1].mass_kg, 1.5 + 0.8, 1e-15);
  expect_same_terms(arm, by_hand, 1e-12);
  // The inertial may sit on a link fixed to the moving one (l3 without its own).
  std::vector<Step> bare = tilted_steps();
  bare[2].mass = 0.0;
  EXPECT_NEAR(parse_urdf(urdf_of(bare), "bare.urdf").links[1].mass_kg, 0.8, 1e-15);
}

// Beyond the end link the joints are held at zero and everything is merged into the last link:
// the reduced arm's D and G are the full arm's at those joints' zero.
TEST(Urdf, TheJointsBeyondTheEndLinkAreHeldAtZero) {
  UrdfOptions at_l3;
  at_l3.end_link = "l3";
  const ArmDescription full = parse_urdf(tilted_urdf(), "tilted.urdf"),
                       reduced = parse_urdf(tilted_urdf(), "tilted.urdf", at_l3);
  ASSERT_EQ(reduced.joints(), 2);
  EXPECT_NEAR(reduced.links[1].mass_kg, 1.5 + 0.8 + 1.2 + 0.7, 1e-14);
  std::mt19937 rng(9);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q2 = random_vector(rng, 2, -2.5, 2.5);
    Eigen::VectorXd q4 = Eigen::VectorXd::Zero(4);
    q4.head(2) = q2;
    const ArmTerms f = arm_terms(full, q4, Eigen::VectorXd::Zero(4), true, true),
                   r = arm_terms(reduced, q2, Eigen::VectorXd::Zero(2), true, true);
    EXPECT_LT(max_abs(f.D.topLeftCorner(2, 2) - r.D), 1e-12);
    EXPECT_LT(max_abs(f.G.head(2) - r.G), 1e-12);
  }
}

// A massive link fixed beside the chain (a UR-style base_link_inertia, a sensor on link 2) is
// merged into the link it hangs from, as if it were on the chain.
TEST(Urdf, AFixedSideBranchIsMergedIntoItsLink) {
  const std::string side =
      "<joint name=\"js\" type=\"fixed\"><parent link=\"l2\"/><child link=\"ls\"/>"
      "<origin xyz=\"0.1 0.2 0\" rpy=\"0 0 0\"/></joint><link name=\"ls\"><inertial><mass "
      "value=\"0.4\"/><inertia ixx=\"0.001\" iyy=\"0.001\" izz=\"0.001\" ixy=\"0\" ixz=\"0\" "
      "iyz=\"0\"/></inertial></link></robot>";
  std::string xml = tilted_urdf();
  xml.replace(xml.find("</robot>"), 9, side);
  const ArmDescription arm = parse_urdf(xml, "side.urdf");
  EXPECT_NEAR(arm.links[0].mass_kg, 2.0 + 0.4, 1e-15);
  EXPECT_EQ(arm.joints(), 4);
}

TEST(Urdf, ADrivesGearReflectsTheUrdfsFrictionAndAddsItsRotor) {
  std::string xml = tilted_urdf();
  const std::size_t j2 = xml.find("<joint name=\"j2\"");
  xml.insert(xml.find("</joint>", j2), "<dynamics damping=\"2\" friction=\"0.5\"/>");
  UrdfOptions options;
  RobotDrive d;
  d.joint = "j2";
  d.drive.link.gear_ratio = -10.0;
  d.drive.link.motor_inertia_kgm2 = 1e-3;
  options.drives.push_back(d);
  const ArmDescription arm = parse_urdf(xml, "geared.urdf", options);
  const LinkParams& l = arm.links[0];
  EXPECT_DOUBLE_EQ(l.viscous_motor * 100.0, 2.0);
  EXPECT_DOUBLE_EQ(l.coulomb_pos_motor * 10.0, 0.5);
  EXPECT_DOUBLE_EQ(l.coulomb_neg_motor * 10.0, -0.5);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(4), qd = Eigen::VectorXd::Constant(4, 0.2);
  const ArmTerms t = arm_terms(arm, q, qd, true, true);
  EXPECT_NEAR(t.F[0], 2.0 * 0.2 + 0.5 * std::tanh(0.2 / 0.01), 1e-14);  // joint side, as written
  const ArmTerms no_rotor = arm_terms(parse_urdf(xml, "geared.urdf"), q, qd, true, true);
  EXPECT_NEAR(t.D(0, 0) - no_rotor.D(0, 0), 1e-3 * 100.0, 1e-12);
  // Friction given twice is refused, naming the joint.
  options.drives[0].drive.given.push_back("viscous_motor");
  try {
    parse_urdf(xml, "geared.urdf", options);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'j2' has damping in the URDF's <dynamics>; give "
                                         "viscous friction in one place"),
              std::string::npos)
        << e.what();
  }
  // The URDF's damping with the drive's own Coulomb friction (which differs by direction) is one
  // of each.
  xml = replaced(xml, " friction=\"0.5\"", "");
  options.drives[0].drive.given = {"coulomb_motor"};
  options.drives[0].drive.link.coulomb_pos_motor = 0.1;
  options.drives[0].drive.link.coulomb_neg_motor = -0.2;
  const LinkParams both = parse_urdf(xml, "geared.urdf", options).links[0];
  EXPECT_DOUBLE_EQ(both.viscous_motor * 100.0, 2.0);
  EXPECT_EQ(both.coulomb_pos_motor, 0.1);
  EXPECT_EQ(both.coulomb_neg_motor, -0.2);
}

TEST(Urdf, RefusalsNameTheFileTheElementAndWhy) {
  const std::string ok = tilted_urdf();
  const std::string j3 = "<joint name=\"j3\" type=\"revolute\">";
  const std::string l2 = "<link name=\"l2\">";
  const std::string l2_inertial =
      ok.substr(ok.find(l2), ok.find("</link>", ok.find(l2)) - ok.find(l2));
  const std::string branch =
      "<joint name=\"jb\" type=\"continuous\"><parent link=\"l2\"/><child link=\"lb\"/>"
      "</joint><link name=\"lb\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" "
      "iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link></robot>";
  std::vector<Step> steps = tilted_steps();
  steps[1].inertia = Vec3(0.02, -0.03, 0.01);
  const std::string not_semi_definite = urdf_of(steps);
  const std::pair<std::string, std::string> cases[] = {
      {"<robot name=\"x\"><link name=\"a\"></robot>", "arm.urdf: not a URDF urdfdom reads"},
      {replaced(ok, "</robot>", branch),
       "arm.urdf: link 'l2': branches into 2 moving branches (j3, jb): rct reads serial chains; "
       "name the link to end at (end_link): the joints beyond it are held at zero"},
      {replaced(ok, j3, "<joint name=\"j3\" type=\"revolute\"><mimic joint=\"j2\"/>"),
       "arm.urdf: joint 'j3': mimics joint 'j2': rct reads independent joints"},
      {replaced(ok, "<mass value=\"2\"/>", "<mass value=\"2,5\"/>"),
       "arm.urdf: not a URDF urdfdom reads: "},
      {replaced(ok, j3, "<joint name=\"j3\" type=\"prismatic\">"),
       "arm.urdf: joint 'j3': is prismatic: rct reads revolute joints"},
      {replaced(ok, j3, "<joint name=\"j3\" type=\"floating\">"),
       "arm.urdf: joint 'j3': is floating: rct reads revolute joints"},
      {replaced(ok, j3, "<joint name=\"j3\" type=\"continuous\">"),
       "arm.urdf: joint 'j3': is continuous but its <limit> gives lower and upper: make it "
       "revolute, or drop them"},
      {replaced(ok, l2_inertial, l2),
       "arm.urdf: link 'l2': has no <inertial>, nor does any link fixed to it: the body joint "
       "'j2' moves needs one"},
      {replaced(ok, "<mass value=\"2\"/>", "<mass value=\"-2\"/>"),
       "arm.urdf: link 'l2': its <inertial> mass must be >= 0"},
      {not_semi_definite,
       "arm.urdf: link 'l2': its <inertia> is not positive semi-definite (an eigenvalue is "},
      {replaced(ok, "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>"),
       "arm.urdf: joint 'j2': its <axis> is zero"},
  };
  for (const auto& [xml, expected] : cases) {
    const std::string got = refusal(xml);
    EXPECT_EQ(got.rfind(expected, 0), 0u) << "expected: " << expected << "\n     got: " << got;
    EXPECT_EQ(got.find('\n'), std::string::npos) << got;
  }
  // A loop: a link with two parents (urdfdom takes it, keeping the last).
  const std::string loop =
      replaced(ok, "</robot>",
               "<joint name=\"jl\" type=\"fixed\"><parent link=\"l5\"/><child link=\"l2\"/></joint>"
               "</robot>");
  EXPECT_EQ(refusal(loop),
            "arm.urdf: link 'l2': is the child of two joints (j2, jl): a closed loop; rct reads "
            "serial chains");
  // A cycle apart from the root's tree (urdfdom takes it: every link of it has one parent), with
  // the end link in it or not: its bodies would be dropped.
  const std::string detached = replaced(
      ok, "</robot>",
      "<link name=\"ca\"/><link name=\"cb\"/><joint name=\"jab\" type=\"fixed\"><parent "
      "link=\"ca\"/><child link=\"cb\"/></joint><joint name=\"jba\" type=\"fixed\"><parent "
      "link=\"cb\"/><child link=\"ca\"/></joint></robot>");
  UrdfOptions in_cycle;
  in_cycle.end_link = "ca";
  for (const UrdfOptions& o : {UrdfOptions{}, in_cycle})
    EXPECT_EQ(refusal(detached, o),
              "arm.urdf: link 'ca': is not reached from the root link 'l0' (a closed loop): rct "
              "reads serial chains");
  // The walks recurse once per link: a tree of more than 1000 is refused before them.
  std::string tall = "<robot name=\"tall\"><link name=\"k0\"/>";
  for (int i = 1; i <= 1000; ++i)
    tall += "<joint name=\"f" + std::to_string(i) + "\" type=\"fixed\"><parent link=\"k" +
            std::to_string(i - 1) + "\"/><child link=\"k" + std::to_string(i) +
            "\"/></joint><link name=\"k" + std::to_string(i) + "\"/>";
  EXPECT_EQ(refusal(tall + "</robot>"), "arm.urdf: 1001 links; rct reads URDFs of up to 1000");
  UrdfOptions elsewhere;
  elsewhere.end_link = "nowhere";
  EXPECT_EQ(refusal(ok, elsewhere), "arm.urdf: link 'nowhere': is not a link of the URDF");
  // With an end link, a moving branch before it is a tree; one beyond it is held at zero.
  UrdfOptions at_l7;
  at_l7.end_link = "l7";
  EXPECT_EQ(refusal(replaced(ok, "</robot>", branch), at_l7),
            "arm.urdf: joint 'jb': moves a branch off the chain from the root to link 'l7': rct "
            "reads serial chains, not trees");
  UrdfOptions at_l2;
  at_l2.end_link = "l2";
  EXPECT_EQ(refusal(replaced(ok, "</robot>", branch), at_l2), "(accepted)");
  UrdfOptions stranger;
  stranger.drives.push_back({});
  stranger.drives[0].joint = "j9";
  stranger.drives[0].site = {"arm.toml", "arm.toml:12", "drive[1]"};
  EXPECT_EQ(refusal(ok, stranger),
            "arm.toml:12: drive[1]: joint 'j9' is not a joint of the URDF's chain (j2, j3, j5, "
            "j6)");
}

TEST(Urdf, ARobotFileNamesItsUrdfBesideIt) {
  test::ScratchDir dir("urdf");
  write_file_atomically((dir / "tilted.urdf").string(), tilted_urdf());
  const auto robot = [&](const std::string& body) {
    const std::string path = (dir / "arm.toml").string();
    write_file_atomically(path, "name = \"tilted\"\n" + body);
    try {
      return std::to_string(robot_description(path).joints());
    } catch (const ConfigError& e) {
      return std::string(e.what()).substr(dir.path().string().size() + 1);
    }
  };
  EXPECT_EQ(robot("urdf = \"tilted.urdf\"\nend_link = \"l7\"\n"), "4");
  EXPECT_EQ(robot("urdf = \"missing.urdf\"\n"),
            "arm.toml:2: urdf: cannot read the URDF '" + (dir / "missing.urdf").string() + "'");
  EXPECT_EQ(robot("urdf = \"tilted.urdf\"\n[[joint]]\na_m = 0\n"),
            "arm.toml:3: joint: give [[joint]] tables or urdf, not both");
  EXPECT_EQ(robot("urdf = \"tilted.urdf\"\nconvention = \"modified\"\n"),
            "arm.toml:3: convention: is for [[joint]] tables; a URDF places its joints itself");
  EXPECT_EQ(robot("end_link = \"l7\"\n[[joint]]\na_m = 0\n"),
            "arm.toml:2: end_link: goes with urdf; a [[joint]] table's end point is on its last "
            "link");
  EXPECT_EQ(robot("urdf = \"tilted.urdf\"\n[[drive]]\njoint = \"j2\"\ngear_ratio = 0\n"),
            "arm.toml:5: drive[1].gear_ratio: must not be 0");
  // A run takes the four-joint URDF, and one number per joint of it.
  RunConfig c;
  write_file_atomically((dir / "arm.toml").string(), "name = \"t\"\nurdf = \"tilted.urdf\"\n");
  set_parameter(c, "robot", (dir / "arm.toml").string());
  EXPECT_EQ(c.joints(), 4);
  EXPECT_EQ(c.gains.kd, JointVec::Constant(4, 50.0));
}

}  // namespace
}  // namespace rct
