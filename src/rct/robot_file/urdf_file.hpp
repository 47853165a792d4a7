// URDF robot descriptions, read by Debian's urdfdom: a serial chain of revolute (or unlimited
// continuous) joints from the root link to the end link, each placed by its origin (xyz, rpy) and
// axis, fixed joints and branches that do not move merged into the link before them (beyond the
// end link, everything, its joints held at zero), inertials and <dynamics damping friction> read.
// The chain is re-expressed so that every joint turns about a z axis (SerialChain's placed links);
// its dynamics are the URDF's (tests/robot_file/kdl_dynamics_test.cpp checks them against KDL
// reading the same file with kdl_parser).
#pragma once

#include <string>
#include <vector>

#include "rct/robot/arm_description.hpp"
#include "rct/robot_file/robot_format.hpp"

namespace rct {

/// What the robot file that names a URDF adds to it (all optional: a `.urdf` given as `robot`
/// directly has none).
struct UrdfOptions {
  std::string end_link;  ///< the link carrying the end point; empty: the chain's last link
  Vec3 end_point_m = Vec3::Zero();  ///< in end_link's frame
  Vec3 gravity_mps2{0.0, 0.0, -9.81};
  std::vector<RobotDrive> drives;  ///< by URDF joint name
};

/// The arm the URDF text (read from `origin`) describes, of any joint count (robot_file.hpp
/// counts them). Refused as a ConfigError "origin: <element 'name'>: why": what urdfdom cannot read
/// or logs an error on, a closed loop, a moving branch off the chain (or, without an end link,
/// two), a prismatic, floating, planar or mimic joint on the chain, a continuous joint with limits,
/// a moving body (a link and those fixed to it) without <inertial>, a negative mass or an inertia
/// that is not positive semi-definite, an unknown end link, or a drive for a joint the chain does
/// not have.
ArmDescription parse_urdf(const std::string& xml, const std::string& origin,
                          const UrdfOptions& options = {});

}  // namespace rct
