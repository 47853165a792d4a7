// Forward kinematics, end-point Jacobian and its time derivative for a SerialChain.
#pragma once

#include <array>
#include <cmath>

#include "rct/robot/serial_chain.hpp"

namespace rct {

/// Poses of frames 0..N in the base frame (frame 0 is the chain's base_rotation and base_m).
template <int N>
struct ChainFrames {
  std::array<Mat3, N + 1> rotation;
  std::array<Vec3, N + 1> origin;
};

/// Rotation and translation of one link transform A_i(q_i): the standard-DH row's, or
/// Rz(theta) P_i for a placed link (serial_chain.hpp).
inline void dh_transform(const LinkParams& l, double q, Mat3& r, Vec3& p) {
  const double th = q + l.theta_offset_rad;
  const double ct = std::cos(th), st = std::sin(th);
  if (l.placed) {
    Mat3 rz;
    rz << ct, -st, 0.0, st, ct, 0.0, 0.0, 0.0, 1.0;
    r = rz * l.placement_rotation;
    p = rz * l.placement_m;
    return;
  }
  const double ca = std::cos(l.alpha_rad), sa = std::sin(l.alpha_rad);
  r << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,   //
      0.0, sa, ca;
  p << l.a_m * ct, l.a_m * st, l.d_m;
}

template <int N>
void forward_kinematics(const SerialChain<N>& chain, const VecIn<N>& q, ChainFrames<N>& f) {
  f.rotation[0] = chain.base_rotation;
  f.origin[0] = chain.base_m;
  Mat3 r;
  Vec3 p;
  for (int i = 0; i < N; ++i) {
    dh_transform(chain.links[i], q[i], r, p);
    f.rotation[i + 1] = f.rotation[i] * r;
    f.origin[i + 1] = f.origin[i] + f.rotation[i] * p;
  }
}

/// End point in the base frame.
template <int N>
Vec3 end_point(const SerialChain<N>& chain, const ChainFrames<N>& f) {
  return f.origin[N] + f.rotation[N] * chain.end_point_m;
}

template <int N>
Vec3 end_point(const SerialChain<N>& chain, const VecIn<N>& q) {
  ChainFrames<N> f;
  forward_kinematics(chain, q, f);
  return end_point(chain, f);
}

/// Position Jacobian of the end point: column i = z_{i-1} x (p - o_{i-1}).
template <int N>
Eigen::Matrix<double, 3, N> position_jacobian(const SerialChain<N>& chain,
                                              const ChainFrames<N>& f) {
  const Vec3 p = end_point(chain, f);
  Eigen::Matrix<double, 3, N> j;
  for (int i = 0; i < N; ++i) j.col(i) = f.rotation[i].col(2).cross(p - f.origin[i]);
  return j;
}

/// Time derivative of the position Jacobian along the joint velocity qd.
/// d/dt [z x (p - o)] = (w x z) x (p - o) + z x (pdot - odot), with w the angular velocity of the
/// frame that carries z.
template <int N>
Eigen::Matrix<double, 3, N> position_jacobian_dot(const SerialChain<N>& chain,
                                                  const ChainFrames<N>& f, const VecIn<N>& qd) {
  const Vec3 p = end_point(chain, f);
  const Eigen::Matrix<double, 3, N> j = position_jacobian(chain, f);
  const Vec3 pdot = j * qd;
  Eigen::Matrix<double, 3, N> jd;
  Vec3 w = Vec3::Zero();     // angular velocity of frame i
  Vec3 odot = Vec3::Zero();  // velocity of origin i
  for (int i = 0; i < N; ++i) {
    const Vec3 z = f.rotation[i].col(2);
    jd.col(i) = w.cross(z).cross(p - f.origin[i]) + z.cross(pdot - odot);
    w += z * qd[i];
    odot += w.cross(f.origin[i + 1] - f.origin[i]);
  }
  return jd;
}

}  // namespace rct
