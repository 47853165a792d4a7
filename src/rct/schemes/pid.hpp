// The PID computed-torque scheme's parameters (the law is in pid.cpp).
#pragma once

#include <optional>

#include "rct/types.hpp"

namespace rct {

/// K_I's default, "auto": this fraction of each joint's Routh–Hurwitz bound K_D K_P (the error
/// dynamics s^3 + K_D s^2 + K_P s + K_I of the ideal, continuous, perfect-model loop are stable
/// for K_I < K_D K_P). A quarter is the high gains' guard-tuned fraction (0.26: 8158 of 31250)
/// rounded, as the earlier default 200 was the low gains' tuned 205 rounded; it costs the low
/// gains (E_p 166 -> 505, 3.8x -> 1.25x below uncompensated) what it gives the high ones (3.35 ->
/// 0.213, 1.02x -> 16x). No one fraction is best at both (the low gains' tuned K_I sits at 0.82 of
/// the bound, which at the high gains nearly triples E_v): docs/baselines.md, "Defaults".
/// Run ids name this default by its word: a change of the fraction needs a new word (or a moved
/// default), else one id would name two runs (tests/config/contract_test.cpp pins it).
inline constexpr double kPidKiBoundFraction = 0.25;

/// Its gains: the `pid.*` keys.
struct PidParams {
  /// K_I [1/s^3] per joint; none ("auto"): kPidKiBoundFraction K_D K_P of the run's gains.
  std::optional<JointVec> ki;
  double integral_limit_rad_s = 0.1;  ///< anti-windup clamp on each integral [rad s]
};

}  // namespace rct
