#include "rct/robot_file/robot_format.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <sstream>

namespace rct {

double degrees_to_radians(double deg) {
  const double quarters = deg / 90.0;
  if (quarters == std::round(quarters)) return quarters * (std::numbers::pi / 2);
  return deg * (std::numbers::pi / 180.0);
}

std::string semi_definite_mismatch(const Mat3& inertia) {
  const double scale = inertia.cwiseAbs().maxCoeff();
  const double lowest =
      Eigen::SelfAdjointEigenSolver<Mat3>(inertia, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  if (!(lowest < -1e-12 * scale)) return "";
  std::ostringstream s;
  s << "is not positive semi-definite (an eigenvalue is " << lowest << " kg m^2)";
  return s.str();
}

namespace {

using JointField = TomlField<RobotJoint>;

// Reads a number into a link field, refusing what `refuses` names (an empty string: accepted).
template <class Refuses>
JointField number_field(const char* key, double LinkParams::*field, std::string takes,
                        const char* meaning, bool required, Refuses refuses) {
  return {key, takes, meaning,
          [field, key = std::string(key), takes, refuses](RobotJoint& j, const toml::node& n,
                                                          const TomlSite& site) {
            const double v = number_value(n, site, takes);
            if (const std::string why = refuses(v); !why.empty()) site.fail(why);
            j.link.*field = v;
            j.given.push_back(key);
          },
          required};
}

std::string any_number(double) { return ""; }
std::string non_negative(double v) { return v >= 0 ? "" : "must be >= 0"; }

// An angle given in radians or in degrees (the two keys of one field).
std::vector<JointField> angle_fields(const std::string& stem, double LinkParams::*field,
                                     const std::string& meaning) {
  std::vector<JointField> out;
  for (const bool degrees : {false, true}) {
    const std::string key = stem + (degrees ? "_deg" : "_rad");
    out.push_back(
        {key, degrees ? "a number [deg]" : "a number [rad]",
         meaning + (degrees ? " [deg]" : " [rad]") + ", or " + stem + (degrees ? "_rad" : "_deg"),
         [field, degrees, key](RobotJoint& j, const toml::node& n, const TomlSite& site) {
           const double v = number_value(n, site, "a number");
           j.link.*field = degrees ? degrees_to_radians(v) : v;
           j.given.push_back(key);
         }});
  }
  return out;
}

std::vector<JointField> limit_fields() {
  std::vector<JointField> out;
  for (const bool degrees : {false, true}) {
    const std::string key = degrees ? "limits_deg" : "limits_rad";
    const std::string takes = degrees ? "[lowest, highest] [deg]" : "[lowest, highest] [rad]";
    out.push_back(
        {key, takes,
         std::string("the joint's range; a path leaving it is refused (none: unlimited), or ") +
             (degrees ? "limits_rad" : "limits_deg"),
         [degrees, key, takes](RobotJoint& j, const toml::node& n, const TomlSite& site) {
           const std::vector<double> v = numbers_value(n, site, 2, "two numbers " + takes);
           if (!(v[0] < v[1])) site.fail("the lowest angle must be below the highest");
           j.link.q_min_rad = degrees ? degrees_to_radians(v[0]) : v[0];
           j.link.q_max_rad = degrees ? degrees_to_radians(v[1]) : v[1];
           j.given.push_back(key);
         }});
  }
  return out;
}

Vec3 vec3_value(const toml::node& n, const TomlSite& site, const std::string& takes) {
  const std::vector<double> v = numbers_value(n, site, 3, takes);
  return {v[0], v[1], v[2]};
}

// Corke's Link.I order: [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]. Semi-definite, not definite: the PUMA's
// first link carries only the inertia about the one axis it turns about (docs/model.md).
Mat3 inertia_value(const toml::node& n, const TomlSite& site) {
  const std::vector<double> v =
      numbers_value(n, site, 6, "six numbers [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]");
  Mat3 i;
  i << v[0], v[3], v[5],  //
      v[3], v[1], v[4],   //
      v[5], v[4], v[2];
  if (const std::string why = semi_definite_mismatch(i); !why.empty()) site.fail(why);
  return i;
}

std::vector<JointField> joint_fields() {
  using L = LinkParams;
  std::vector<JointField> f;
  f.push_back(
      number_field("a_m", &L::a_m, "a number [m]",
                   "DH link length a: z_{i-1} to z_i along x_i (modified: a_{i-1}, along x_{i-1})",
                   true, any_number));
  f.push_back(number_field("d_m", &L::d_m, "a number [m]",
                           "DH link offset d along the joint's axis (z_{i-1}; modified: z_i)", true,
                           any_number));
  for (JointField& a :
       angle_fields("alpha", &L::alpha_rad,
                    "DH twist alpha about x_i (modified: alpha_{i-1} about x_{i-1}; required)"))
    f.push_back(std::move(a));
  for (JointField& a :
       angle_fields("theta_offset", &L::theta_offset_rad, "DH joint angle at q = 0 (default 0)"))
    f.push_back(std::move(a));
  for (JointField& a : limit_fields()) f.push_back(std::move(a));
  f.push_back(number_field("mass_kg", &L::mass_kg, "a number >= 0 [kg]", "the link's mass", true,
                           non_negative));
  f.push_back({"com_m", "three numbers [x, y, z] [m]",
               "the link's centre of mass in frame i (standard: at the link's distal end; "
               "modified: at joint i)",
               [](RobotJoint& j, const toml::node& n, const TomlSite& site) {
                 j.link.com_m = vec3_value(n, site, "three numbers [x, y, z] [m]");
               },
               true});
  f.push_back({"inertia_kgm2", "six numbers [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] [kg m^2]",
               "the link's inertia tensor about its centre of mass, in frame i, positive "
               "semi-definite",
               [](RobotJoint& j, const toml::node& n, const TomlSite& site) {
                 j.link.inertia_kgm2 = inertia_value(n, site);
               },
               true});
  f.push_back(number_field("motor_inertia_kgm2", &L::motor_inertia_kgm2, "a number >= 0 [kg m^2]",
                           "the rotor's inertia Jm, motor side (default 0)", false, non_negative));
  f.push_back(number_field("gear_ratio", &L::gear_ratio, "a non-zero number",
                           "G: motor speed = G joint speed, sign kept (default 1)", false,
                           [](double v) { return v != 0 ? "" : "must not be 0"; }));
  f.push_back(number_field("viscous_motor", &L::viscous_motor, "a number >= 0 [N m s/rad]",
                           "viscous friction B, motor side (default 0)", false, non_negative));
  f.push_back({"coulomb_motor", "[Tc+, Tc-] [N m], Tc+ >= 0 >= Tc-",
               "Coulomb friction for qd > 0 and qd < 0, motor side, as Corke's Link.Tc (default "
               "[0, 0])",
               [](RobotJoint& j, const toml::node& n, const TomlSite& site) {
                 const std::vector<double> v =
                     numbers_value(n, site, 2, "two numbers [Tc+, Tc-] [N m]");
                 if (!(v[0] >= 0 && v[1] <= 0)) site.fail("expected Tc+ >= 0 and Tc- <= 0");
                 j.link.coulomb_pos_motor = v[0];
                 j.link.coulomb_neg_motor = v[1];
                 j.given.push_back("coulomb_motor");
               }});
  return f;
}

// The [[joint]] table's drive keys, read into a [[drive]]'s joint: one declaration for both.
std::vector<TomlField<RobotDrive>> drive_fields() {
  std::vector<TomlField<RobotDrive>> f{
      {"joint", "a string", "the URDF joint this drive turns",
       [](RobotDrive& d, const toml::node& n, const TomlSite& site) {
         d.joint = string_value(n, site, "a string");
       },
       true}};
  for (const char* key : {"motor_inertia_kgm2", "gear_ratio", "viscous_motor", "coulomb_motor"}) {
    const JointField& j = *robot_joint_format().find(key);
    f.push_back({j.key, j.takes,
                 j.meaning + (j.key == "viscous_motor" || j.key == "coulomb_motor"
                                  ? "; only where the URDF's <dynamics> gives no friction"
                                  : ""),
                 [read = j.read](RobotDrive& d, const toml::node& n, const TomlSite& site) {
                   read(d.drive, n, site);
                 },
                 j.required});
  }
  return f;
}

using RobotField = TomlField<RobotDescription>;

std::vector<RobotField> robot_fields() {
  return {{"name", "a string", "what the arm is, for reports",
           [](RobotDescription& r, const toml::node& n, const TomlSite& site) {
             r.name = string_value(n, site, "a string");
           },
           true},
          {"source", "a string", "where the numbers come from (a citation)",
           [](RobotDescription& r, const toml::node& n, const TomlSite& site) {
             r.source = string_value(n, site, "a string");
           }},
          {"convention", "\"standard\" or \"modified\"",
           "how the DH rows and link frames are read: standard (Corke, frame i at link i's distal "
           "end, the default) or modified (Craig, frame i at joint i)",
           [](RobotDescription& r, const toml::node& n, const TomlSite& site) {
             r.convention =
                 choice_value(n, site, {"standard", "modified"}, "\"standard\" or \"modified\"");
           }},
          {"urdf", "a path",
           "a URDF file (relative to this file's folder) that describes the arm instead of "
           "[[joint]] tables: links, joint placements and axes, inertials, <dynamics> friction",
           [](RobotDescription& r, const toml::node& n, const TomlSite& site) {
             r.urdf = string_value(n, site, "a path");
             if (r.urdf.empty()) site.fail("expected a path");
             r.urdf_site = site;
           }},
          {"end_link", "a string",
           "with urdf: the link that carries the end point (default: the chain's last link)",
           [](RobotDescription& r, const toml::node& n, const TomlSite& site) {
             r.end_link = string_value(n, site, "a string");
           }},
          {"drive", "[[drive]] tables",
           "with urdf: per joint, what URDF has no place for (rotor inertia, gear ratio)",
           [](RobotDescription& r, const toml::node& n, const TomlSite& site) {
             if (!n.is_array_of_tables()) site.fail("expected [[drive]] tables");
             int i = 0;
             for (const toml::node& e : *n.as_array()) {
               RobotDrive d;
               d.site = site.at(e, "");
               d.site.key = "drive[" + std::to_string(++i) + "]";
               robot_drive_format().read(*e.as_table(), d, d.site);
               r.drives.push_back(std::move(d));
             }
           }},
          {"gravity_mps2", "three numbers [m/s^2]",
           "gravitational acceleration in the base frame (default [0, 0, -9.81])",
           [](RobotDescription& r, const toml::node& n, const TomlSite& site) {
             r.gravity_mps2 = vec3_value(n, site, "three numbers [x, y, z] [m/s^2]");
           }},
          {"end_point_m", "three numbers [m]",
           "the point whose path is the task, in the last link's frame, or end_link's (default "
           "[0, 0, 0])",
           [](RobotDescription& r, const toml::node& n, const TomlSite& site) {
             r.end_point_m = vec3_value(n, site, "three numbers [x, y, z] [m]");
           }},
          {"joint", "[[joint]] tables, base first",
           "one per joint: its DH row, link and drive (or urdf instead)",
           [](RobotDescription& r, const toml::node& n, const TomlSite& site) {
             if (!n.is_array_of_tables()) site.fail("expected [[joint]] tables");
             int i = 0;
             for (const toml::node& e : *n.as_array()) {
               RobotJoint j;
               j.site = site.at(e, "");
               j.site.key = "joint[" + std::to_string(++i) + "]";
               robot_joint_format().read(*e.as_table(), j, j.site);
               r.joints.push_back(std::move(j));
             }
           }}};
}

}  // namespace

const TomlFormat<RobotDescription>& robot_format() {
  static const TomlFormat<RobotDescription> format{"robot file", robot_fields()};
  return format;
}

const TomlFormat<RobotJoint>& robot_joint_format() {
  static const TomlFormat<RobotJoint> format{"[[joint]]", joint_fields()};
  return format;
}

const TomlFormat<RobotDrive>& robot_drive_format() {
  static const TomlFormat<RobotDrive> format{"[[drive]]", drive_fields()};
  return format;
}

}  // namespace rct
