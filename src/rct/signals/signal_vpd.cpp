// vPD = K_D eps_d + K_P eps (eq. 13): no acceleration measurement.
#include "rct/signals/training_signal.hpp"

namespace rct {
namespace {
struct SignalVpd : TrainingSignal {
  JointVec compute(const TrackingError& x, const Gains& g) const override {
    return g.kd.cwiseProduct(x.ed) + g.kp.cwiseProduct(x.e);
  }
};
}  // namespace
RCT_REGISTER_SIGNAL(SignalVpd, "vPD", "K_D eps_d + K_P eps (eq. 13)");
}  // namespace rct
