// Linear-algebra types shared by the whole library.
#pragma once

#include <Eigen/Dense>
#include <type_traits>

namespace rct {

/// Joints of the built-in plant (the first three PUMA 560 links): the default size of every
/// per-joint value (a robot file's arm refits them to its own count).
inline constexpr int kJoints = 3;

/// The most joints an arm may have (robot files and URDFs are read for 2 to 7).
inline constexpr int kMaxJoints = 7;

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

template <int N>
using VecN = Eigen::Matrix<double, N, 1>;
template <int N>
using MatN = Eigen::Matrix<double, N, N>;

/// A VecN parameter that does not take part in template deduction, so that callers may pass
/// Eigen expressions (JointVec::Zero(), a + b) where N is deduced from another argument.
template <int N>
using VecIn = std::type_identity_t<VecN<N>>;

/// Joint-space vector and matrix of the simulation loop: as many entries as the arm has joints,
/// held inline (room for kMaxJoints), so that one loop runs every arm without allocating. Where
/// the count is fixed at compile time (the dynamics, the regressor, the kinematics: VecN<N>), a
/// JointVec converts to and from VecN<N> by assignment; the arithmetic there keeps its
/// fixed-size kernels (and so its bits), which matrix products and solves on a dynamic size
/// would not.
using JointVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using JointMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints>;

}  // namespace rct
