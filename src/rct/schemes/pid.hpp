// The PID computed-torque scheme's parameters (the law is in pid.cpp).
#pragma once

#include "rct/types.hpp"

namespace rct {

/// Its gains: the `pid.*` keys.
struct PidParams {
  /// K_I [1/s^3]. The error dynamics s^3 + K_D s^2 + K_P s + K_I are stable for K_I < K_D K_P:
  /// 31250 at the high gains, 250 at the low ones. 200 is the low gains' tuned K_I rounded (205
  /// with the stability guard, results/baselines/tuned_gains.csv), stable at both; at the high
  /// gains the tuned K_I is 8158, unstable at the low ones: no one K_I serves both (tune it per
  /// gain set).
  JointVec ki = JointVec::Constant(200.0);
  double integral_limit_rad_s = 0.1;  ///< anti-windup clamp on each integral [rad s]
};

}  // namespace rct
