#include "rct/robot_file/robot_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "rct/io/atomic_file.hpp"
#include "rct/robot/chain_dynamics.hpp"
#include "rct/robot/weak_joint.hpp"
#include "rct/robot_file/robot_format.hpp"

namespace rct {

namespace {

int count_given(const RobotJoint& j, std::initializer_list<const char*> keys) {
  int n = 0;
  for (const char* k : keys) n += int(std::count(j.given.begin(), j.given.end(), k));
  return n;
}

// Each angle and the limits in one unit only; the twist is required.
void check_units(const RobotJoint& j) {
  if (count_given(j, {"alpha_rad", "alpha_deg"}) == 0) j.site.fail("needs alpha_rad or alpha_deg");
  for (const auto& [rad, deg] :
       {std::pair{"alpha_rad", "alpha_deg"}, std::pair{"theta_offset_rad", "theta_offset_deg"},
        std::pair{"limits_rad", "limits_deg"}})
    if (count_given(j, {rad, deg}) > 1)
      j.site.fail(std::string("gives both ") + rad + " and " + deg + "; give one");
}

// Craig's modified DH: row i holds a_{i-1} and alpha_{i-1} (from z_{i-1} to z_i, along and about
// x_{i-1}), d_i and theta_i, and link i's frame sits at joint i. The chain's transform
//   Rx(alpha_0) Tx(a_0) Rz(theta_1) Tz(d_1) Rx(alpha_1) Tx(a_1) Rz(theta_2) ... Rz(theta_N) Tz(d_N)
// regrouped is the standard chain whose row i takes (a, alpha) from row i + 1 (the last (0, 0)),
// after a base transform Rx(alpha_0) Tx(a_0), which must be the identity here (the simulation has
// no base transform). Since Tx and Rx commute, the standard frame i is the modified frame i moved
// by Tx(a_i) Rx(alpha_i): each link's centre of mass and inertia are expressed in it.
void to_standard(std::vector<RobotJoint>& joints) {
  const LinkParams& first = joints.front().link;
  if (first.a_m != 0.0 || first.alpha_rad != 0.0)
    joints.front().site.fail(
        "modified DH: a_m and alpha of the first joint place the base frame away from joint 1, "
        "which this version does not take; put the base frame on joint 1's axis (a = alpha = 0)");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    LinkParams& l = joints[i].link;
    const bool last = i + 1 == joints.size();
    l.a_m = last ? 0.0 : joints[i + 1].link.a_m;
    l.alpha_rad = last ? 0.0 : joints[i + 1].link.alpha_rad;
    const double c = std::cos(l.alpha_rad), s = std::sin(l.alpha_rad);
    Mat3 r;  // Rx(alpha): the standard frame's axes in the modified frame
    r << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
    l.com_m = r.transpose() * (l.com_m - Vec3(l.a_m, 0.0, 0.0));
    l.inertia_kgm2 = r.transpose() * l.inertia_kgm2 * r;
  }
}

// D(q) at two configurations: a joint that moves no inertia anywhere (the links beyond it massless
// and no rotor) makes it singular, and forward dynamics undefined. Where it is singular only at
// some configurations, the run's assembly finds it on the path (config/assembly.cpp).
void check_inertia(const ArmDescription& arm, const std::string& origin) {
  with_chain(arm, [&](const auto& chain) {
    constexpr int N = chain_joints<std::decay_t<decltype(chain)>>::value;
    const ChainDynamics<N> dynamics(chain);
    const double pattern[] = {0.7, -1.1, 1.9, 0.4, -0.8, 1.3, -0.5};
    const VecN<N> bent = Eigen::Map<const VecN<N>>(pattern);
    for (const VecN<N>& q : {VecN<N>(VecN<N>::Zero()), bent}) {
      if (const int j = weak_joint(dynamics.mass_matrix(dynamics.state(q))); j >= 0) {
        std::ostringstream s;
        s << origin << ": joint[" << j + 1 << "] moves almost no inertia at q = (";
        for (int i = 0; i < N; ++i) s << (i ? ", " : "") << q[i];
        s << ") rad: D(q) is singular (a massless link and no rotor?)";
        throw ConfigError(s.str());
      }
    }
    return 0;
  });
}

// The file read and checked as a whole; `joints` > 0 also requires that many joints (the
// simulation's three), naming the [[joint]] table.
ArmDescription read_arm(const std::string& text, const std::string& origin, int joints) {
  const toml::table doc = parse_toml(text, origin);
  RobotDescription robot;
  robot_format().read(doc, robot, document_site(origin));
  for (const RobotJoint& j : robot.joints) check_units(j);
  const int n = int(robot.joints.size());
  const auto refuse = [&](const std::string& why) {
    document_site(origin)
        .at(*doc.get("joint"), "joint")
        .fail(std::to_string(n) + " joints; " + why);
  };
  if (n < kMinJoints || n > kMaxJoints)
    refuse("rct reads arms of " + std::to_string(kMinJoints) + " to " + std::to_string(kMaxJoints));
  if (joints > 0 && n != joints)
    refuse("rct simulates arms of three joints so far (rct model reads arms of 2 to 7)");
  if (robot.convention == "modified") to_standard(robot.joints);
  ArmDescription arm;
  for (const RobotJoint& j : robot.joints) arm.links.push_back(j.link);
  arm.gravity_mps2 = robot.gravity_mps2;
  arm.end_point_m = robot.end_point_m;
  check_inertia(arm, origin);
  return arm;
}

std::string read_robot_text(const std::string& robot) {
  std::error_code ec;
  if (std::filesystem::is_directory(robot, ec))
    throw ConfigError("robot file '" + robot + "' is a directory");
  const auto text = read_text_file(robot);
  if (!text)
    throw ConfigError("cannot read robot file '" + robot + "' (a path, or the built-in " +
                      kBuiltinRobot + ")");
  return *text;
}

}  // namespace

ArmDescription parse_robot_description(const std::string& text, const std::string& origin) {
  return read_arm(text, origin, 0);
}

Chain3 parse_robot(const std::string& text, const std::string& origin) {
  return to_chain<kJoints>(read_arm(text, origin, kJoints));
}

ArmDescription robot_description(const std::string& robot) {
  if (robot == kBuiltinRobot) return describe_arm(puma560());
  return parse_robot_description(read_robot_text(robot), robot);
}

Chain3 robot_arm(const std::string& robot) {
  if (robot == kBuiltinRobot) return puma560();
  return parse_robot(read_robot_text(robot), robot);
}

std::vector<TomlFormatDoc> robot_file_docs() {
  return {{robot_format().table,
           "A serial arm of revolute joints (docs/model.md, Robot files): `robot = \"FILE\"`.",
           robot_format().docs()},
          {robot_joint_format().table,
           "One per joint, from the base: the joint's DH row, the link it moves and its drive. "
           "Standard DH (Corke): joint i turns about z_{i-1}, A_i = Rz(theta) Tz(d) Tx(a) "
           "Rx(alpha). Modified DH (Craig): joint i turns about z_i, A_i = Rx(alpha_{i-1}) "
           "Tx(a_{i-1}) Rz(theta) Tz(d), the first joint's a and alpha 0.",
           robot_joint_format().docs()}};
}

}  // namespace rct
