#include "rct/experiment/parameters.hpp"

#include <charconv>
#include <cmath>
#include <functional>
#include <map>

#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/signals/training_signal.hpp"

namespace rct {

namespace {

struct Access {
  ParameterSpec spec;
  std::function<void(RunConfig&, const std::string&)> set;
  std::function<std::string(const RunConfig&)> get;
};

long to_long(const std::string& text) {
  const std::string s = trim(text);
  long v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size())
    throw std::invalid_argument("'" + text + "' is not a whole number");
  return v;
}

bool to_bool(const std::string& text) {
  const std::string s = trim(text);
  if (s == "true" || s == "1") return true;
  if (s == "false" || s == "0") return false;
  throw std::invalid_argument("'" + text + "' is not true or false");
}

Vec3 to_vec3(const std::string& text) {
  const std::vector<double> v = parse_number_list(text);
  if (v.size() == 1) return Vec3::Constant(v[0]);
  if (v.size() != 3) throw std::invalid_argument("'" + text + "' needs 1 or 3 numbers");
  return Vec3(v[0], v[1], v[2]);
}

std::string from_vec3(const Vec3& v) {
  return format_double(v[0]) + "," + format_double(v[1]) + "," + format_double(v[2]);
}
std::string from_array(const std::array<double, 3>& a) { return from_vec3(Vec3(a[0], a[1], a[2])); }
std::array<double, 3> to_array(const std::string& s) {
  const Vec3 v = to_vec3(s);
  return {v[0], v[1], v[2]};
}
std::string from_bool(bool b) { return b ? "true" : "false"; }

// Scalar gains: the paper's gains are equal on every joint; a vector sets them per joint.
std::string from_gain(const JointVec& g) {
  return (g.array() == g[0]).all() ? format_double(g[0]) : from_vec3(g);
}

#define RCT_NUM(key, field, doc)                                                       \
  Access {                                                                             \
    {key, doc}, [](RunConfig& c, const std::string& v) { c.field = parse_finite(v); }, \
        [](const RunConfig& c) { return format_double(c.field); }                      \
  }
#define RCT_INT(key, field, doc)                                                             \
  Access {                                                                                   \
    {key, doc},                                                                              \
        [](RunConfig& c, const std::string& v) { c.field = decltype(c.field)(to_long(v)); }, \
        [](const RunConfig& c) { return std::to_string(c.field); }                           \
  }
#define RCT_BOOL(key, field, doc)                                                 \
  Access {                                                                        \
    {key, doc}, [](RunConfig& c, const std::string& v) { c.field = to_bool(v); }, \
        [](const RunConfig& c) { return from_bool(c.field); }                     \
  }
#define RCT_VEC(key, field, doc)                                                  \
  Access {                                                                        \
    {key, doc}, [](RunConfig& c, const std::string& v) { c.field = to_vec3(v); }, \
        [](const RunConfig& c) { return from_vec3(c.field); }                     \
  }
#define RCT_ARR(key, field, doc)                                                   \
  Access {                                                                         \
    {key, doc}, [](RunConfig& c, const std::string& v) { c.field = to_array(v); }, \
        [](const RunConfig& c) { return from_array(c.field); }                     \
  }
#define RCT_ENUM(key, field, parse, doc)                                              \
  Access {                                                                            \
    {key, doc}, [](RunConfig& c, const std::string& v) { c.field = parse(trim(v)); }, \
        [](const RunConfig& c) { return std::string(to_string(c.field)); }            \
  }

const std::vector<Access>& table() {
  static const std::vector<Access> t = {
      Access{{"scheme", "compensation scheme (see `rct list`)"},
             [](RunConfig& c, const std::string& v) { c.scheme = trim(v); },
             [](const RunConfig& c) { return c.scheme; }},
      Access{{"signal", "training signal (see `rct list`)"},
             [](RunConfig& c, const std::string& v) { c.signal = trim(v); },
             [](const RunConfig& c) { return c.signal; }},
      Access{{"gains.set", "paper gain set: high (K_D 50, K_P 625) or low (K_D 10, K_P 25)"},
             [](RunConfig& c, const std::string& v) {
               c.gains = gain_set(trim(v));
               c.gains_set = trim(v);
             },
             [](const RunConfig& c) { return c.gains_set; }},
      Access{{"gains.kp", "K_P, all joints (or kp1,kp2,kp3) [1/s^2]"},
             [](RunConfig& c, const std::string& v) {
               c.gains.kp = to_vec3(v);
               c.gains_set = "custom";
             },
             [](const RunConfig& c) { return from_gain(c.gains.kp); }},
      Access{{"gains.kd", "K_D, all joints (or kd1,kd2,kd3) [1/s]"},
             [](RunConfig& c, const std::string& v) {
               c.gains.kd = to_vec3(v);
               c.gains_set = "custom";
             },
             [](const RunConfig& c) { return from_gain(c.gains.kd); }},
      RCT_ENUM("task.shape", task.shape, parse_path_shape,
               "path of the end point: circle (the paper's) or figure8"),
      RCT_VEC("task.centre_m", task.centre_m, "circle centre in the base frame [m]"),
      RCT_NUM("task.diameter_m", task.diameter_m, "circle diameter [m]"),
      RCT_VEC("task.tilt_axis", task.tilt_axis, "axis the circle's plane is tilted about"),
      RCT_NUM("task.tilt_deg", task.tilt_deg, "tilt of the circle's plane [deg]"),
      RCT_NUM("task.period_s", task.period_s, "time for one cycle P [s]"),
      RCT_NUM("task.start_phase_deg", task.start_phase_deg, "phase of the start point [deg]"),
      RCT_ENUM("task.shoulder", task.branch.shoulder, parse_shoulder, "IK branch: right or left"),
      RCT_ENUM("task.elbow", task.branch.elbow, parse_elbow, "IK branch: up or down"),
      RCT_BOOL("model.friction", plant_friction, "the plant has viscous and Coulomb friction"),
      RCT_NUM("model.friction_smoothing_rad_s", friction_smoothing_rad_s,
              "eps of the smooth Coulomb sign tanh(qd/eps) [rad/s]"),
      RCT_ARR("model.coulomb_scale", coulomb_scale,
              "factor on the plant's Coulomb friction Tc+-, all joints or per joint"),
      RCT_ARR("model.viscous_scale", viscous_scale,
              "factor on the plant's viscous friction B, all joints or per joint"),
      RCT_ENUM("model.dynamics", dynamics, parse_dynamics_form,
               "how the plant and nominal model evaluate D, h: closed_form (generated) or rne"),
      RCT_ARR("model_error.mass_scale", model_error.mass_scale, "nominal/plant link mass"),
      RCT_ARR("model_error.inertia_scale", model_error.inertia_scale, "nominal/plant link inertia"),
      RCT_BOOL("model_error.friction_modelled", model_error.friction_modelled,
               "the nominal model includes friction"),
      RCT_BOOL("model_error.motor_inertia_modelled", model_error.motor_inertia_modelled,
               "the nominal model includes the rotor inertia Jm G^2"),
      RCT_NUM("model_error.perturb", model_error.perturb,
              "random factor in [1-p, 1+p] on each nominal link mass and inertia (Corke perturb)"),
      RCT_INT("model_error.perturb_seed", model_error.perturb_seed, "seed of model_error.perturb"),
      RCT_NUM("model_error.payload_kg", model_error.payload_kg,
              "unmodelled point mass at the end point [kg]"),
      RCT_NUM("model_error.payload_at_s", model_error.payload_at_s,
              "when the payload appears [s] (first sample at or after; 0: from the start)"),
      RCT_ARR("sensing.encoder_counts", sensing.encoder_counts,
              "encoder counts per motor revolution, all joints or per joint; 0: ideal q"),
      RCT_NUM("sensing.q_noise_rad", sensing.q_noise_rad, "std of Gaussian noise on measured q"),
      RCT_INT("sensing.seed", sensing.seed, "seed of the measurement noise"),
      RCT_ENUM("sensing.velocity", sensing.velocity, parse_velocity_estimate,
               "qd the loop sees: exact, difference (of measured q) or filtered (low-pass)"),
      RCT_NUM("sensing.velocity_cutoff_hz", sensing.velocity_cutoff_hz,
              "cutoff of the filtered velocity estimate [Hz]"),
      RCT_INT("servo.delay_samples", actuation.delay_samples,
              "torque computed at t_k is applied from t_k+d (d samples)"),
      RCT_BOOL("servo.saturate", actuation.saturate, "clamp the applied torque to the limits"),
      RCT_ARR("servo.torque_limit_nm", actuation.torque_limit_nm,
              "joint torque limits when saturating [N m], all joints or per joint"),
      RCT_NUM("sim.sample_time_s", sample_time_s, "controller sampling time T [s]"),
      RCT_INT("sim.cycles", cycles, "cycles of the circle simulated"),
      RCT_INT("sim.measure_cycle", measure_cycle, "cycle the measures are taken over"),
      RCT_BOOL(
          "sim.reset_each_cycle", reset_each_cycle,
          "put the arm back at its start state after every cycle (true ILC); false: it runs on"),
      RCT_VEC("sim.q0_offset_rad", q0_offset_rad, "initial position error q(0) - q_d(0) [rad]"),
      RCT_VEC("sim.qd0_offset_rad_s", qd0_offset_rad_s, "initial velocity error [rad/s]"),
      RCT_NUM("sim.max_error_rad", max_error_rad, "divergence bound on |q_d - q| [rad]"),
      RCT_NUM("sim.max_speed_rad_s", max_speed_rad_s, "divergence bound on |qd| [rad/s]"),
      Access{{"pid.ki", "pid scheme: integral gain K_I, all joints (or ki1,ki2,ki3) [1/s^3]"},
             [](RunConfig& c, const std::string& v) { c.pid.ki = to_vec3(v); },
             [](const RunConfig& c) { return from_gain(c.pid.ki); }},
      RCT_NUM("pid.integral_limit_rad_s", pid.integral_limit_rad_s,
              "pid scheme: anti-windup clamp on each integral of e [rad s]"),
      RCT_NUM("adaptive.gamma", adaptive.gamma,
              "slotine_li scheme: adaptation gain gamma (Gamma = gamma I, or scaled)"),
      RCT_ENUM("adaptive.gamma_scaling", adaptive.gamma_scaling, parse_gamma_scaling,
               "slotine_li scheme: identity (Gamma = gamma I) or regressor (per-parameter, from "
               "the regressor's column norms on the reference)"),
      RCT_NUM("adaptive.composite_weight", adaptive.composite_weight,
              "slotine_li scheme: weight rho of the torque prediction error (composite "
              "adaptation, 1989); 0: off"),
      RCT_NUM("adaptive.composite_cutoff_hz", adaptive.composite_cutoff_hz,
              "slotine_li scheme: low-pass cutoff of the composite law's torque and regressor "
              "[Hz]"),
      RCT_INT("lewis.hidden", lewis.hidden, "lewis_nn scheme: hidden sigmoid neurons"),
      RCT_NUM("lewis.gain", lewis.gain, "lewis_nn scheme: second layer's update gain F = gain I"),
      RCT_NUM("lewis.g_ratio", lewis.g_ratio,
              "lewis_nn scheme: first layer's update gain G = g_ratio F (1: F = G)"),
      RCT_NUM("lewis.kappa", lewis.kappa, "lewis_nn scheme: e-modification gain kappa"),
      RCT_NUM("lewis.kz", lewis.kz,
              "lewis_nn scheme: robustifying gain K_Z of -K_Z (|Z|_F + Z_B) r [N m s/rad]; 0: off"),
      RCT_NUM("lewis.zb", lewis.zb, "lewis_nn scheme: bound Z_B on the ideal weights' norm"),
      RCT_BOOL("lewis.scale_inputs", lewis.scale_inputs,
               "lewis_nn scheme: inputs scaled as the paper's networks' (network.input_scale)"),
      RCT_NUM("lewis.init_scale", lewis.init_scale,
              "lewis_nn scheme: first-layer weights uniform in +-init_scale"),
      RCT_INT("lewis.seed", lewis.seed, "lewis_nn scheme: seed of the first layer's weights"),
      RCT_NUM("ilc.gain", ilc.gain, "ilc scheme: learning gain gamma"),
      RCT_ENUM("ilc.type", ilc.type, parse_ilc_type,
               "ilc scheme: p (gamma K_P e), pd (gamma (K_P e + K_D edot)) or model (gamma (edd "
               "+ K_D edot + K_P e): the nominal closed loop inverted)"),
      RCT_NUM("ilc.q_cutoff_hz", ilc.q_cutoff_hz, "ilc scheme: zero-phase Q-filter cutoff [Hz]"),
      RCT_BOOL("ilc.q_wrap", ilc.q_wrap,
               "ilc scheme: the Q-filter treats the cycle as one period of a periodic signal"),
      RCT_INT("ilc.lead_samples", ilc.lead_samples,
              "ilc scheme: the update uses the error this many samples later"),
      RCT_ENUM("integrator.method", integrator.method, parse_integrator_method,
               "adams, bdf (CVODE); dopri, verner (ARKODE ERKStep); rk4, euler (fixed step)"),
      RCT_NUM("integrator.rtol", integrator.rtol, "CVODE relative tolerance"),
      RCT_NUM("integrator.atol_q_rad", integrator.atol_q_rad, "CVODE absolute tolerance on q"),
      RCT_NUM("integrator.atol_qd_rad_s", integrator.atol_qd_rad_s,
              "CVODE absolute tolerance on qd"),
      RCT_INT("integrator.max_steps_per_sample", integrator.max_steps_per_sample,
              "CVODE step limit within one sample"),
      RCT_BOOL("integrator.restart_each_sample", integrator.restart_each_sample,
               "CVodeReInit at every sample (where the held torque jumps)"),
      RCT_NUM("integrator.first_step_s", integrator.first_step_s,
              "CVODE's first step after each restart [s]; 0: its own estimate"),
      RCT_BOOL("integrator.reuse_step", integrator.reuse_step,
               "after a restart, first try the step CVODE last used (overrides first_step_s)"),
      RCT_INT("integrator.substeps", integrator.substeps,
              "rk4/euler: fixed steps per sample (the torque held over the sample)"),
      RCT_INT("network.hidden", network.hidden, "hidden neurons"),
      RCT_ENUM("network.activation", network.activation, parse_activation,
               "hidden activation: tanh or logistic"),
      RCT_INT("network.seed", network.seed, "seed of the weight initialisation"),
      RCT_NUM("network.init_hidden", network.init_hidden,
              "hidden weights ~ U(+-init_hidden/sqrt(fan_in))"),
      RCT_NUM("network.init_output", network.init_output,
              "output weights ~ U(+-init_output/sqrt(fan_in))"),
      RCT_ARR("network.input_scale", input_scale, "input scales for q_d, qd_d, qdd_d"),
      RCT_NUM("network.input_gain", input_gain, "factor on all three network.input_scale"),
      RCT_NUM("learning.eta", eta, "learning rate eta"),
      RCT_NUM("learning.alpha", alpha, "momentum alpha"),
      RCT_ENUM("learning.output_error", output_error, parse_output_error,
               "error at the outputs: raw (s into every group) or gradient (eq. 17)"),
      RCT_ENUM("metrics.reading", reading, parse_metric_reading,
               "Ep/Ev/Ec as sums of squared norms (squared) or of norms (norm)"),
  };
  return t;
}

const Access& find(const std::string& key) {
  static const std::map<std::string, const Access*> index = [] {
    std::map<std::string, const Access*> m;
    for (const Access& a : table()) m[a.spec.key] = &a;
    return m;
  }();
  const auto it = index.find(key);
  if (it == index.end()) throw ConfigError("unknown parameter '" + key + "'");
  return *it->second;
}

}  // namespace

const std::vector<ParameterSpec>& parameter_specs() {
  static const std::vector<ParameterSpec> specs = [] {
    std::vector<ParameterSpec> v;
    for (const Access& a : table()) v.push_back(a.spec);
    return v;
  }();
  return specs;
}

void set_parameter(RunConfig& cfg, const std::string& key, const std::string& value) {
  const Access& a = find(key);
  try {
    a.set(cfg, value);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(key + ": " + e.what());
  }
}

std::string get_parameter(const RunConfig& cfg, const std::string& key) {
  return find(key).get(cfg);
}

void validate(const RunConfig& c) {
  const auto fail = [](const std::string& key, const std::string& why) {
    throw ConfigError(key + ": " + why);
  };
  if (!schemes().contains(c.scheme))
    fail("scheme", "unknown scheme '" + c.scheme + "'; valid: " + schemes().names_joined());
  if (!training_signals().contains(c.signal))
    fail("signal",
         "unknown training signal '" + c.signal + "'; valid: " + training_signals().names_joined());
  if (!(c.gains.kp.array() > 0).all()) fail("gains.kp", "must be positive");
  if (!(c.gains.kd.array() > 0).all()) fail("gains.kd", "must be positive");
  if (!(c.sample_time_s > 0)) fail("sim.sample_time_s", "must be positive");
  if (!(c.task.period_s > 0)) fail("task.period_s", "must be positive");
  if (!(c.task.diameter_m > 0)) fail("task.diameter_m", "must be positive");
  if (c.cycles < 1) fail("sim.cycles", "must be at least 1");
  if (c.measure_cycle < 1 || c.measure_cycle > c.cycles)
    fail("sim.measure_cycle", "must be between 1 and sim.cycles");
  const double per_cycle = c.task.period_s / c.sample_time_s;
  if (std::abs(per_cycle - std::round(per_cycle)) > 1e-9 * per_cycle || per_cycle < 1)
    fail("sim.sample_time_s", "the period task.period_s must be a whole number of samples");
  if (!(c.max_error_rad > 0)) fail("sim.max_error_rad", "must be positive");
  if (!(c.max_speed_rad_s > 0)) fail("sim.max_speed_rad_s", "must be positive");
  if (!(c.friction_smoothing_rad_s > 0)) fail("model.friction_smoothing_rad_s", "must be positive");
  for (int i = 0; i < kJoints; ++i) {
    if (!(c.coulomb_scale[i] >= 0)) fail("model.coulomb_scale", "must be >= 0");
    if (!(c.viscous_scale[i] >= 0)) fail("model.viscous_scale", "must be >= 0");
  }
  for (int i = 0; i < kJoints; ++i) {
    if (!(c.model_error.mass_scale[i] >= 0)) fail("model_error.mass_scale", "must be >= 0");
    if (!(c.model_error.inertia_scale[i] >= 0)) fail("model_error.inertia_scale", "must be >= 0");
  }
  if (!(c.model_error.payload_kg >= 0)) fail("model_error.payload_kg", "must be >= 0");
  const double run_s = c.cycles * c.task.period_s;
  if (!(c.model_error.payload_at_s >= 0 && c.model_error.payload_at_s < run_s))
    fail("model_error.payload_at_s", "must be >= 0 and before the run ends");
  for (int i = 0; i < kJoints; ++i)
    if (!(c.sensing.encoder_counts[i] >= 0)) fail("sensing.encoder_counts", "must be >= 0");
  if (!(c.sensing.q_noise_rad >= 0)) fail("sensing.q_noise_rad", "must be >= 0");
  if (c.sensing.seed < 0) fail("sensing.seed", "must be >= 0");
  if (!(c.sensing.velocity_cutoff_hz > 0)) fail("sensing.velocity_cutoff_hz", "must be positive");
  if (c.actuation.delay_samples < 0) fail("servo.delay_samples", "must be >= 0");
  if (double(c.actuation.delay_samples) * c.sample_time_s >= run_s)
    fail("servo.delay_samples", "must be shorter than the run");
  if (c.actuation.saturate)
    for (int i = 0; i < kJoints; ++i)
      if (!(c.actuation.torque_limit_nm[i] > 0))
        fail("servo.torque_limit_nm", "must be positive when servo.saturate is on");
  if (!(c.model_error.perturb >= 0 && c.model_error.perturb < 1))
    fail("model_error.perturb", "must be in [0, 1)");
  if (!(c.integrator.rtol > 0 && c.integrator.rtol <= 1e-3))
    fail("integrator.rtol", "must be in (0, 1e-3]");
  if (!(c.integrator.atol_q_rad > 0)) fail("integrator.atol_q_rad", "must be positive");
  if (!(c.integrator.atol_qd_rad_s > 0)) fail("integrator.atol_qd_rad_s", "must be positive");
  if (c.integrator.max_steps_per_sample < 1)
    fail("integrator.max_steps_per_sample", "must be at least 1");
  if (c.integrator.substeps < 1) fail("integrator.substeps", "must be at least 1");
  if (!(c.integrator.first_step_s >= 0 && c.integrator.first_step_s < c.sample_time_s))
    fail("integrator.first_step_s", "must be >= 0 and below the sample time");
  if (!(c.input_gain > 0)) fail("network.input_gain", "must be positive");
  if (!(c.pid.ki.array() >= 0).all() || !c.pid.ki.allFinite()) fail("pid.ki", "must be >= 0");
  if (!(c.pid.integral_limit_rad_s > 0)) fail("pid.integral_limit_rad_s", "must be positive");
  if (!(c.adaptive.gamma >= 0)) fail("adaptive.gamma", "must be >= 0");
  if (!(c.adaptive.composite_weight >= 0)) fail("adaptive.composite_weight", "must be >= 0");
  if (!(c.adaptive.composite_cutoff_hz > 0))
    fail("adaptive.composite_cutoff_hz", "must be positive");
  if (c.lewis.hidden < 1) fail("lewis.hidden", "must be at least 1");
  if (!(c.lewis.gain >= 0)) fail("lewis.gain", "must be >= 0");
  if (!(c.lewis.kappa >= 0)) fail("lewis.kappa", "must be >= 0");
  if (!(c.lewis.g_ratio >= 0)) fail("lewis.g_ratio", "must be >= 0");
  if (!(c.lewis.kz >= 0)) fail("lewis.kz", "must be >= 0");
  if (!(c.lewis.zb >= 0)) fail("lewis.zb", "must be >= 0");
  if (!(c.lewis.init_scale >= 0)) fail("lewis.init_scale", "must be >= 0");
  if (!(c.ilc.gain >= 0)) fail("ilc.gain", "must be >= 0");
  if (!(c.ilc.q_cutoff_hz > 0)) fail("ilc.q_cutoff_hz", "must be positive");
  if (c.ilc.lead_samples < 1) fail("ilc.lead_samples", "must be at least 1");
  if (c.network.hidden < 1) fail("network.hidden", "must be at least 1");
  if (!(c.eta >= 0)) fail("learning.eta", "must be >= 0");
  if (!(c.alpha >= 0 && c.alpha < 1)) fail("learning.alpha", "must be in [0, 1)");
  if (!(std::isfinite(c.network.init_hidden) && std::isfinite(c.network.init_output)))
    fail("network.init_hidden", "must be finite");
}

}  // namespace rct
