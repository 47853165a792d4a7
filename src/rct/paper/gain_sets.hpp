// The paper's two feedback gain sets (Section 6).
#pragma once

#include <string>

#include "rct/control/computed_torque.hpp"

namespace rct {

/// High: K_D = 50, K_P = 625; low: K_D = 10, K_P = 25. Both are critically damped (K_D^2 = 4 K_P).
/// Throws std::invalid_argument for another name.
Gains gain_set(const std::string& name, int joints = kJoints);

}  // namespace rct
