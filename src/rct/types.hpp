// Fixed-size linear-algebra types shared by the whole library.
#pragma once

#include <Eigen/Dense>
#include <type_traits>

namespace rct {

/// Number of joints of the plant studied here (the first three PUMA 560 links).
inline constexpr int kJoints = 3;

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

/// Joint-space vector / matrix of the plant.
using JointVec = VecN<kJoints>;
using JointMat = MatN<kJoints>;

}  // namespace rct
