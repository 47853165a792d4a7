// The dynamics of one SerialChain, prepared for evaluation in the integrator's inner loop.
//
// Same physics as dynamics.hpp, evaluated the fast way: the constants of the chain (cos/sin of
// the DH twists, rotor inertias, reflected friction) are computed once; per state, the frames,
// centres of mass and base-frame inertias are computed once and shared by D and h. D comes from
// the Jacobian form D = sum_k m_k Jv_k^T Jv_k + Jw_k^T I_k Jw_k (not from RNE columns as in
// dynamics.hpp), so the tests comparing the two check each against an independent formulation.
#pragma once

#include <Eigen/Cholesky>
#include <array>
#include <cmath>

#include "rct/robot/serial_chain.hpp"

namespace rct {

template <int N>
class ChainDynamics {
 public:
  /// Everything about a configuration q that D(q) and h(q, qd) share, in the base frame.
  struct State {
    std::array<Vec3, N> z;        ///< joint axis i (z_{i-1} of DH)
    std::array<Vec3, N + 1> o;    ///< frame origins, o[0] the chain's base_m
    std::array<Vec3, N> com;      ///< centre of mass of link i
    std::array<Mat3, N> inertia;  ///< inertia of link i about its centre of mass
    std::array<Mat3, N> rot;      ///< orientation of link i's frame (frame i + 1 of DH)
  };

  explicit ChainDynamics(const SerialChain<N>& chain) : chain_(chain) {
    for (int i = 0; i < N; ++i) {
      const LinkParams& l = chain.links[i];
      cos_alpha_[i] = std::cos(l.alpha_rad);
      sin_alpha_[i] = std::sin(l.alpha_rad);
      const double g = std::abs(l.gear_ratio);
      rotor_[i] = chain.include_motor_inertia ? l.motor_inertia_kgm2 * g * g : 0.0;
      viscous_[i] = l.viscous_motor * g * g;
      coulomb_pos_[i] = g * l.coulomb_pos_motor;
      coulomb_neg_[i] = g * l.coulomb_neg_motor;
    }
  }

  const SerialChain<N>& chain() const { return chain_; }

  State state(const VecIn<N>& q) const {
    State s;
    Mat3 r = chain_.base_rotation;
    s.o[0] = chain_.base_m;
    for (int i = 0; i < N; ++i) {
      const LinkParams& l = chain_.links[i];
      s.z[i] = r.col(2);
      const double th = q[i] + l.theta_offset_rad;
      const double ct = std::cos(th), st = std::sin(th);
      Mat3 a;
      if (l.placed) {  // Rz(theta) P_i (serial_chain.hpp)
        Mat3 rz;
        rz << ct, -st, 0.0, st, ct, 0.0, 0.0, 0.0, 1.0;
        a = rz * l.placement_rotation;
        s.o[i + 1] = s.o[i] + r * (rz * l.placement_m);
      } else {
        const double ca = cos_alpha_[i], sa = sin_alpha_[i];
        a << ct, -st * ca, st * sa,  //
            st, ct * ca, -ct * sa,   //
            0.0, sa, ca;
        s.o[i + 1] = s.o[i] + r * Vec3(l.a_m * ct, l.a_m * st, l.d_m);
      }
      r = r * a;
      s.rot[i] = r;
      s.com[i] = s.o[i + 1] + r * l.com_m;
      s.inertia[i] = r * l.inertia_kgm2 * r.transpose();
    }
    return s;
  }

  /// D(q), rotor inertia included when the chain says so.
  MatN<N> mass_matrix(const State& s) const {
    MatN<N> d = MatN<N>::Zero();
    for (int k = 0; k < N; ++k) {
      const double m = chain_.links[k].mass_kg;
      std::array<Vec3, N> jv;  // column i of link k's linear-velocity Jacobian, i <= k
      for (int i = 0; i <= k; ++i) jv[i] = s.z[i].cross(s.com[k] - s.o[i]);
      for (int i = 0; i <= k; ++i) {
        const Vec3 iz = s.inertia[k] * s.z[i];
        for (int j = 0; j <= i; ++j) d(i, j) += m * jv[i].dot(jv[j]) + iz.dot(s.z[j]);
      }
    }
    for (int i = 0; i < N; ++i) {
      d(i, i) += rotor_[i];
      for (int j = 0; j < i; ++j) d(j, i) = d(i, j);
    }
    return d;
  }

  /// h(q, qd) = C(q, qd) qd + G(q), by one Newton–Euler pass on the shared state.
  VecN<N> bias(const State& s, const VecIn<N>& qd) const {
    std::array<Vec3, N> force, moment;
    Vec3 w = Vec3::Zero(), wd = Vec3::Zero();
    Vec3 acc = -chain_.gravity_mps2;
    for (int i = 0; i < N; ++i) {
      const Vec3 wz = s.z[i] * qd[i];
      wd += w.cross(wz);
      w += wz;
      const Vec3 link = s.o[i + 1] - s.o[i];
      acc += wd.cross(link) + w.cross(w.cross(link));
      const Vec3 rc = s.com[i] - s.o[i + 1];
      force[i] = chain_.links[i].mass_kg * (acc + wd.cross(rc) + w.cross(w.cross(rc)));
      moment[i] = s.inertia[i] * wd + w.cross(s.inertia[i] * w);
    }
    VecN<N> tau;
    Vec3 f_next = Vec3::Zero(), n_next = Vec3::Zero();
    for (int i = N - 1; i >= 0; --i) {
      n_next +=
          (s.com[i] - s.o[i]).cross(force[i]) + (s.o[i + 1] - s.o[i]).cross(f_next) + moment[i];
      f_next += force[i];
      tau[i] = n_next.dot(s.z[i]);
    }
    return tau;
  }

  /// f(qd), as friction_torque() in dynamics.hpp.
  VecN<N> friction(const VecIn<N>& qd) const {
    VecN<N> f = VecN<N>::Zero();
    if (!chain_.include_friction) return f;
    for (int i = 0; i < N; ++i) {
      const double sg = std::tanh(qd[i] / chain_.friction_smoothing_rad_s);
      f[i] = viscous_[i] * qd[i] + (sg >= 0.0 ? coulomb_pos_[i] * sg : -coulomb_neg_[i] * sg);
    }
    return f;
  }

  /// qdd = D^{-1} (tau - h - f).
  VecN<N> forward(const VecIn<N>& q, const VecIn<N>& qd, const VecIn<N>& tau) const {
    const State s = state(q);
    return mass_matrix(s).llt().solve(tau - bias(s, qd) - friction(qd));
  }

  /// tau = D(q) u + h(q, qd) + f(qd): the computed-torque law's model term.
  VecN<N> inverse(const VecIn<N>& q, const VecIn<N>& qd, const VecIn<N>& u) const {
    const State s = state(q);
    return mass_matrix(s) * u + bias(s, qd) + friction(qd);
  }

 private:
  SerialChain<N> chain_;
  std::array<double, N> cos_alpha_{}, sin_alpha_{}, rotor_{}, viscous_{}, coulomb_pos_{},
      coulomb_neg_{};
};

}  // namespace rct
