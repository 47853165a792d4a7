// The PID computed-torque scheme's parameters (the law is in pid.cpp).
#pragma once

#include <optional>

#include "rct/types.hpp"

namespace rct {

/// K_I's default, "auto": this fraction of each joint's Routh–Hurwitz bound K_D K_P (the error
/// dynamics s^3 + K_D s^2 + K_P s + K_I are stable for K_I < K_D K_P). A quarter is, at the
/// paper's high gains, within 5% of the K_I tuned under the stability guard (8158 of 31250) with
/// E_v no worse than uncompensated's, and stable with margin at any gains; no one fraction is best
/// at every gain set (at the low gains the tuned K_I sits at 0.82 of the bound, which at the high
/// gains nearly triples E_v): docs/baselines.md, "Defaults".
inline constexpr double kPidKiBoundFraction = 0.25;

/// Its gains: the `pid.*` keys.
struct PidParams {
  /// K_I [1/s^3] per joint; none ("auto"): kPidKiBoundFraction K_D K_P of the run's gains.
  std::optional<JointVec> ki;
  double integral_limit_rad_s = 0.1;  ///< anti-windup clamp on each integral [rad s]
};

}  // namespace rct
