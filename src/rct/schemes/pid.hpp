// The PID computed-torque scheme's parameters (the law is in pid.cpp).
#pragma once

#include "rct/types.hpp"

namespace rct {

/// Its gains: the `pid.*` keys.
struct PidParams {
  /// K_I [1/s^3]. The error dynamics s^3 + K_D s^2 + K_P s + K_I are stable for K_I < K_D K_P:
  /// 31250 at the high gains, 250 at the low ones; 100 is stable at both (tune it per gain set).
  JointVec ki = JointVec::Constant(100.0);
  double integral_limit_rad_s = 0.1;  ///< anti-windup clamp on each integral [rad s]
};

}  // namespace rct
