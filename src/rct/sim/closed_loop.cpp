#include "rct/sim/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "rct/control/compensator.hpp"
#include "rct/robot/kinematics.hpp"
#include "rct/servo/actuator.hpp"
#include "rct/servo/sensor.hpp"
#include "rct/signals/training_signal.hpp"

namespace rct {

namespace {

std::string diverged_message(double t, const std::string& why) {
  std::ostringstream s;
  s << "diverged at t = " << t << " s: " << why;
  return s.str();
}

}  // namespace

Chain3 plant_arm(const RunConfig& cfg) {
  Chain3 base = puma560();
  base.friction_smoothing_rad_s = cfg.friction_smoothing_rad_s;
  base.include_friction = cfg.plant_friction;
  for (int i = 0; i < kJoints; ++i) {  // scales of exactly 1 leave the values' bits unchanged
    LinkParams& l = base.links[i];
    l.viscous_motor *= cfg.viscous_scale[i];
    l.coulomb_pos_motor *= cfg.coulomb_scale[i];
    l.coulomb_neg_motor *= cfg.coulomb_scale[i];
  }
  return base;
}

ComputedTorque run_controller(const RunConfig& cfg) {
  return ComputedTorque(ArmDynamics(nominal_model(plant_arm(cfg), cfg.model_error), cfg.dynamics),
                        cfg.gains);
}

RunResult run_closed_loop(const RunConfig& cfg, SampleObserver* observer) {
  const auto wall_start = std::chrono::steady_clock::now();
  const std::unique_ptr<Scheme> scheme = schemes().make(cfg.scheme);
  (void)training_signals().at(cfg.signal);  // an unknown signal is an error for every scheme

  const double T = cfg.sample_time_s;
  const double per_cycle = cfg.task.period_s / T;
  const long n_cycle = std::lround(per_cycle);
  if (n_cycle < 1 || std::abs(per_cycle - double(n_cycle)) > 1e-9 * per_cycle)
    throw std::invalid_argument("the circle's period must be a whole number of samples");
  const long n_total = n_cycle * cfg.cycles;
  const long window_begin = n_cycle * (cfg.measure_cycle - 1);  // exclusive
  const long window_end = n_cycle * cfg.measure_cycle;          // inclusive

  const Chain3 base = plant_arm(cfg);
  const Chain3 plant_model = with_payload(base, cfg.model_error.payload_kg);
  const ComputedTorque controller = run_controller(cfg);
  const CircleTask task(base, cfg.task);

  const std::unique_ptr<Compensator> compensator = scheme->make_compensator(cfg, controller);

  // A payload that appears later: the plant starts without it and switches at that sample.
  const ArmDynamics plant_dynamics(plant_model, cfg.dynamics);
  const bool payload_later = cfg.model_error.payload_kg > 0 && cfg.model_error.payload_at_s > 0;
  const long payload_sample =
      payload_later ? long(std::ceil(cfg.model_error.payload_at_s / T - 1e-9)) : 0;
  const JointReference ref0 = task.joint(0.0);
  const std::unique_ptr<PlantIntegrator> plant_ptr = make_plant_integrator(
      payload_later ? ArmDynamics(base, cfg.dynamics) : plant_dynamics, cfg.integrator,
      ref0.q + cfg.q0_offset_rad, ref0.qd + cfg.qd0_offset_rad_s, 0.0);
  PlantIntegrator& plant = *plant_ptr;

  Sensor sensor(cfg.sensing, base, T);
  Actuator actuator(cfg.actuation);

  RunResult result;
  result.cycle_position.resize(std::size_t(cfg.cycles));
  result.cycle_velocity.resize(std::size_t(cfg.cycles));
  JointVec qd_prev = plant.qd();  // the previous measured qd (the training signal's acceleration)
  for (long k = 0; k <= n_total; ++k) {
    const double t = double(k) * T;  // computed, never accumulated
    const CartesianReference cart = task.cartesian(t);
    const JointReference ref = task.joint(cart);
    const Vec3& x_d = cart.x;
    const JointVec q = plant.q(), qd = plant.qd();
    // The controller and the training signal see the measurements; the measures the true state.
    JointVec q_m, qd_m;
    sensor.measure(q, qd, q_m, qd_m);
    const JointVec e_true = ref.q - q, ed_true = ref.qd - qd;
    TrackingError err{ref.q - q_m, ref.qd - qd_m, JointVec::Zero()};
    if (k > 0) err.edd = ref.qdd - (qd_m - qd_prev) / T;

    if (!(e_true.cwiseAbs().maxCoeff() <= cfg.max_error_rad) ||
        !(qd.cwiseAbs().maxCoeff() <= cfg.max_speed_rad_s)) {
      result.diverged = true;
      result.diverged_at_s = t;
      result.message = diverged_message(t, "state beyond the divergence bound");
      break;
    }
    // The end point (forward kinematics) only where it is measured or observed.
    const bool measured = k > window_begin && k <= window_end;
    const Vec3 x = measured || observer ? end_point(plant_model, q)
                                        : Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    const double e_norm = e_true.norm();
    if (k > 0) {
      result.cycle_position[std::size_t((k - 1) / n_cycle)].add(e_norm);
      result.cycle_velocity[std::size_t((k - 1) / n_cycle)].add(ed_true.norm());
    }
    if (measured) {
      result.metrics.position.add(e_norm);
      result.metrics.velocity.add(ed_true.norm());
      result.metrics.cartesian.add((x_d - x).norm());
    }

    // Learn from the error that the last output produced, at that output's activations.
    const SampleView view{k, t, T, ref, q_m, qd_m, err, cfg.gains};
    if (k > 0) compensator->learn(view);

    // A reset: this sample closed the cycle (measured and learnt from as it was); the next one
    // starts from the start state, controlled from a fresh measurement of it.
    if (cfg.reset_each_cycle && k > 0 && k < n_total && k % n_cycle == 0) {
      plant.reset_state(ref0.q + cfg.q0_offset_rad, ref0.qd + cfg.qd0_offset_rad_s);
      sensor.restart();
      sensor.measure(plant.q(), plant.qd(), q_m, qd_m);
      err = TrackingError{ref.q - q_m, ref.qd - qd_m, JointVec::Zero()};
    }

    const JointVec nan = JointVec::Constant(std::numeric_limits<double>::quiet_NaN());
    SampleRecord rec{t, &ref, &x_d, q, qd, x, nan, nan, nullptr};
    if (k == n_total) {
      if (observer) observer->on_sample(rec);
      break;
    }

    Compensation comp;
    compensator->compensate(view, comp);
    rec.network_output = compensator->recorded();
    rec.tau = controller.torque(q_m, qd_m, ref, comp);
    rec.tau_applied = actuator.apply(rec.tau);
    if (observer) observer->on_sample(rec);
    if (!rec.tau.allFinite()) {
      result.diverged = true;
      result.diverged_at_s = t;
      result.message = diverged_message(t, "the control torque is not finite");
      break;
    }
    if (payload_later && k == payload_sample) plant.set_plant(plant_dynamics);
    if (!plant.advance(rec.tau_applied, double(k + 1) * T)) {
      result.diverged = true;
      result.diverged_at_s = t;
      result.message =
          diverged_message(t, plant.error().empty() ? "non-finite state" : plant.error());
      break;
    }
    qd_prev = qd_m;
    result.samples = k + 1;
  }
  result.rhs_evaluations = plant.rhs_evaluations();
  result.integrator_steps = plant.steps();
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace rct
