// The drive between the controller and the joints: a computation delay of d samples and torque
// saturation. Fixed storage (allocated at construction): the per-sample call allocates nothing.
#pragma once

#include <vector>

#include "rct/servo/servo_params.hpp"
#include "rct/types.hpp"

namespace rct {

class Actuator {
 public:
  /// Throws std::invalid_argument for a negative delay, or when saturating without one torque
  /// limit per joint of the arm's `joints`.
  Actuator(const ActuationParams& p, int joints);

  /// The torque applied over the sample that starts now, given the one computed now: the one
  /// computed d samples ago (the first one computed while none has arrived yet), clamped to the
  /// limits when saturation is on.
  JointVec apply(const JointVec& commanded);

  /// Clamps to +-limit joint by joint (identity when saturation is off).
  JointVec saturate(const JointVec& tau) const;

 private:
  ActuationParams p_;
  std::vector<JointVec> queue_;  // ring buffer of the last d + 1 commands
  long count_ = 0;
};

}  // namespace rct
