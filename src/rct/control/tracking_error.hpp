// The tracking error the controller, the training signals and the compensators read.
#pragma once

#include "rct/types.hpp"

namespace rct {

/// Tracking errors at one sample: eps = q_d - q, its rate, and its acceleration with the plant's
/// acceleration taken by the backward difference (qd(t) - qd(t - T)) / T (eq. 19).
struct TrackingError {
  JointVec e, ed, edd;
};

}  // namespace rct
