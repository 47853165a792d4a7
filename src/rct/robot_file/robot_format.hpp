// Robot files (TOML): a serial arm of revolute joints as standard Denavit–Hartenberg rows, each
// with its link's inertial parameters and its joint's drive, or as a URDF with the drives URDF has
// no place for, declared once
// (params/toml_format.hpp) for the reader, its refusals and `rct formats robot`. What the keys
// mean together (the joint count, whether the arm has any inertia to move) is checked by
// robot_file.hpp.
#pragma once

#include <string>
#include <vector>

#include "rct/params/toml_format.hpp"
#include "rct/robot/serial_chain.hpp"

namespace rct {

/// One [[joint]] as read: its link and drive, where it sits, and which of the keys that come in
/// two units it gave (each angle is given once, in radians or in degrees).
struct RobotJoint {
  LinkParams link;
  TomlSite site;
  std::vector<std::string> given;  ///< the keys read, in file order
};

/// One [[drive]] of a robot file that names a URDF: what URDF has no place for (rotor inertia,
/// gear ratio) and, where the URDF's <dynamics> gives none, motor-side friction, for the joint
/// the URDF names `joint`. The drive keys are the [[joint]] table's own.
struct RobotDrive {
  std::string joint;
  RobotJoint drive;  ///< its link's drive fields and `given`
  TomlSite site;
};

/// A robot file as read, before its joints are counted and checked as a whole: either [[joint]]
/// DH rows or a URDF (urdf_file.hpp) and its [[drive]] tables.
struct RobotDescription {
  std::string name, source;
  /// "standard" (Corke's distal frames) or "modified" (Craig's proximal frames): how each
  /// [[joint]]'s DH row and inertial frame are read (robot_file.hpp turns a modified table into
  /// the standard one the simulation uses). Empty where the file does not say: standard.
  std::string convention;
  Vec3 gravity_mps2{0.0, 0.0, -9.81};
  Vec3 end_point_m = Vec3::Zero();  ///< in the last link's frame, or in end_link's for a URDF
  std::vector<RobotJoint> joints;
  std::string urdf;      ///< the URDF's path as written (relative to the robot file's folder)
  std::string end_link;  ///< the URDF's link that carries the end point (empty: its last)
  std::vector<RobotDrive> drives;
  TomlSite urdf_site;  ///< where `urdf` is, for refusals of the URDF as a whole
};

const TomlFormat<RobotDescription>& robot_format();
const TomlFormat<RobotJoint>& robot_joint_format();
const TomlFormat<RobotDrive>& robot_drive_format();

/// Degrees to radians, exact at multiples of 90 (90 gives the double nearest pi/2, as pi / 2
/// does), so that a DH table written in degrees gives the same bits as one written in radians.
double degrees_to_radians(double deg);

/// Why an inertia tensor is not a body's, "is not positive semi-definite (an eigenvalue is ...)"
/// (below -1e-12 of its largest entry), or "" when it is: semi-definite, not definite, since the
/// PUMA's link 1 holds the inertia about its axis alone.
std::string semi_definite_mismatch(const Mat3& inertia);

}  // namespace rct
