#include "rct/robot_file/robot_file.hpp"

#include <algorithm>
#include <sstream>

#include "rct/io/atomic_file.hpp"
#include "rct/robot/chain_dynamics.hpp"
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

// D(q) at a few configurations: a joint that moves no inertia (the links beyond it massless and
// no rotor) makes it singular, and forward dynamics undefined.
void check_inertia(const Chain3& chain, const std::string& origin) {
  const ChainDynamics<kJoints> dynamics(chain);
  for (const JointVec& q : {JointVec(JointVec::Zero()), JointVec(0.7, -1.1, 1.9)}) {
    const Eigen::LLT<JointMat> llt(dynamics.mass_matrix(dynamics.state(q)));
    if (llt.info() != Eigen::Success ||
        llt.matrixL().toDenseMatrix().diagonal().minCoeff() <= 1e-9) {
      std::ostringstream s;
      s << origin << ": the joint-space inertia D(q) is singular at q = (" << q[0] << ", " << q[1]
        << ", " << q[2] << ") rad: some joint moves no mass and no rotor inertia";
      throw ConfigError(s.str());
    }
  }
}

}  // namespace

Chain3 parse_robot(const std::string& text, const std::string& origin) {
  const toml::table doc = parse_toml(text, origin);
  RobotDescription robot;
  robot_format().read(doc, robot, document_site(origin));
  for (const RobotJoint& j : robot.joints) check_units(j);
  if (robot.joints.size() != std::size_t(kJoints))
    document_site(origin)
        .at(*doc.get("joint"), "joint")
        .fail(std::to_string(robot.joints.size()) +
              " joints; rct simulates arms of three joints so far");
  Chain3 chain;
  for (int i = 0; i < kJoints; ++i) chain.links[i] = robot.joints[i].link;
  chain.gravity_mps2 = robot.gravity_mps2;
  chain.end_point_m = robot.end_point_m;
  check_inertia(chain, origin);
  return chain;
}

Chain3 robot_arm(const std::string& robot) {
  if (robot == kBuiltinRobot) return puma560();
  const auto text = read_text_file(robot);
  if (!text)
    throw ConfigError("cannot read robot file '" + robot + "' (a path, or the built-in " +
                      kBuiltinRobot + ")");
  return parse_robot(*text, robot);
}

std::vector<TomlFormatDoc> robot_file_docs() {
  return {{robot_format().table,
           "A serial arm of revolute joints (docs/model.md, Robot files): `robot = \"FILE\"`.",
           robot_format().docs()},
          {robot_joint_format().table,
           "One per joint, from the base: the joint's standard DH row (Corke's convention: joint i "
           "turns about z_{i-1}, A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)), the link it moves and its "
           "drive.",
           robot_joint_format().docs()}};
}

}  // namespace rct
