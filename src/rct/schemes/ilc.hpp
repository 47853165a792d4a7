// Iterative learning control's parameters (the law is in ilc.cpp).
#pragma once

#include <string>

namespace rct {

enum class IlcType { kP, kPD, kModel };
const char* to_string(IlcType t);
IlcType parse_ilc_type(const std::string& s);

/// Its settings: the `ilc.*` keys.
struct IlcParams {
  /// Learning gain gamma. 1: the tuned 0.99 at the high gains (0.75 at the low ones), as rct tune
  /// with the stability guard finds it at the other defaults.
  double gain = 1.0;
  /// p: gamma K_P e;  pd: gamma (K_P e + K_D edot);  model: gamma (edd + K_D edot + K_P e), the
  /// nominal closed loop inverted (plant-inversion ILC; the signal v RCT learns from).
  IlcType type = IlcType::kPD;
  double q_cutoff_hz = 20.0;  ///< zero-phase Q-filter cutoff
  bool q_wrap = false;        ///< the Q-filter treats the cycle as periodic (ilc_q_filter.hpp)
  int lead_samples = 1;       ///< the update uses the error this many samples later
};

}  // namespace rct
