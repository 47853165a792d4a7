#include "rct/robot/arm_regressor.hpp"

#include <array>
#include <cmath>
#include <string>

#include "rct/robot/dynamics.hpp"

namespace rct {

namespace {

constexpr int kPerLink = 10;
constexpr int kRotor = kJoints * kPerLink, kViscous = kRotor + kJoints,
              kCoulombPos = kViscous + kJoints, kCoulombNeg = kCoulombPos + kJoints;

// The symmetric unit matrices of the six inertia entries: xx, xy, xz, yy, yz, zz.
Mat3 inertia_basis(int e) {
  static constexpr int row[6] = {0, 0, 0, 1, 1, 2}, col[6] = {0, 1, 2, 1, 2, 2};
  Mat3 b = Mat3::Zero();
  b(row[e], col[e]) = 1.0;
  b(col[e], row[e]) = 1.0;
  return b;
}

// The six unit inertias of each link (inertia_basis) in the base frame: they depend on q only, so
// the three passes of one evaluation share them.
using RotatedBasis = std::array<std::array<Mat3, 6>, kJoints>;

// Adds to y's link columns the joint torques that each unit inertial parameter produces at joint
// velocities qd and accelerations qdd, with `gravity` (zero or the arm's), times `scale`.
void add_link_columns(const ChainDynamics<kJoints>::State& s, const RotatedBasis& basis,
                      const JointVec& qd, const JointVec& qdd, const Vec3& gravity, double scale,
                      ArmRegressorMatrix& y) {
  Vec3 w = Vec3::Zero(), wd = Vec3::Zero(), acc = -gravity;  // of frame i + 1's origin
  for (int i = 0; i < kJoints; ++i) {
    const Vec3 wz = s.z[i] * qd[i];
    wd += w.cross(wz) + s.z[i] * qdd[i];
    w += wz;
    const Vec3 link = s.o[i + 1] - s.o[i];
    acc += wd.cross(link) + w.cross(w.cross(link));
    const Vec3& p = s.o[i + 1];
    for (int j = 0; j < kPerLink; ++j) {
      Vec3 f, n;     // the link's force and moment about p for the unit parameter j
      if (j == 0) {  // mass
        f = acc;
        n.setZero();
      } else if (j < 4) {  // first moment m c, component j - 1 of the link frame
        const Vec3 h = s.rot[i].col(j - 1);
        f = wd.cross(h) + w.cross(w.cross(h));
        n = h.cross(acc);
      } else {  // inertia about p
        const Mat3& io = basis[i][j - 4];
        f.setZero();
        n = io * wd + w.cross(io * w);
      }
      for (int k = 0; k <= i; ++k)
        y(k, i * kPerLink + j) += scale * s.z[k].dot(n + (p - s.o[k]).cross(f));
    }
  }
}

}  // namespace

ArmParameters arm_parameters(const Chain3& arm) {
  ArmParameters t = ArmParameters::Zero();
  for (int i = 0; i < kJoints; ++i) {
    const LinkParams& l = arm.links[i];
    const Vec3 h = l.mass_kg * l.com_m;
    const Mat3 io = l.inertia_kgm2 + point_mass_inertia(l.mass_kg, l.com_m);
    t.segment<kPerLink>(i * kPerLink) << l.mass_kg, h[0], h[1], h[2], io(0, 0), io(0, 1), io(0, 2),
        io(1, 1), io(1, 2), io(2, 2);
    const double g = std::abs(l.gear_ratio);
    if (arm.include_friction) {
      t[kViscous + i] = l.viscous_motor * g * g;
      t[kCoulombPos + i] = g * l.coulomb_pos_motor;
      t[kCoulombNeg + i] = g * l.coulomb_neg_motor;
    }
  }
  t.segment<kJoints>(kRotor) = rotor_inertia(arm);
  return t;
}

std::string arm_parameter_name(int j) {
  static const char* link[kPerLink] = {"m",   "mcx", "mcy", "mcz", "Ixx",
                                       "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
  static const char* joint[4] = {"rotor", "viscous", "coulomb+", "coulomb-"};
  if (j < kRotor) return link[j % kPerLink] + std::to_string(j / kPerLink + 1);
  return joint[(j - kRotor) / kJoints] + std::to_string((j - kRotor) % kJoints + 1);
}

void ArmRegressor::evaluate(const JointVec& q, const JointVec& qd, const JointVec& qd_r,
                            const JointVec& qdd_r, ArmRegressorMatrix& y) const {
  y.setZero();
  const ChainDynamics<kJoints>::State s = rne_.state(q);
  const Chain3& arm = rne_.chain();
  RotatedBasis basis;
  for (int i = 0; i < kJoints; ++i)
    for (int e = 0; e < 6; ++e) basis[i][e] = s.rot[i] * inertia_basis(e) * s.rot[i].transpose();
  const JointVec zero = JointVec::Zero(kJoints);
  add_link_columns(s, basis, zero, qdd_r, arm.gravity_mps2, 1.0, y);
  add_link_columns(s, basis, qd + qd_r, zero, Vec3::Zero(), 0.25, y);
  add_link_columns(s, basis, qd - qd_r, zero, Vec3::Zero(), -0.25, y);
  for (int i = 0; i < kJoints; ++i) {
    y(i, kRotor + i) = qdd_r[i];
    y(i, kViscous + i) = qd[i];
    const double sg = std::tanh(qd[i] / arm.friction_smoothing_rad_s);
    y(i, kCoulombPos + i) = sg >= 0.0 ? sg : 0.0;
    y(i, kCoulombNeg + i) = sg >= 0.0 ? 0.0 : -sg;
  }
}

}  // namespace rct
