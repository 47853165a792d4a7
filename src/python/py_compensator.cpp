#include "py_compensator.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "rct/config/assembly.hpp"
#include "rct/io/number_text.hpp"
#include "rct/robot/arm_description.hpp"
#include "rct/sim/loop_stages.hpp"

namespace py = pybind11;

namespace rct::python {

Sample PyCompensator::sample_of(const SampleView& s) const {
  Sample out;
  out.k = s.k;
  out.t = s.t_s;
  out.T = s.T;
  out.period = period_;
  out.k_cycle = s.k % timing_.samples_per_cycle;
  out.q_des = s.ref.q, out.qdot_des = s.ref.qd, out.qddot_des = s.ref.qdd;
  out.q = s.q, out.qdot = s.qd;
  out.e = s.err.e, out.edot = s.err.ed, out.eddot = s.err.edd;
  out.kp = s.gains.kp, out.kd = s.gains.kd;
  nominal_.mass_and_bias(s.q, s.qd, out.D_hat, out.h_hat);
  out.f_hat = nominal_.friction(s.qd);
  out.tau_applied = tau_applied_;
  return out;
}

std::vector<std::string> compensation_columns(int joints) {
  std::vector<std::string> out;
  for (const char* field : {"phi_a_", "phi_d_", "phi_q_", "phi_tau_"})
    for (int i = 1; i <= joints; ++i) out.push_back(field + std::to_string(i));
  return out;
}

JointVec joint_vector(const py::handle& v, const std::string& what, int joints, bool finite_only) {
  py::array_t<double> a;
  try {
    // Not array_t::ensure: it clears any error, a KeyboardInterrupt raised while converting (a
    // Ctrl-C that lands here) among them, which then came out as this function's ValueError.
    a = py::array_t<double, py::array::forcecast>(py::reinterpret_borrow<py::object>(v));
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_Exception)) throw;  // KeyboardInterrupt, SystemExit: not a bad value
  }
  const bool count_ok =
      a && a.ndim() == 1 &&
      (joints > 0 ? a.shape(0) == joints : a.shape(0) >= kMinJoints && a.shape(0) <= kMaxJoints);
  if (!count_ok) {
    std::string shape = "not an array of numbers";
    if (a) {
      shape = "shape (";
      for (py::ssize_t i = 0; i < a.ndim(); ++i)
        shape += (i ? ", " : "") + std::to_string(a.shape(i));
      shape += a.ndim() == 1 ? ",)" : ")";
    }
    const std::string expected =
        joints > 0 ? std::to_string(joints) + " numbers"
                   : std::to_string(kMinJoints) + " to " + std::to_string(kMaxJoints) + " numbers";
    throw py::value_error(what + ": expected " + expected + " (one per joint), got " + shape);
  }
  const Eigen::Index n = a.shape(0);
  JointVec out(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    out[i] = a.at(i);
    if (finite_only && !std::isfinite(out[i]))
      throw py::value_error(what + ": joint " + std::to_string(i + 1) + " is not finite");
  }
  return out;
}

void PyCompensator::learn(const SampleView& s) {
  // Python code notices Ctrl-C itself; a method that returns at once would never run it.
  if (++calls_ % 256 == 0 && PyErr_CheckSignals() != 0) throw py::error_already_set();
  obj_.attr("learn")(sample_of(s));
}

void PyCompensator::compensate(const SampleView& s, Compensation& c) {
  Sample sample = sample_of(s);
  sample.reset = reset_due(timing_, s.k);  // learn saw this sample before the reset, as it was
  const py::object r = obj_.attr("compensate")(std::move(sample));
  if (r.is_none()) {
    outputs_.setZero();
    return;
  }
  const auto field = [&](const char* name, JointVec& out) {
    const py::object v = r.attr(name);
    if (v.is_none()) return;
    const std::string what = std::string("Compensation.") + name;
    out = joint_vector(v, what, int(out.size()), false);
    for (Eigen::Index i = 0; i < out.size() && non_finite_.empty(); ++i)
      if (!std::isfinite(out[i]))
        non_finite_ = what + ", joint " + std::to_string(i + 1) + ", was " +
                      (std::isnan(out[i]) ? "nan"
                       : out[i] > 0       ? "inf"
                                          : "-inf") +
                      " at sample " + std::to_string(s.k) + ", t = " + format_double(s.t_s) + " s";
  };
  if (!py::hasattr(r, "phi_a"))
    throw py::type_error("compensate() must return rct.Compensation or None, not " +
                         std::string(py::str(py::type::of(r).attr("__name__"))));
  field("phi_a", c.phi_a);
  field("phi_d", c.phi_d);
  field("phi_q", c.phi_q);
  field("phi_tau", c.phi_tau);
  outputs_ << c.phi_a, c.phi_d, c.phi_q, c.phi_tau;
}

namespace {

// Hands the compensator the torque each sample applied, then passes the sample on (if asked).
class AppliedTorqueTap final : public SampleObserver {
 public:
  AppliedTorqueTap(PyCompensator& c, SampleObserver* next) : c_(c), next_(next) {}
  void on_sample(const SampleRecord& r) override {
    c_.applied(r.tau_applied);
    if (next_) next_->on_sample(r);
  }

 private:
  PyCompensator& c_;
  SampleObserver* next_;
};

}  // namespace

RunResult run_python(const RunConfig& cfg, const py::object& compensator,
                     SampleObserver* observer) {
  const auto start = std::chrono::steady_clock::now();
  const std::unique_ptr<AssembledRun> run = assemble_run(cfg);
  auto owned = std::make_unique<PyCompensator>(compensator, cfg.task.period_s, run->loop.timing,
                                               run->loop.controller.dynamics());
  PyCompensator& python = *owned;
  run->loop.compensator = std::move(owned);
  AppliedTorqueTap tap(python, observer);
  RunResult r = run_loop(run->loop, &tap);
  // A non-finite output is a diverged run, as a diverging plant is: the message names it.
  if (r.diverged && !python.non_finite().empty())
    r.message = "the compensator's " + python.non_finite() + " (" + r.message + ")";
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace rct::python
