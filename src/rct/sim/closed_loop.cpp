#include "rct/sim/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "rct/robot/kinematics.hpp"

namespace rct {

namespace {

std::string diverged_message(double t, const std::string& why) {
  std::ostringstream s;
  s << "diverged at t = " << t << " s: " << why;
  return s.str();
}

}  // namespace

namespace {
thread_local const std::atomic<bool>* cancel_flag = nullptr;
}  // namespace

CancelScope::CancelScope(const std::atomic<bool>* flag) : previous_(cancel_flag) {
  cancel_flag = flag;
}
CancelScope::~CancelScope() { cancel_flag = previous_; }

RunResult run_loop(ClosedLoop& L, SampleObserver* observer) {
  const auto wall_start = std::chrono::steady_clock::now();
  const LoopTiming& cfg = L.timing;
  const double T = cfg.sample_time_s;
  const long n_cycle = cfg.samples_per_cycle;
  const long n_total = n_cycle * cfg.cycles;
  const long window_begin = n_cycle * (cfg.measure_cycle - 1);  // exclusive
  const long window_end = n_cycle * cfg.measure_cycle;          // inclusive
  const Chain3& plant_model = L.arm;
  const ComputedTorque& controller = L.controller;
  const PathTask& task = L.task;
  const SampledReference* const table = L.reference.get();
  const long table_size = table ? table->size() : 0;
  CartesianReference computed_cart;
  JointReference computed_ref;
  Compensator* const compensator = L.compensator.get();
  PlantIntegrator& plant = *L.plant;
  Sensor& sensor = L.sensor;
  Actuator& actuator = L.actuator;
  const bool payload_later = L.later_plant.has_value();
  const long payload_sample = L.later_plant_sample;

  RunResult result;
  result.cycle_position.resize(std::size_t(cfg.cycles));
  result.cycle_velocity.resize(std::size_t(cfg.cycles));
  JointVec qd_prev = plant.qd();  // the previous measured qd (the training signal's acceleration)
  const std::atomic<bool>* const cancel = cancel_flag;
  for (long k = 0; k <= n_total; ++k) {
    if (cancel && (k & 255) == 0 && cancel->load(std::memory_order_relaxed)) throw RunCancelled();
    const double t = double(k) * T;  // computed, never accumulated
    const bool tabled = k < table_size;
    if (!tabled) {
      computed_cart = task.cartesian(t);
      computed_ref = task.joint(computed_cart);
    }
    const JointReference& ref = tabled ? table->joint(k) : computed_ref;
    const Vec3& x_d = tabled ? table->x(k) : computed_cart.x;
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
    const SampleView view{k, t, T, ref, q_m, qd_m, err, controller.gains()};
    if (k > 0) compensator->learn(view);

    // A reset: this sample closed the cycle (measured and learnt from as it was); the next one
    // starts from the start state, controlled from a fresh measurement of it.
    if (cfg.reset_each_cycle && k > 0 && k < n_total && k % n_cycle == 0) {
      plant.reset_state(L.q0, L.qd0);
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
    if (payload_later && k == payload_sample) plant.set_plant(*L.later_plant);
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
  result.warning = plant.warning();
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace rct
