// Rigid-body dynamics of a SerialChain by recursive Newton–Euler (RNE):
//
//   D(q) qdd + C(q, qd) qd + G(q) + f(qd) = tau,     h(q, qd) = C(q, qd) qd + G(q).
//
// The recursion runs in the base frame (Luh–Walker–Paul formulation with every vector expressed
// in frame 0), which keeps each step a plain cross product. D is built column by column from
// RNE with zero velocity and gravity (Walker–Orin method 1). Everything is fixed size: no call
// allocates.
#pragma once

#include <Eigen/Cholesky>
#include <cmath>

#include "rct/robot/kinematics.hpp"

namespace rct {

/// Joint torques of the rigid links alone (no rotor inertia, no friction) for the given motion
/// and gravity, by RNE on precomputed frames.
template <int N>
VecN<N> rne_links(const SerialChain<N>& chain, const ChainFrames<N>& f, const VecIn<N>& qd,
                  const VecIn<N>& qdd, const Vec3& gravity) {
  std::array<Vec3, N> force;   // F_i = m_i a_ci
  std::array<Vec3, N> moment;  // N_i = I_i alpha_i + w_i x I_i w_i
  std::array<Vec3, N> com;     // c_i in the base frame
  Vec3 w = Vec3::Zero(), wd = Vec3::Zero();
  Vec3 acc = -gravity;  // acceleration of origin i; the base "accelerates upwards" against g
  for (int i = 0; i < N; ++i) {
    const LinkParams& l = chain.links[i];
    const Vec3 z = f.rotation[i].col(2);
    wd += z * qdd[i] + w.cross(z * qd[i]);
    w += z * qd[i];
    const Vec3 link = f.origin[i + 1] - f.origin[i];
    acc += wd.cross(link) + w.cross(w.cross(link));
    const Mat3& r = f.rotation[i + 1];
    const Vec3 rc = r * l.com_m;
    com[i] = f.origin[i + 1] + rc;
    const Vec3 acc_c = acc + wd.cross(rc) + w.cross(w.cross(rc));
    const Mat3 inertia = r * l.inertia_kgm2 * r.transpose();
    force[i] = l.mass_kg * acc_c;
    moment[i] = inertia * wd + w.cross(inertia * w);
  }
  VecN<N> tau;
  Vec3 f_next = Vec3::Zero(), n_next = Vec3::Zero();  // exerted by link i+1 on link i
  for (int i = N - 1; i >= 0; --i) {
    const Vec3& o_prev = f.origin[i];
    const Vec3 n = n_next + (com[i] - o_prev).cross(force[i]) +
                   (f.origin[i + 1] - o_prev).cross(f_next) + moment[i];
    f_next += force[i];
    n_next = n;
    tau[i] = n.dot(f.rotation[i].col(2));
  }
  return tau;
}

/// Friction torque f(qd) at the joints (it opposes motion and enters the left-hand side of the
/// dynamics). Motor-side viscous B and Coulomb Tc are reflected through the gears as in Corke's
/// Robotics Toolbox Link.friction: viscous B G^2 qd, Coulomb |G| Tc+ for qd > 0 and |G| Tc- for
/// qd < 0. The sign is smoothed as s = tanh(qd / eps), Coulomb = |G| (Tc+ max(s,0) - Tc- min(s,0)),
/// so f is Lipschitz and the integrator sees no jump at qd = 0.
template <int N>
VecN<N> friction_torque(const SerialChain<N>& chain, const VecIn<N>& qd) {
  VecN<N> f = VecN<N>::Zero();
  if (!chain.include_friction) return f;
  for (int i = 0; i < N; ++i) {
    const LinkParams& l = chain.links[i];
    const double g = std::abs(l.gear_ratio);
    const double s = std::tanh(qd[i] / chain.friction_smoothing_rad_s);
    const double coulomb =
        s >= 0.0 ? l.coulomb_pos_motor * s : -l.coulomb_neg_motor * s;  // Tc- < 0, s < 0
    f[i] = l.viscous_motor * g * g * qd[i] + g * coulomb;
  }
  return f;
}

/// Reflected rotor inertia Jm G^2 of each joint (zero when the chain leaves it out).
template <int N>
VecN<N> rotor_inertia(const SerialChain<N>& chain) {
  VecN<N> j = VecN<N>::Zero();
  if (!chain.include_motor_inertia) return j;
  for (int i = 0; i < N; ++i)
    j[i] =
        chain.links[i].motor_inertia_kgm2 * chain.links[i].gear_ratio * chain.links[i].gear_ratio;
  return j;
}

/// Joint-space inertia matrix D(q), rotor inertia included when the chain says so.
template <int N>
MatN<N> mass_matrix(const SerialChain<N>& chain, const ChainFrames<N>& f) {
  MatN<N> d;
  const VecN<N> zero = VecN<N>::Zero();
  for (int j = 0; j < N; ++j)
    d.col(j) = rne_links<N>(chain, f, zero, VecN<N>::Unit(j), Vec3::Zero());
  // Symmetrise: the columns agree to rounding; exact symmetry keeps LLT well defined.
  d = 0.5 * (d + d.transpose()).eval();
  d.diagonal() += rotor_inertia(chain);
  return d;
}

/// h(q, qd) = C(q, qd) qd + G(q).
template <int N>
VecN<N> bias_torque(const SerialChain<N>& chain, const ChainFrames<N>& f, const VecIn<N>& qd) {
  return rne_links<N>(chain, f, qd, VecN<N>::Zero(), chain.gravity_mps2);
}

/// C(q, qd) qd alone.
template <int N>
VecN<N> coriolis_torque(const SerialChain<N>& chain, const ChainFrames<N>& f, const VecIn<N>& qd) {
  return rne_links<N>(chain, f, qd, VecN<N>::Zero(), Vec3::Zero());
}

/// G(q) alone.
template <int N>
VecN<N> gravity_torque(const SerialChain<N>& chain, const ChainFrames<N>& f) {
  return rne_links<N>(chain, f, VecN<N>::Zero(), VecN<N>::Zero(), chain.gravity_mps2);
}

/// Inverse dynamics tau = D qdd + h + f (rotor inertia and friction as the chain says).
template <int N>
VecN<N> inverse_dynamics(const SerialChain<N>& chain, const VecIn<N>& q, const VecIn<N>& qd,
                         const VecIn<N>& qdd) {
  ChainFrames<N> f;
  forward_kinematics(chain, q, f);
  return rne_links<N>(chain, f, qd, qdd, chain.gravity_mps2) +
         rotor_inertia(chain).cwiseProduct(qdd) + friction_torque(chain, qd);
}

/// Forward dynamics qdd = D^{-1} (tau - h - f), solved by Cholesky (D is SPD).
template <int N>
VecN<N> forward_dynamics(const SerialChain<N>& chain, const VecIn<N>& q, const VecIn<N>& qd,
                         const VecIn<N>& tau) {
  ChainFrames<N> f;
  forward_kinematics(chain, q, f);
  const MatN<N> d = mass_matrix(chain, f);
  const VecN<N> rhs = tau - bias_torque(chain, f, qd) - friction_torque(chain, qd);
  return d.llt().solve(rhs);
}

/// Potential energy sum m_i (-g . c_i) (zero at the base frame's height).
template <int N>
double potential_energy(const SerialChain<N>& chain, const ChainFrames<N>& f) {
  double e = 0.0;
  for (int i = 0; i < N; ++i) {
    const Vec3 c = f.origin[i + 1] + f.rotation[i + 1] * chain.links[i].com_m;
    e -= chain.links[i].mass_kg * chain.gravity_mps2.dot(c);
  }
  return e;
}

}  // namespace rct
