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

/// The Slotine–Li adaptive scheme's gains (schemes/slotine_li.cpp).
enum class GammaScaling { kIdentity, kRegressor };
const char* to_string(GammaScaling g);
GammaScaling parse_gamma_scaling(const std::string& s);
struct AdaptiveParams {
  double gamma = 1e-3;  ///< adaptation gain
  /// identity: Gamma = gamma I over the 42 parameters of the arm, whose units span kg to N m;
  /// regressor: Gamma_ii = gamma g / c_i, c_i the mean square of regressor column i along the
  /// reference cycle and g their geometric mean (so gamma keeps its interval); unexcited columns
  /// (c_i below 1e-8 of the largest) are not adapted.
  GammaScaling gamma_scaling = GammaScaling::kIdentity;
  /// Composite adaptation (Slotine & Li 1989): the torque prediction error eps = W theta_hat -
  /// tau, both low-passed at composite_cutoff_hz, joins the update as - rho S W' eps (S: Gamma's
  /// scaling, so rho's effect does not move with gamma); 0: the 1987 law alone.
  double composite_weight = 0.0;
  double composite_cutoff_hz = 20.0;
};

/// The Lewis–Yesildirek–Liu neural adaptive scheme (schemes/lewis_nn.cpp).
struct LewisParams {
  int hidden = 10;       ///< hidden sigmoid neurons
  double gain = 10.0;    ///< F = gain I, the second layer's update gain
  double g_ratio = 1.0;  ///< G = g_ratio F, the first layer's (1: their F = G)
  double kappa = 0.01;   ///< e-modification
  /// The robustifying term v = -K_Z (|Z_hat|_F + Z_B) r of their Theorem 3.1 (K_Z = 0 leaves it
  /// out), Z_hat = diag(W_hat, V_hat): K_Z [N m s/rad] and the bound Z_B on the ideal weights.
  double kz = 0.0;
  double zb = 0.0;
  /// Inputs scaled as the paper's networks' (RunConfig::input_scale, input_gain): e and q_d by the
  /// position scale, edot and qd_d by the velocity scale, qdd_d by the acceleration scale.
  bool scale_inputs = false;
  double init_scale = 0.1;  ///< first-layer weights drawn uniformly in +-init_scale (seeded)
  unsigned seed = 1;        ///< seed of the first layer's initial weights
};

/// Iterative learning control (schemes/ilc.cpp).
enum class IlcType { kP, kPD, kModel };
const char* to_string(IlcType t);
IlcType parse_ilc_type(const std::string& s);
struct IlcParams {
  double gain = 0.1;  ///< learning gain gamma
  /// p: gamma K_P e;  pd: gamma (K_P e + K_D edot);  model: gamma (edd + K_D edot + K_P e), the
  /// nominal closed loop inverted (plant-inversion ILC; the signal v RCT learns from).
  IlcType type = IlcType::kPD;
  double q_cutoff_hz = 20.0;  ///< zero-phase Q-filter cutoff
  bool q_wrap = false;        ///< the Q-filter treats the cycle as periodic (ilc_q_filter.hpp)
  int lead_samples = 1;       ///< the update uses the error this many samples later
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
  /// Iterative learning control's setting: at the end of every cycle but the last the arm is put
  /// back at the start state (q_d(0) + offset, qd_d(0) + offset) and the velocity estimate starts
  /// afresh. false: the arm runs on (repetitive control), the paper's setting. What the servo and
  /// the learning laws hold carries over: torques still queued by servo.delay_samples are applied
  /// after the reset, and a law that reads the last sample interval (Slotine–Li's composite term)
  /// sees one that straddles it.
  bool reset_each_cycle = false;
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
