// The Lewis–Yesildirek–Liu neural adaptive scheme's parameters (the law is in lewis_nn.cpp).
#pragma once

namespace rct {

/// Its settings: the `lewis.*` keys.
struct LewisParams {
  int hidden = 10;  ///< hidden sigmoid neurons
  /// F = gain I, the second layer's update gain. 1500: between the tuned 2460 (high gains) and
  /// 1303 (low), as rct tune with the stability guard finds them at the other defaults.
  double gain = 1500.0;
  double g_ratio = 1.0;  ///< G = g_ratio F (1: their F = G)
  double kappa = 0.01;   ///< e-modification
  /// The robustifying term v = -K_Z (|Z_hat|_F + Z_B) r of their Theorem 3.1 (K_Z = 0 leaves it
  /// out), Z_hat = diag(W_hat, V_hat): K_Z [N m s/rad] and the bound Z_B on the ideal weights.
  double kz = 0.0;
  double zb = 0.0;
  /// Inputs scaled as the paper's networks' (network.input_scale, input_gain): e and q_d by the
  /// position scale, edot and qd_d by the velocity scale, qdd_d by the acceleration scale.
  bool scale_inputs = false;
  double init_scale = 0.1;  ///< first-layer weights drawn uniformly in +-init_scale (seeded)
  unsigned seed = 1;        ///< seed of the first layer's initial weights
};

}  // namespace rct
