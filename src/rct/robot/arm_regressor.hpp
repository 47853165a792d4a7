// The arm's dynamics written linear in its parameters (Slotine & Li 1987; Khalil & Dombre,
// "Modeling, Identification and Control of Robots", ch. 9):
//   Y(q, qd, qd_r, qdd_r) theta = D(q) qdd_r + C(q, qd) qd_r + G(q) + f(qd),
// with C the Christoffel form (so that Ddot - 2C is skew-symmetric, which the adaptive law's
// Lyapunov proof needs). theta (14 N entries, 42 for three joints): per link, in the link's own
// frame, the mass m, the first moment m c (3) and the inertia about the frame's origin (Ixx, Ixy,
// Ixz, Iyy, Iyz, Izz); then per joint the reflected rotor inertia Jm G^2, the viscous coefficient B
// G^2 and the Coulomb levels G Tc+ and G Tc- of the plant's friction (robot/chain_dynamics.hpp).
//
// The columns come from the generic Newton–Euler recursion with one unit parameter at a time
// (the wrench of a link is linear in m, m c, I_o); C(q, qd) qd_r by polarisation of the
// velocity terms, C(q, qd) qd_r = (h(q, qd + qd_r) - h(q, qd - qd_r)) / 4 with h the gravity-free
// velocity product, exact because Christoffel's form is the symmetric bilinear one.
#pragma once

#include <Eigen/Dense>

#include "rct/robot/chain_dynamics.hpp"
#include "rct/robot/puma560.hpp"

namespace rct {

/// theta's entries for an arm of N joints: 10 per link, then 4 per joint (rotor, viscous,
/// Coulomb + and -).
template <int N>
inline constexpr int kArmParametersOf = 14 * N;
template <int N>
using ArmParametersN = Eigen::Matrix<double, kArmParametersOf<N>, 1>;
template <int N>
using ArmRegressorMatrixN = Eigen::Matrix<double, N, kArmParametersOf<N>>;

/// The PUMA's three links' (the built-in arm's) sizes.
inline constexpr int kArmParameters = kArmParametersOf<3>;
using ArmParameters = ArmParametersN<3>;
using ArmRegressorMatrix = ArmRegressorMatrixN<3>;

/// theta of an arm (rotor inertia and friction zero where the chain leaves them out).
template <int N>
ArmParametersN<N> arm_parameters(const SerialChain<N>& arm);

/// The name of parameter j of an arm of `joints` joints ("m1", "mcx2", "Iyz3", "rotor1",
/// "viscous2", "coulomb+3", ...).
std::string arm_parameter_name(int j, int joints = kJoints);

template <int N>
class ArmRegressorN {
 public:
  /// Uses the arm's kinematics, gravity and friction smoothing; its inertial values are unused.
  explicit ArmRegressorN(const SerialChain<N>& arm) : rne_(arm) {}

  /// Y(q, qd, qd_r, qdd_r).
  void evaluate(const JointVec& q, const JointVec& qd, const JointVec& qd_r, const JointVec& qdd_r,
                ArmRegressorMatrixN<N>& y) const;

 private:
  ChainDynamics<N> rne_;
};
using ArmRegressor = ArmRegressorN<3>;

}  // namespace rct
