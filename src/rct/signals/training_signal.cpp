#include "rct/signals/training_signal.hpp"

namespace rct {
SignalRegistry& training_signals() {
  static SignalRegistry registry("training signal");
  return registry;
}
}  // namespace rct
