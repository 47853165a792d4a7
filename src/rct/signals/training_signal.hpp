// A training signal s: the quantity the network drives to zero (J = s's / 2). Each signal is one
// file that registers itself by name (RCT_REGISTER_SIGNAL).
#pragma once

#include "rct/control/computed_torque.hpp"
#include "rct/control/tracking_error.hpp"
#include "rct/registry.hpp"

namespace rct {

class TrainingSignal {
 public:
  virtual ~TrainingSignal() = default;
  virtual JointVec compute(const TrackingError& err, const Gains& g) const = 0;
};

using SignalRegistry = Registry<TrainingSignal>;
SignalRegistry& training_signals();

#define RCT_REGISTER_SIGNAL(Type, name, description)                \
  [[maybe_unused]] static const bool rct_registered_signal_##Type = \
      ::rct::training_signals().add(name, description, [] { return std::make_unique<Type>(); })

}  // namespace rct
