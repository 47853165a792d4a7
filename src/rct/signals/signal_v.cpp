// v = eps_dd + K_D eps_d + K_P eps: the ideal error equation (eq. 7).
#include "rct/signals/training_signal.hpp"

namespace rct {
namespace {
struct SignalV : TrainingSignal {
  JointVec compute(const TrackingError& x, const Gains& g) const override {
    return x.edd + g.kd.cwiseProduct(x.ed) + g.kp.cwiseProduct(x.e);
  }
};
}  // namespace
RCT_REGISTER_SIGNAL(SignalV, "v",
                    "eps_dd + K_D eps_d + K_P eps (finite-difference acceleration, eq. 7)");
}  // namespace rct
