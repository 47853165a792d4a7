#include "rct/robot_file/robot_file.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>

#include "rct/io/atomic_file.hpp"
#include "rct/robot/chain_dynamics.hpp"
#include "rct/robot/weak_joint.hpp"
#include "rct/robot_file/robot_format.hpp"
#include "rct/robot_file/urdf_file.hpp"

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
// after the base transform Rx(alpha_0) Tx(a_0) (frame 0 of the standard chain). Since Tx and Rx
// commute, the standard frame i is the modified frame i moved by Tx(a_i) Rx(alpha_i): each link's
// centre of mass and inertia are expressed in it.
void to_standard(std::vector<RobotJoint>& joints, ArmDescription& arm) {
  const LinkParams& first = joints.front().link;
  if (first.alpha_rad != 0.0)  // exactly the identity otherwise, so that no bit moves
    arm.base_rotation = Eigen::AngleAxisd(first.alpha_rad, Vec3::UnitX()).toRotationMatrix();
  arm.base_m = Vec3(first.a_m, 0.0, 0.0);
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

// The joint count against what rct reads and, where `joints` > 0, what a run simulates.
void check_count(int n, int joints, const std::function<void(const std::string&)>& refuse) {
  if (n < kMinJoints || n > kMaxJoints)
    refuse(std::to_string(n) + " joints; rct reads arms of " + std::to_string(kMinJoints) + " to " +
           std::to_string(kMaxJoints));
  if (joints > 0 && n != joints)
    refuse(std::to_string(n) +
           " joints; rct simulates arms of three joints so far (rct model reads arms of 2 to 7)");
}

// A file named inside a robot file, found from that file's folder.
std::string beside(const std::string& origin, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(origin).parent_path() / p).lexically_normal().string();
}

// The arm of a robot file that names a URDF.
ArmDescription read_urdf_arm(const RobotDescription& robot, const std::string& origin) {
  const std::string path = beside(origin, robot.urdf);
  std::error_code ec;
  const auto xml = std::filesystem::is_directory(path, ec) ? std::nullopt : read_text_file(path);
  if (!xml) robot.urdf_site.fail("cannot read the URDF '" + path + "'");
  return parse_urdf(*xml, path,
                    {robot.end_link, robot.end_point_m, robot.gravity_mps2, robot.drives});
}

// The file read and checked as a whole; `joints` > 0 also requires that many joints (the
// simulation's three), naming the [[joint]] table or the urdf key.
ArmDescription read_arm(const std::string& text, const std::string& origin, int joints) {
  const toml::table doc = parse_toml(text, origin);
  RobotDescription robot;
  const TomlSite top = document_site(origin);
  // Which description the file gives is settled before its tables are read.
  const auto refuse_key = [&](const char* key, const std::string& why) {
    if (const toml::node* n = doc.get(key)) top.at(*n, key).fail(why);
  };
  if (doc.contains("urdf")) {
    refuse_key("joint", "give [[joint]] tables or urdf, not both");
    refuse_key("convention", "is for [[joint]] tables; a URDF places its joints itself");
  } else {
    refuse_key("end_link", "goes with urdf; a [[joint]] table's end point is on its last link");
    refuse_key("drive", "goes with urdf; [[joint]] tables give their drives themselves");
  }
  robot_format().read(doc, robot, top);
  ArmDescription arm;
  if (!robot.urdf.empty()) {
    arm = read_urdf_arm(robot, origin);
    check_count(arm.joints(), joints, [&](const std::string& why) { robot.urdf_site.fail(why); });
  } else {
    const toml::node* table = doc.get("joint");
    if (!table) throw ConfigError(origin + ": needs [[joint]] tables, one per joint, or urdf");
    for (const RobotJoint& j : robot.joints) check_units(j);
    check_count(int(robot.joints.size()), joints,
                [&](const std::string& why) { top.at(*table, "joint").fail(why); });
    if (robot.convention == "modified") to_standard(robot.joints, arm);
    for (const RobotJoint& j : robot.joints) arm.links.push_back(j.link);
    arm.gravity_mps2 = robot.gravity_mps2;
    arm.end_point_m = robot.end_point_m;
  }
  check_inertia(arm, origin);
  return arm;
}

bool is_urdf(const std::string& robot) {
  std::string ext = std::filesystem::path(robot).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".urdf";
}

// A URDF given as the robot itself: its defaults (gravity -z, the end point at the last link's
// origin, no drives).
ArmDescription read_bare_urdf(const std::string& text, const std::string& origin, int joints) {
  ArmDescription arm = parse_urdf(text, origin);
  check_count(arm.joints(), joints,
              [&](const std::string& why) { throw ConfigError(origin + ": " + why); });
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
  if (is_urdf(robot)) return read_bare_urdf(read_robot_text(robot), robot, 0);
  return parse_robot_description(read_robot_text(robot), robot);
}

AnyChain robot_arm(const std::string& robot) {
  if (robot == kBuiltinRobot) return puma560();
  return any_chain(robot_description(robot));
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
           robot_joint_format().docs()},
          {robot_drive_format().table,
           "With urdf, one per joint at most, by the URDF joint's name: what URDF has no place "
           "for. The URDF's <dynamics damping friction> are joint-side viscous and Coulomb "
           "friction, reflected to the motor side through gear_ratio.",
           robot_drive_format().docs()}};
}

}  // namespace rct
