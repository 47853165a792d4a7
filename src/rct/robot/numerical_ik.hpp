// Position inverse kinematics by damped least squares, for the arms the PUMA's analytic solution
// does not describe (task.ik = numerical; task/path_task.hpp follows a path with it).
#pragma once

#include <Eigen/Cholesky>
#include <algorithm>

#include "rct/robot/kinematics.hpp"

namespace rct {

/// How a solve ended: whether the end point reached the target, in how many steps, how far off.
struct IkSolve {
  bool converged = false;
  int iterations = 0;
  double residual_m = 0.0;
};

/// The end point reached to this distance counts as on the target [m]: a few ulps of a metre.
inline constexpr double kIkTolerance_m = 1e-12;
/// With a posture: the null-space step below this counts as at the posture's nearest solution.
inline constexpr double kIkPostureTolerance_rad = 1e-11;

/// Moves q, the start guess, until the end point reaches `target`: damped least squares
/// (Wampler 1986; Nakamura & Hanafusa 1986), dq = J^T (J J^T + lambda^2 I)^{-1} e. The damping
/// lambda^2 = min(|e|^2, 1e-4 m^2) bounds a step near a singular configuration, where J J^T is
/// small, and fades as the error does, so that the last steps are Newton's and converge
/// quadratically. Far from the target only the cap of 0.2 rad on every joint's step keeps a step
/// short. The solution is the one in whose basin the guess lies: the branch of the guess when it
/// starts near one (task/path_task.cpp continues a path 1/720 of a cycle at a time). No allocation.
template <int N>
IkSolve solve_position_ik(const SerialChain<N>& chain, const Vec3& target, VecN<N>& q,
                          int max_iterations = 200) {
  constexpr double kMaxDamping_m2 = 1e-4, kMaxStep_rad = 0.2;
  IkSolve s;
  for (s.iterations = 0;; ++s.iterations) {
    ChainFrames<N> f;
    forward_kinematics(chain, q, f);
    const Vec3 e = target - end_point(chain, f);
    s.residual_m = e.norm();
    s.converged = s.residual_m <= kIkTolerance_m;
    if (s.converged || s.iterations == max_iterations) return s;
    const Eigen::Matrix<double, 3, N> j = position_jacobian(chain, f);
    const Mat3 a = j * j.transpose() + std::min(e.squaredNorm(), kMaxDamping_m2) * Mat3::Identity();
    VecN<N> dq = j.transpose() * a.llt().solve(e);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > kMaxStep_rad) dq *= kMaxStep_rad / largest;
    q += dq;
  }
}

/// An arm of more than three joints has, for a position, a manifold of solutions (its self-motion),
/// and the minimal-norm steps above drift along it: a closed path need not bring q back. With a
/// `posture`, once the end point is on the target, q moves toward the posture along the
/// self-motion: a step of half the posture error projected into the null space of J (Liegeois
/// 1977), capped at 0.2 rad, then the position converged again by the steps above; until the
/// projected error is below kIkPostureTolerance_rad. The solve thus ends at the solution nearest
/// the posture on the self-motion manifold through the guess, a function of the target alone near
/// it, so that a closed path repeats. The posture converges linearly, slowly where the self-motion
/// bends: up to 925 steps in all over 200 random Panda solves (tests/robot/numerical_ik_test.cpp),
/// against a handful without a posture; so the position phases have max_iterations steps each and
/// the posture 10 max_iterations, and `iterations` counts all. For N <= 3 the null space is empty:
/// the posture is not read.
template <int N>
IkSolve solve_position_ik(const SerialChain<N>& chain, const Vec3& target, VecN<N>& q,
                          const VecN<N>* posture, int max_iterations = 200) {
  IkSolve s = solve_position_ik(chain, target, q, max_iterations);
  if constexpr (N > 3) {
    if (!posture || !s.converged) return s;
    constexpr double kPostureGain = 0.5, kMaxStep_rad = 0.2;
    for (int step = 0; step < 10 * max_iterations; ++step) {
      ChainFrames<N> f;
      forward_kinematics(chain, q, f);
      const Eigen::Matrix<double, 3, N> j = position_jacobian(chain, f);
      const VecN<N> z = *posture - q;
      const Eigen::LLT<Mat3> jjt(j * j.transpose());
      if (jjt.info() != Eigen::Success) break;  // singular: no null space to speak of
      const VecN<N> null = z - j.transpose() * jjt.solve(j * z);
      if (null.cwiseAbs().maxCoeff() <= kIkPostureTolerance_rad) return s;
      VecN<N> dq = kPostureGain * null;
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > kMaxStep_rad) dq *= kMaxStep_rad / largest;
      q += dq;
      const IkSolve p = solve_position_ik(chain, target, q, max_iterations);
      s.iterations += 1 + p.iterations;
      s.residual_m = p.residual_m;
      if (!p.converged) {
        s.converged = false;
        return s;
      }
    }
    s.converged = false;  // the posture not reached within the budget
  }
  return s;
}

}  // namespace rct
