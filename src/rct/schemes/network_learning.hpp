// How the paper's networks learn: their layout, input scales, learning rate, momentum, and the
// error injected at their outputs (eq. 17). The `network.*` and `learning.*` keys set it.
#pragma once

#include <array>
#include <string>

#include "rct/nn/mlp.hpp"

namespace rct {

/// Error injected at the network's output groups (docs/schemes.md).
///  - kGradient: eq. 17 literally, (dPhi/dy)' s, i.e. s, K_D s, K_P s into phi_a, phi_d, phi_q.
///  - kRaw: s into every group unscaled (what the paper's eta values fit).
enum class OutputError { kGradient, kRaw };
const char* to_string(OutputError e);
OutputError parse_output_error(const std::string& s);

struct NetworkLearning {
  /// The network's layout; inputs and outputs are set from the scheme.
  MlpParams network;
  /// Inputs are (q_d s_0, qd_d s_1, qdd_d s_2).
  std::array<double, 3> input_scale{1.0, 1.0, 1.0};
  double eta = 1e-3;
  double alpha = 0.9;
  OutputError output_error = OutputError::kRaw;
};

}  // namespace rct
