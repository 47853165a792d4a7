// A serial chain whose joint count is known only at run time (2 to 7): the arm a run
// configuration holds. The kinematics and dynamics are written for SerialChain<N>; std::visit on
// an AnyChain runs that code for the count it holds.
#pragma once

#include <concepts>
#include <string>
#include <variant>

#include "rct/robot/arm_description.hpp"
#include "rct/robot/kinematics.hpp"

namespace rct {

using AnyChain = std::variant<SerialChain<2>, SerialChain<3>, SerialChain<4>, SerialChain<5>,
                              SerialChain<6>, SerialChain<7>>;
static_assert(std::variant_size_v<AnyChain> == kMaxJoints - kMinJoints + 1);

/// The chain's joints.
inline int joint_count(const AnyChain& chain) { return int(chain.index()) + kMinJoints; }

/// The chain of an arm read from a file (its switches at their defaults).
inline AnyChain any_chain(const ArmDescription& arm) {
  return with_chain(arm, [](const auto& chain) { return AnyChain(chain); });
}

/// The end point at q (q.size() == joint_count(chain)). A template for AnyChain alone, so that a
/// SerialChain<N> with a JointVec keeps kinematics.hpp's overload, unambiguously.
template <class Chain>
requires std::same_as<Chain, AnyChain> Vec3 end_point(const Chain& chain, const JointVec& q) {
  return std::visit(
      [&q](const auto& c) {
        constexpr int N = chain_joints<std::decay_t<decltype(c)>>::value;
        return end_point(c, VecN<N>(q));
      },
      chain);
}

}  // namespace rct
