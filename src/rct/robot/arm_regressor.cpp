#include "rct/robot/arm_regressor.hpp"

#include <array>
#include <cmath>
#include <string>

#include "rct/robot/dynamics.hpp"

namespace rct {

namespace {

constexpr int kPerLink = 10;

// Where the joint parameters start: rotors, then viscous, Coulomb + and Coulomb - (N each).
template <int N>
struct Columns {
  static constexpr int kRotor = N * kPerLink, kViscous = kRotor + N, kCoulombPos = kViscous + N,
                       kCoulombNeg = kCoulombPos + N;
};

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
template <int N>
using RotatedBasis = std::array<std::array<Mat3, 6>, N>;

// Adds to y's link columns the joint torques that each unit inertial parameter produces at joint
// velocities qd and accelerations qdd, with `gravity` (zero or the arm's), times `scale`.
template <int N>
void add_link_columns(const typename ChainDynamics<N>::State& s, const RotatedBasis<N>& basis,
                      const JointVec& qd, const JointVec& qdd, const Vec3& gravity, double scale,
                      ArmRegressorMatrixN<N>& y) {
  Vec3 w = Vec3::Zero(), wd = Vec3::Zero(), acc = -gravity;  // of frame i + 1's origin
  for (int i = 0; i < N; ++i) {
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
        const Mat3& io = basis[std::size_t(i)][std::size_t(j - 4)];
        f.setZero();
        n = io * wd + w.cross(io * w);
      }
      for (int k = 0; k <= i; ++k)
        y(k, i * kPerLink + j) += scale * s.z[k].dot(n + (p - s.o[k]).cross(f));
    }
  }
}

}  // namespace

template <int N>
ArmParametersN<N> arm_parameters(const SerialChain<N>& arm) {
  using C = Columns<N>;
  ArmParametersN<N> t = ArmParametersN<N>::Zero();
  for (int i = 0; i < N; ++i) {
    const LinkParams& l = arm.links[std::size_t(i)];
    const Vec3 h = l.mass_kg * l.com_m;
    const Mat3 io = l.inertia_kgm2 + point_mass_inertia(l.mass_kg, l.com_m);
    t.template segment<kPerLink>(i * kPerLink) << l.mass_kg, h[0], h[1], h[2], io(0, 0), io(0, 1),
        io(0, 2), io(1, 1), io(1, 2), io(2, 2);
    const double g = std::abs(l.gear_ratio);
    if (arm.include_friction) {
      t[C::kViscous + i] = l.viscous_motor * g * g;
      t[C::kCoulombPos + i] = g * l.coulomb_pos_motor;
      t[C::kCoulombNeg + i] = g * l.coulomb_neg_motor;
    }
  }
  t.template segment<N>(C::kRotor) = rotor_inertia(arm);
  return t;
}

std::string arm_parameter_name(int j, int joints) {
  static const char* link[kPerLink] = {"m",   "mcx", "mcy", "mcz", "Ixx",
                                       "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
  static const char* joint[4] = {"rotor", "viscous", "coulomb+", "coulomb-"};
  const int rotor = joints * kPerLink;
  if (j < rotor) return link[j % kPerLink] + std::to_string(j / kPerLink + 1);
  return joint[(j - rotor) / joints] + std::to_string((j - rotor) % joints + 1);
}

template <int N>
void ArmRegressorN<N>::evaluate(const JointVec& q, const JointVec& qd, const JointVec& qd_r,
                                const JointVec& qdd_r, ArmRegressorMatrixN<N>& y) const {
  using C = Columns<N>;
  y.setZero();
  const typename ChainDynamics<N>::State s = rne_.state(q);
  const SerialChain<N>& arm = rne_.chain();
  RotatedBasis<N> basis;
  for (int i = 0; i < N; ++i)
    for (int e = 0; e < 6; ++e)
      basis[std::size_t(i)][std::size_t(e)] = s.rot[i] * inertia_basis(e) * s.rot[i].transpose();
  const JointVec zero = JointVec::Zero(N);
  add_link_columns<N>(s, basis, zero, qdd_r, arm.gravity_mps2, 1.0, y);
  add_link_columns<N>(s, basis, qd + qd_r, zero, Vec3::Zero(), 0.25, y);
  add_link_columns<N>(s, basis, qd - qd_r, zero, Vec3::Zero(), -0.25, y);
  for (int i = 0; i < N; ++i) {
    y(i, C::kRotor + i) = qdd_r[i];
    y(i, C::kViscous + i) = qd[i];
    const double sg = std::tanh(qd[i] / arm.friction_smoothing_rad_s);
    y(i, C::kCoulombPos + i) = sg >= 0.0 ? sg : 0.0;
    y(i, C::kCoulombNeg + i) = sg >= 0.0 ? 0.0 : -sg;
  }
}

#define RCT_ARM_REGRESSOR_FOR(N)                                        \
  template ArmParametersN<N> arm_parameters(const SerialChain<N>& arm); \
  template class ArmRegressorN<N>;
RCT_ARM_REGRESSOR_FOR(2)
RCT_ARM_REGRESSOR_FOR(3)
RCT_ARM_REGRESSOR_FOR(4)
RCT_ARM_REGRESSOR_FOR(5)
RCT_ARM_REGRESSOR_FOR(6)
RCT_ARM_REGRESSOR_FOR(7)
#undef RCT_ARM_REGRESSOR_FOR

}  // namespace rct
