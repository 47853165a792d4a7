// An arm of any joint count the library reads (2 to 7), as a robot file describes it, and the one
// place that turns the count, known at run time, into the SerialChain<N> the kinematics and
// dynamics are written for (with_chain); a run holds it as an AnyChain (any_chain.hpp).
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "rct/robot/serial_chain.hpp"

namespace rct {

inline constexpr int kMinJoints = 2;  // kMaxJoints: types.hpp

/// The links from the base, one per revolute joint, and what the chain shares.
struct ArmDescription {
  std::vector<LinkParams> links;
  Vec3 gravity_mps2{0.0, 0.0, -9.81};
  Vec3 end_point_m = Vec3::Zero();  ///< in the last link's frame
  /// Frame 0 in the base frame (SerialChain::base_rotation, base_m).
  Mat3 base_rotation = Mat3::Identity();
  Vec3 base_m = Vec3::Zero();
  int joints() const { return int(links.size()); }
};

/// The chain of an arm of exactly N joints (std::invalid_argument otherwise); the chain's own
/// switches (rotor inertia, friction) at their defaults.
template <int N>
SerialChain<N> to_chain(const ArmDescription& arm) {
  if (arm.joints() != N)
    throw std::invalid_argument("an arm of " + std::to_string(arm.joints()) +
                                " joints is not a chain of " + std::to_string(N));
  SerialChain<N> chain;
  for (int i = 0; i < N; ++i) chain.links[std::size_t(i)] = arm.links[std::size_t(i)];
  chain.gravity_mps2 = arm.gravity_mps2;
  chain.end_point_m = arm.end_point_m;
  chain.base_rotation = arm.base_rotation;
  chain.base_m = arm.base_m;
  return chain;
}

template <int N>
ArmDescription describe_arm(const SerialChain<N>& chain) {
  return {{chain.links.begin(), chain.links.end()},
          chain.gravity_mps2,
          chain.end_point_m,
          chain.base_rotation,
          chain.base_m};
}

/// N of a SerialChain<N> type: inside with_chain's generic lambda,
/// `constexpr int N = chain_joints<decltype(chain)>::value`.
template <class Chain>
struct chain_joints;
template <int N>
struct chain_joints<SerialChain<N>> : std::integral_constant<int, N> {};

/// f(to_chain<N>(arm)) for the arm's N: code templated on N run for a count read from a file.
/// Every instantiation of f must return the same type. Throws std::invalid_argument for a count
/// outside kMinJoints..kMaxJoints.
template <class F>
decltype(auto) with_chain(const ArmDescription& arm, F&& f) {
  switch (arm.joints()) {
    case 2:
      return f(to_chain<2>(arm));
    case 3:
      return f(to_chain<3>(arm));
    case 4:
      return f(to_chain<4>(arm));
    case 5:
      return f(to_chain<5>(arm));
    case 6:
      return f(to_chain<6>(arm));
    case 7:
      return f(to_chain<7>(arm));
    default:
      break;
  }
  throw std::invalid_argument("an arm of " + std::to_string(arm.joints()) +
                              " joints; rct reads arms of " + std::to_string(kMinJoints) + " to " +
                              std::to_string(kMaxJoints));
}

}  // namespace rct
