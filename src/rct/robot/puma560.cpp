#include "rct/robot/puma560.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace rct {

Chain3 puma560() {
  constexpr double pi = std::numbers::pi;
  Chain3 c;
  // Values from mdl_puma560.m (Robotics Toolbox for MATLAB, release 9/10), links 1–3.
  LinkParams& l1 = c.links[0];
  l1.a_m = 0.0;
  l1.alpha_rad = pi / 2;
  l1.d_m = 0.0;
  l1.mass_kg = 0.0;  // link 1's mass does not matter: it only rotates about its own axis
  l1.com_m = Vec3::Zero();
  l1.inertia_kgm2 = Vec3(0.0, 0.35, 0.0).asDiagonal();
  l1.motor_inertia_kgm2 = 200e-6;
  l1.gear_ratio = -62.6111;
  l1.viscous_motor = 1.48e-3;
  l1.coulomb_pos_motor = 0.395;
  l1.coulomb_neg_motor = -0.435;

  LinkParams& l2 = c.links[1];
  l2.a_m = 0.4318;
  l2.alpha_rad = 0.0;
  l2.d_m = 0.0;
  l2.mass_kg = 17.4;
  l2.com_m = Vec3(-0.3638, 0.006, 0.2275);
  l2.inertia_kgm2 = Vec3(0.13, 0.524, 0.539).asDiagonal();
  l2.motor_inertia_kgm2 = 200e-6;
  l2.gear_ratio = 107.815;
  l2.viscous_motor = 0.817e-3;
  l2.coulomb_pos_motor = 0.126;
  l2.coulomb_neg_motor = -0.071;

  LinkParams& l3 = c.links[2];
  l3.a_m = 0.0203;
  l3.alpha_rad = -pi / 2;
  l3.d_m = 0.15005;
  l3.mass_kg = 4.8;
  l3.com_m = Vec3(-0.0203, -0.0141, 0.070);
  l3.inertia_kgm2 = Vec3(0.066, 0.086, 0.0125).asDiagonal();
  l3.motor_inertia_kgm2 = 200e-6;
  l3.gear_ratio = -53.7063;
  l3.viscous_motor = 1.38e-3;
  l3.coulomb_pos_motor = 0.132;
  l3.coulomb_neg_motor = -0.105;

  c.end_point_m = Vec3(0.0, 0.0, 0.4318);  // d4 of mdl_puma560: the wrist centre
  c.gravity_mps2 = Vec3(0.0, 0.0, -9.81);
  return c;
}

IkBranch::Shoulder parse_shoulder(const std::string& s) {
  if (s == "right") return IkBranch::Shoulder::kRight;
  if (s == "left") return IkBranch::Shoulder::kLeft;
  throw std::invalid_argument("shoulder branch '" + s + "' is not one of: right, left");
}

IkBranch::Elbow parse_elbow(const std::string& s) {
  if (s == "up") return IkBranch::Elbow::kUp;
  if (s == "down") return IkBranch::Elbow::kDown;
  throw std::invalid_argument("elbow branch '" + s + "' is not one of: up, down");
}

const char* to_string(IkBranch::Shoulder s) {
  return s == IkBranch::Shoulder::kRight ? "right" : "left";
}
const char* to_string(IkBranch::Elbow e) { return e == IkBranch::Elbow::kUp ? "up" : "down"; }

namespace {
double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

std::string describe(const Vec3& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return s.str();
}
}  // namespace

std::string puma_geometry_mismatch(const AnyChain& chain) {
  if (const auto* c = std::get_if<Chain3>(&chain)) return puma_geometry_mismatch(*c);
  return "it has " + std::to_string(joint_count(chain)) + " joints, not the PUMA's three";
}

std::string puma_geometry_mismatch(const Chain3& chain) {
  const LinkParams& l1 = chain.links[0];
  const LinkParams& l2 = chain.links[1];
  const LinkParams& l3 = chain.links[2];
  constexpr double pi = std::numbers::pi;
  constexpr double tol = 1e-12;
  if (const std::string why = dh_geometry_mismatch(chain); !why.empty()) return why;
  if (std::abs(l1.alpha_rad - pi / 2) > tol || std::abs(l2.alpha_rad) > tol ||
      std::abs(l3.alpha_rad + pi / 2) > tol)
    return "the twists are not +90, 0, -90 deg";
  if (l1.a_m != 0.0 || l1.d_m != 0.0 || l2.d_m != 0.0) return "a1, d1 or d2 is not 0";
  if (l1.theta_offset_rad != 0.0 || l2.theta_offset_rad != 0.0 || l3.theta_offset_rad != 0.0)
    return "a joint has a theta offset";
  if (chain.end_point_m.head<2>().norm() != 0.0)
    return "the end point is off the last frame's z axis";
  return "";
}

// Derivation (standard DH, see kinematics.hpp). In frame 1 the wrist centre is
//   (X, Y, d3) with X = a2 c2 + a3 c23 - d4 s23,  Y = a2 s2 + a3 s23 + d4 c23,
// and in the base frame px = c1 X + s1 d3, py = s1 X - c1 d3, pz = Y.
// Hence X = +-sqrt(px^2 + py^2 - d3^2) (the shoulder branch), theta1 = atan2(py, px) -
// atan2(-d3, X), and (X, Y) is a planar two-link problem with lengths a2 and L = |(a3, d4)|.
JointVec puma_inverse_kinematics(const Chain3& chain, const Vec3& p, IkBranch branch,
                                 const JointVec* near) {
  if (const std::string why = puma_geometry_mismatch(chain); !why.empty())
    throw std::invalid_argument("puma_inverse_kinematics: the chain is not of PUMA geometry: " +
                                why);
  const LinkParams& l2 = chain.links[1];
  const LinkParams& l3 = chain.links[2];
  const double a2 = l2.a_m, a3 = l3.a_m, d3 = l3.d_m, d4 = chain.end_point_m.z();

  const double r2 = p.x() * p.x() + p.y() * p.y() - d3 * d3;
  if (r2 < 0.0)
    throw UnreachableTarget("target " + describe(p) +
                            " is unreachable: closer to the base axis than the shoulder offset");
  const double x_mag = std::sqrt(r2);
  const double x = branch.shoulder == IkBranch::Shoulder::kRight ? x_mag : -x_mag;
  const double y = p.z();
  const double q1 = std::atan2(p.y(), p.x()) - std::atan2(-d3, x);

  const double len = std::hypot(a3, d4);
  const double beta = std::atan2(d4, a3);
  const double cpsi = (x * x + y * y - a2 * a2 - len * len) / (2.0 * a2 * len);
  if (cpsi > 1.0 || cpsi < -1.0)
    throw UnreachableTarget("target " + describe(p) + " is unreachable: outside the arm's reach");

  // The two elbow solutions; keep the one whose elbow lies on the requested side of the
  // shoulder-wrist line (the side with the upward normal).
  const double psi_mag = std::acos(cpsi);
  const Eigen::Vector2d up_normal = x >= 0.0 ? Eigen::Vector2d(-y, x) : Eigen::Vector2d(y, -x);
  for (const double psi : {psi_mag, -psi_mag}) {
    const double q2 = std::atan2(y, x) - std::atan2(len * std::sin(psi), a2 + len * std::cos(psi));
    const Eigen::Vector2d elbow(a2 * std::cos(q2), a2 * std::sin(q2));
    const bool up = up_normal.dot(elbow) >= 0.0;
    if (up == (branch.elbow == IkBranch::Elbow::kUp)) {
      JointVec q = Vec3(q1, q2, psi - beta);
      const JointVec centre = near ? *near : JointVec::Zero(kJoints);
      for (int i = 0; i < kJoints; ++i) q[i] = centre[i] + wrap(q[i] - centre[i]);
      return q;
    }
  }
  throw UnreachableTarget("target " + describe(p) + " has no solution on the requested branch");
}

}  // namespace rct
