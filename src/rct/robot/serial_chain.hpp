// A serial chain of revolute joints described by standard Denavit–Hartenberg parameters (or general
// joint placements) and rigid-body inertial parameters, plus the drive (motor inertia, gear ratio,
// friction).
//
// The plant and the controller's nominal model are both instances of this struct; they differ
// only in their numbers (see control/model_error.hpp).
#pragma once

#include <array>
#include <limits>
#include <string>

#include "rct/types.hpp"

namespace rct {

/// One link and the drive of the joint that moves it. Standard DH (Craig's "distal" convention
/// used by Corke's Robotics Toolbox): frame i sits at the distal end of link i, and joint i
/// turns about z_{i-1}. A_i = Rz(theta_i) Tz(d) Tx(a) Rx(alpha), theta_i = q_i + theta_offset.
struct LinkParams {
  double a_m = 0.0;
  double alpha_rad = 0.0;
  double d_m = 0.0;
  double theta_offset_rad = 0.0;
  /// The joint's range; a task whose path leaves it is refused (unlimited by default).
  double q_min_rad = -std::numeric_limits<double>::infinity();
  double q_max_rad = std::numeric_limits<double>::infinity();

  double mass_kg = 0.0;
  Vec3 com_m = Vec3::Zero();         ///< centre of mass in frame i
  Mat3 inertia_kgm2 = Mat3::Zero();  ///< inertia tensor about the centre of mass, in frame i

  double motor_inertia_kgm2 = 0.0;  ///< Jm, motor side
  double gear_ratio = 1.0;          ///< G: motor speed = G * joint speed (sign kept)
  double viscous_motor = 0.0;       ///< B, motor side [N m s/rad]
  double coulomb_pos_motor = 0.0;   ///< Tc+, motor side [N m], acts for qdot > 0
  double coulomb_neg_motor = 0.0;   ///< Tc-, motor side [N m] (negative), acts for qdot < 0

  /// A general placement instead of the DH row (a URDF's joint origins and axes):
  /// A_i = Rz(q_i + theta_offset) P_i with P_i = (placement_rotation, placement_m); a_m,
  /// alpha_rad and d_m are then unused. A DH row is the placement Tz(d) Tx(a) Rx(alpha); it keeps
  /// its own evaluation, so that a DH chain's frames keep their bits.
  bool placed = false;
  Mat3 placement_rotation = Mat3::Identity();
  Vec3 placement_m = Vec3::Zero();
};

/// Inertia of a point mass m at offset r about the origin: m (|r|^2 1 - r r'). With it the
/// parallel-axis theorem moves an inertia tensor from a centre of mass to another point.
inline Mat3 point_mass_inertia(double m, const Vec3& r) {
  return Mat3(m * (r.squaredNorm() * Mat3::Identity() - r * r.transpose()));
}

template <int N>
struct SerialChain {
  std::array<LinkParams, N> links{};
  /// Gravitational acceleration in the base frame.
  Vec3 gravity_mps2{0.0, 0.0, -9.81};
  /// Frame 0 in the base frame: joint 1 turns about its z axis (a URDF's first joint sits away
  /// from the root link's origin). The identity for a DH table.
  Mat3 base_rotation = Mat3::Identity();
  Vec3 base_m = Vec3::Zero();
  /// The end point whose Cartesian path is the task, in the last link's frame.
  Vec3 end_point_m = Vec3::Zero();
  /// Adds Jm G^2 to the diagonal of D (the rotor inertia reflected through the gears).
  bool include_motor_inertia = true;
  /// Adds viscous and Coulomb friction f(qdot) to the dynamics.
  bool include_friction = true;
  /// Width of the smooth sign used for Coulomb friction: sign(qdot) ~ tanh(qdot / eps) [rad/s].
  double friction_smoothing_rad_s = 0.01;
};

/// Why `chain` is not a DH table on the base frame (a placed link, a moved base), or "" when it
/// is: the PUMA's closed-form dynamics and analytic inverse kinematics are written for one.
template <int N>
std::string dh_geometry_mismatch(const SerialChain<N>& chain) {
  if (chain.base_rotation != Mat3::Identity() || chain.base_m != Vec3::Zero())
    return "its base frame is moved";
  for (int i = 0; i < N; ++i)
    if (chain.links[std::size_t(i)].placed)
      return "joint " + std::to_string(i + 1) + " is placed by a general transform, not a DH row";
  return "";
}

}  // namespace rct
