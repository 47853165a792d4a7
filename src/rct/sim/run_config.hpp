// Every parameter of one closed-loop run, as a plain value. Parsed and validated at the edge
// (experiment/parameters.hpp); the core only reads it.
#pragma once

#include <array>
#include <numbers>
#include <string>

#include "rct/control/computed_torque.hpp"
#include "rct/control/model_error.hpp"
#include "rct/metrics/tracking_metrics.hpp"
#include "rct/nn/mlp.hpp"
#include "rct/schemes/scheme.hpp"
#include "rct/servo/servo_params.hpp"
#include "rct/sim/plant_integrator.hpp"
#include "rct/task/circle_task.hpp"

namespace rct {

/// The paper's two gain sets (Section 6): high K_D = 50, K_P = 625; low K_D = 10, K_P = 25.
/// Both are critically damped (K_D^2 = 4 K_P).
Gains gain_set(const std::string& name);

/// The PID computed-torque scheme's gains (schemes/pid.cpp).
struct PidParams {
  /// K_I [1/s^3]. The error dynamics s^3 + K_D s^2 + K_P s + K_I are stable for K_I < K_D K_P:
  /// 31250 at the high gains, 250 at the low ones; 100 is stable at both (tune it per gain set).
  JointVec ki = JointVec::Constant(100.0);
  double integral_limit_rad_s = 0.1;  ///< anti-windup clamp on each integral [rad s]
};

/// The Slotine–Li adaptive scheme's gain (schemes/slotine_li.cpp).
struct AdaptiveParams {
  double gamma = 1e-3;  ///< adaptation gain: Gamma = gamma I over the 42 parameters of the arm
};

/// The Lewis–Yesildirek–Liu neural adaptive scheme (schemes/lewis_nn.cpp).
struct LewisParams {
  int hidden = 10;          ///< hidden sigmoid neurons
  double gain = 10.0;       ///< F = G = gain I, the weight-update gains
  double kappa = 0.01;      ///< e-modification
  double init_scale = 0.1;  ///< first-layer weights drawn uniformly in +-init_scale (seeded)
  unsigned seed = 1;        ///< seed of the first layer's initial weights
};

/// Iterative learning control (schemes/ilc.cpp).
enum class IlcType { kP, kPD };
const char* to_string(IlcType t);
IlcType parse_ilc_type(const std::string& s);
struct IlcParams {
  double gain = 0.1;            ///< learning gain gamma
  IlcType type = IlcType::kPD;  ///< p: gamma K_P e;  pd: gamma (K_P e + K_D edot)
  double q_cutoff_hz = 20.0;    ///< zero-phase Q-filter cutoff
  int lead_samples = 1;         ///< the update uses the error this many samples later
};

struct RunConfig {
  std::string scheme = "uncompensated";
  std::string signal = "v";
  std::string gains_set = "high";  ///< "high", "low", or "custom" once kp/kd are set by hand
  Gains gains = gain_set("high");

  CircleParams task;
  ModelError model_error;
  bool plant_friction = true;  ///< the plant has viscous + Coulomb friction
  double friction_smoothing_rad_s = 0.01;
  /// Scales on the plant's Coulomb (Tc+ and Tc-) and viscous (B) friction, joint by joint: the
  /// paper gives no friction values, and how much of it is Coulomb and how much viscous sets E_v
  /// (README, "How close to the paper"). 1 = mdl_puma560's values. The nominal model, when it
  /// models friction, models the scaled friction.
  std::array<double, 3> coulomb_scale{1.0, 1.0, 1.0};
  std::array<double, 3> viscous_scale{1.0, 1.0, 1.0};
  /// How the plant and the nominal model evaluate D and h: the generated closed form (the same
  /// physics to rounding, 3-4x cheaper) or the generic recursive Newton–Euler chain.
  DynamicsForm dynamics = DynamicsForm::kClosedForm;

  /// Sampling time of the controller. 1 ms: the usual servo rate of a computed-torque PUMA
  /// controller, and the rate at which the paper's A-beats-feedforward gap shows (README).
  double sample_time_s = 1e-3;
  int cycles = 2;         ///< cycles of the circle simulated
  int measure_cycle = 2;  ///< the cycle the measures are taken over (t in ((c-1)P, cP])
  JointVec q0_offset_rad = JointVec::Zero();     ///< q(0) = q_d(0) + offset
  JointVec qd0_offset_rad_s = JointVec::Zero();  ///< qd(0) = qd_d(0) + offset
  /// The run has diverged when any |q_d - q| exceeds this, or any |qd| exceeds max_speed.
  double max_error_rad = 3.0;
  double max_speed_rad_s = 50.0;
  IntegratorParams integrator;
  /// The servo between controller and arm (servo/servo_params.hpp): defaults are the paper's ideal
  /// loop. The controller and the training signal see only the measurements; E_p, E_v, E_c keep
  /// measuring the true state.
  SensingParams sensing;
  ActuationParams actuation;
  PidParams pid;
  AdaptiveParams adaptive;
  LewisParams lewis;
  IlcParams ilc;

  MlpParams network;  ///< inputs and outputs are set from the scheme
  /// Network inputs are (q_d * s_q, qd_d * s_qd, qdd_d * s_qdd): on the default circle this puts
  /// every input within about +-1.2 (|q_d| < 3.9 rad, |qd_d| < 0.7 rad/s, |qdd_d| < 1.5 rad/s^2).
  std::array<double, 3> input_scale{1.0 / std::numbers::pi, 1.0, 0.5};
  double input_gain = 1.0;  ///< one factor on all three input scales (a single knob for fits)
  double eta = 1e-3;        ///< learning rate (eq. 17)
  double alpha = 0.9;       ///< momentum (eq. 17), the paper's value
  OutputError output_error = OutputError::kRaw;

  MetricReading reading = MetricReading::kSquared;
};

}  // namespace rct
