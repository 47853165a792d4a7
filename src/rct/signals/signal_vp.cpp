// vP = K_P eps (eq. 14): position error only.
#include "rct/signals/training_signal.hpp"

namespace rct {
namespace {
struct SignalVp : TrainingSignal {
  JointVec compute(const TrackingError& x, const Gains& g) const override {
    return g.kp.cwiseProduct(x.e);
  }
};
}  // namespace
RCT_REGISTER_SIGNAL(SignalVp, "vP", "K_P eps (eq. 14)");
}  // namespace rct
