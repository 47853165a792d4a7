// The `rct._rct` extension: the C++ core bound for Python. It parses nothing the core does not:
// parameter text goes through the same table as `rct run --set`, runs through the same loop, and
// the package `rct` (src/python/rct/__init__.py) shapes what comes back.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <optional>

#include "py_compensator.hpp"
#include "rct/batch/job_pool.hpp"
#include "rct/build_info.hpp"
#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/experiment/config_file.hpp"
#include "rct/experiment/row_run.hpp"
#include "rct/experiment/run_id.hpp"
#include "rct/experiment/run_output.hpp"
#include "rct/experiment/tuner_settings.hpp"
#include "rct/experiment/tuning.hpp"
#include "rct/file_formats.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/params/parameter_text.hpp"
#include "rct/robot/arm_terms.hpp"
#include "rct/robot_file/robot_file.hpp"
#include "rct/signals/training_signal.hpp"
#include "rct/sim/integrator_method.hpp"
#include "rct/sweep/sweep_store.hpp"

namespace py = pybind11;

namespace rct::python {

namespace {

using Params = std::vector<std::pair<std::string, std::string>>;

// A configuration from an optional config file, then (key, text) pairs in order, validated: the
// same path as `rct run --config FILE --set key=value ...`.
RunConfig make_config(const Params& params, const std::optional<std::string>& config_file) {
  RunConfig cfg;
  if (config_file) apply_assignments(cfg, read_toml_assignments(*config_file));
  std::vector<Assignment> sets;
  for (const auto& [key, value] : params) sets.push_back({key, value, "params"});
  apply_assignments(cfg, sets);
  validate(cfg);
  return cfg;
}

py::object typed(const std::string& text) {
  const TypedText t = typed_text(text);
  switch (t.kind) {
    case TypedText::kBool:
      return py::bool_(text == "true");
    case TypedText::kWhole:
      return py::int_(static_cast<long long>(t.numbers[0]));
    case TypedText::kNumber:
      return py::float_(t.numbers[0]);
    case TypedText::kNumbers:
      return py::tuple(py::cast(t.numbers));
    case TypedText::kText:
      break;
  }
  return py::str(text);
}

// A parameter's value as Python holds it: a three-valued key always a 3-tuple of floats, a
// per-joint key a tuple of one float per joint of the arm (one number filling them all), or the
// word its row takes instead of numbers (pid.ki's "auto").
py::object typed_parameter(const ParameterRow<RunConfig>& row, const RunConfig& cfg) {
  const std::string text = row.get(cfg);
  if (row.per_joint && typed_text(text).kind != TypedText::kText) {
    const JointVec v = parse_joint_values(text, cfg.joints());
    return py::tuple(py::cast(std::vector<double>(v.data(), v.data() + v.size())));
  }
  if (row.width == 3 && typed_text(text).kind != TypedText::kText) {
    const auto v = parse_triple(text);
    return py::make_tuple(v[0], v[1], v[2]);
  }
  return typed(text);
}

// Collects every sample of a run in memory, in timeseries_columns' layout: the state's columns,
// then a network's outputs (nn_1 ...) or a Python compensator's (phi_a_1 ... phi_tau_N). Each
// column is one vector, reserved for the whole run and handed to numpy as it is (no copy): a run
// takes 8 bytes per value once.
class SeriesCollector final : public SampleObserver {
 public:
  SeriesCollector(const RunConfig& cfg, bool python)
      : outputs_(python ? 4 * cfg.joints() : timeseries_network_outputs(cfg)),
        names_(timeseries_columns(cfg.joints(), python ? 0 : outputs_)) {
    if (python)
      for (std::string& c : compensation_columns(cfg.joints())) names_.push_back(std::move(c));
    const long samples = std::lround(cfg.task.period_s / cfg.sample_time_s) * cfg.cycles + 1;
    columns_.resize(names_.size());
    for (std::vector<double>& c : columns_) c.reserve(std::size_t(std::max(samples, 1L)));
  }
  void on_sample(const SampleRecord& r) override {
    row_.clear();
    append_timeseries_values(r, outputs_, row_);
    for (std::size_t c = 0; c < columns_.size(); ++c) columns_[c].push_back(row_[c]);
  }
  /// The columns as numpy arrays that own the collected vectors (the collector is empty after).
  py::dict take_arrays() {
    py::dict out;
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      auto* owned = new std::vector<double>(std::move(columns_[c]));
      const py::capsule free_it(owned,
                                [](void* v) { delete static_cast<std::vector<double>*>(v); });
      out[py::str(names_[c])] =
          py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(), free_it);
    }
    return out;
  }

 private:
  int outputs_;  // before names_, which is made from it
  std::vector<std::string> names_;
  std::vector<double> row_;  // one sample's, reused
  std::vector<std::vector<double>> columns_;
};

// What Python gets back from one run: the row `rct run --out` writes, split into measures and
// typed parameters, the per-cycle measures, and the time series when collected.
py::dict result_dict(const RunConfig& cfg, const RunResult& r, SeriesCollector* series) {
  const std::vector<std::string> columns = metrics_columns();
  const std::vector<std::string> values = metrics_values(cfg, r);
  py::dict measures, parameters;
  const std::size_t first_key = columns.size() - parameter_specs().size();
  for (std::size_t i = 0; i < first_key; ++i) {
    const std::string& c = columns[i];
    if (c == "status")
      measures[py::str(c)] = values[i];
    else if (values[i].empty())  // a measure that does not apply (diverged_at_s of a stable run)
      measures[py::str(c)] = py::none();
    else if (c == "samples" || c == "rhs_evaluations")
      measures[py::str(c)] = py::int_(std::stoll(values[i]));
    else
      measures[py::str(c)] = std::strtod(values[i].c_str(), nullptr);
  }
  for (const ParameterRow<RunConfig>& row : parameter_rows())
    parameters[py::str(row.key)] = typed_parameter(row, cfg);
  std::vector<double> ep, ev;
  cycle_measures(cfg, r, ep, ev);
  py::dict out;
  out["measures"] = measures;
  out["parameters"] = parameters;
  out["message"] = r.message;
  out["cycle_Ep"] = ep;
  out["cycle_Ev"] = ev;
  out["timeseries"] = series ? py::object(series->take_arrays()) : py::object(py::none());
  return out;
}

// Runs f(cancel) on a worker thread without the GIL while this thread watches for Ctrl-C: on a
// signal the runs stop (CancelScope) and the signal's exception (KeyboardInterrupt) is raised.
template <class F>
auto interruptible(F&& f) -> decltype(f(std::declval<const std::atomic<bool>&>())) {
  std::atomic<bool> cancel{false};
  bool interrupted = false;
  auto done = std::async(std::launch::async, [&] {
    const CancelScope scope(&cancel);
    return f(cancel);
  });
  {
    const py::gil_scoped_release nogil;
    while (done.wait_for(std::chrono::milliseconds(20)) != std::future_status::ready) {
      if (interrupted) continue;
      const py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {  // the handler's exception stays set until raised below
        interrupted = true;
        cancel = true;
      }
    }
  }
  if (interrupted) {
    try {
      (void)done.get();
    } catch (...) {  // the cancelled run's own exception: the interrupt is the news
    }
    throw py::error_already_set();
  }
  return done.get();
}

py::dict run(const Params& params, const std::optional<std::string>& config, bool timeseries,
             const py::object& compensator) {
  const RunConfig cfg = make_config(params, config);
  const bool python = !compensator.is_none();
  std::optional<SeriesCollector> series;
  if (timeseries) series.emplace(cfg, python);
  SampleObserver* obs = series ? &*series : nullptr;
  const RunResult r =
      python ? run_python(cfg, compensator, obs)
             : interruptible([&](const std::atomic<bool>&) { return run_closed_loop(cfg, obs); });
  return result_dict(cfg, r, series ? &*series : nullptr);
}

py::list run_many(const std::vector<Params>& runs, const std::optional<std::string>& config,
                  int jobs) {
  if (jobs < 1) throw py::value_error("jobs: must be at least 1");
  std::vector<RunConfig> cfgs;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    try {
      cfgs.push_back(make_config(runs[i], config));
    } catch (const ConfigError& e) {
      throw ConfigError("run " + std::to_string(i) + ": " + e.what());
    }
  }
  std::vector<RunResult> results(cfgs.size());
  interruptible([&](const std::atomic<bool>& cancel) {
    run_jobs(
        cfgs.size(), jobs,
        [&](std::size_t i) {
          const CancelScope scope(&cancel);  // the pool's threads are not the caller's
          results[i] = run_closed_loop(cfgs[i]);
        },
        &cancel);
    return 0;
  });
  py::list out;
  for (std::size_t i = 0; i < cfgs.size(); ++i)
    out.append(result_dict(cfgs[i], results[i], nullptr));
  return out;
}

TunerParams tuner_of(const py::dict& d);

// The rows `rct sweep` and `rct merge` write for these runs: the header, then one row per
// distinct run id, sorted by id, each the CLI's own (sweep_csv_row). A run marked tuned has its
// scheme's learning gain tuned first, as `learning.eta = "tuned"` in a sweep file does.
std::string sweep_csv(const std::vector<Params>& runs, const std::vector<bool>& tuned,
                      const std::optional<std::string>& config, const py::dict& tuner,
                      std::optional<double> log10_lo, std::optional<double> log10_hi, int jobs) {
  if (jobs < 1) throw py::value_error("jobs: must be at least 1");
  TunerParams p = tuner_of(tuner);
  if (log10_lo) p.log10_lo = *log10_lo;
  if (log10_hi) p.log10_hi = *log10_hi;
  validate(p);
  std::map<std::string, SweepRun> plan;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SweepRun r;
    try {
      r.config = make_config(runs[i], config);
    } catch (const ConfigError& e) {
      throw ConfigError("run " + std::to_string(i) + ": " + e.what());
    }
    r.tuned = tuned.at(i) && scheme_learning_gain(r.config.scheme).has_value();
    r.id = run_id(r.config, r.tuned, p);
    plan.emplace(r.id, std::move(r));  // identical runs run once, as in a sweep
  }
  std::vector<const SweepRun*> todo;
  for (const auto& [id, r] : plan) todo.push_back(&r);
  std::vector<std::string> rows(todo.size());
  interruptible([&](const std::atomic<bool>& cancel) {
    run_jobs(
        todo.size(), jobs,
        [&](std::size_t i) {
          const CancelScope scope(&cancel);
          const RowRun row = run_row({todo[i]->config, todo[i]->tuned, std::nullopt}, p);
          rows[i] =
              sweep_csv_row(*todo[i], row.config, row.run, row.tune ? row.tune->evaluations : 0);
        },
        &cancel);
    return 0;
  });
  std::string out = sweep_csv_header();
  for (const std::string& r : rows) out += r;
  return out;
}

// The settings a `tuner=` dict takes: the [tuner] table's (tuner_settings.hpp) but its interval,
// which lo and hi give.
TunerParams tuner_of(const py::dict& d) {
  TunerParams p;
  std::string names;
  for (const TunerSetting& s : tuner_settings())
    if (s.role != TunerSetting::Role::kInterval) names += (names.empty() ? "" : ", ") + s.row.key;
  for (const auto& [k, v] : d) {
    const std::string key = py::str(k);
    const TunerSetting* s = find_tuner_setting(key);
    if (!s || s->role == TunerSetting::Role::kInterval)
      throw py::value_error("tuner: unknown setting '" + key + "' (" + names + ")");
    // A value of the setting's kind, as its text: a name from a str; a count from any integer
    // (numpy's too, through __index__), never a bool, float or str; a number from either.
    std::optional<std::string> text;
    try {
      if (s->kind == TunerSetting::Kind::kName) {
        if (py::isinstance<py::str>(v)) text = v.cast<std::string>();
      } else if (!py::isinstance<py::bool_>(v) && !py::isinstance<py::str>(v)) {
        if (!py::isinstance<py::float_>(v) && py::hasattr(v, "__index__"))
          text = std::to_string(v.attr("__index__")().cast<long long>());
        else if (s->kind == TunerSetting::Kind::kNumber)
          text = format_double(v.cast<double>());
      }
    } catch (const py::error_already_set&) {
    } catch (const py::cast_error&) {
    }
    if (!text)
      throw py::type_error("tuner." + key + ": " + std::string(py::repr(v)) +
                           " is not a value of the right kind: " + s->expected);
    try {
      set_tuner_setting(p, key, *text);
    } catch (const std::invalid_argument& e) {
      throw py::value_error("tuner." + key + ": " + std::string(py::repr(v)) + ": " + e.what());
    }
  }
  return p;
}

py::list trace_list(const TuneResult& t) {
  py::list out;
  for (const TuneEvaluation& e : t.trace) {
    py::dict d;
    d["value"] = e.value;
    d["objective"] = e.objective;
    d["score"] = e.score;
    d["diverged"] = e.diverged;
    d["diverged_at_s"] = e.diverged_at_s;
    d["guard"] = e.guard;
    out.append(d);
  }
  return out;
}

py::dict tune_summary(const TuneResult& t, const std::string& key, const std::string& scale) {
  py::dict d;
  d["key"] = key;
  d["found"] = t.found;
  d["scale"] = scale;
  d["value"] = t.found ? py::object(py::float_(t.best.value)) : py::object(py::none());
  d["objective"] = t.best.objective;
  d["evaluations"] = t.evaluations;
  d["edge"] = t.edge_value;
  d["on_bound"] = t.on_bound;
  d["trace"] = trace_list(t);
  return d;
}

// A linear axis over more than a decade and a half leaves the lowest decade almost no candidates
// (a user's choice, but rarely the intended one): said once, as a Python warning.
void warn_if_wide_linear(const TunerParams& p, const Log10Interval& in) {
  if (p.scale == "linear" && in.hi - in.lo > 1.5 &&
      PyErr_WarnEx(PyExc_UserWarning,
                   ("tuner scale \"linear\" over " + format_double(in.hi - in.lo) +
                    " decades: the lowest of them gets few candidates (the log axis spaces them "
                    "evenly per decade)")
                       .c_str(),
                   1) != 0)
    throw py::error_already_set();
}

// Tunes the scheme's own learning gain, as `rct tune`; lo/hi bound log10 of it.
py::dict tune(const Params& params, const std::optional<std::string>& config, const py::dict& tuner,
              std::optional<double> lo, std::optional<double> hi) {
  const RunConfig cfg = make_config(params, config);
  const std::optional<LearningGain> gain = tuned_gain(cfg);
  if (!gain)
    throw py::value_error("scheme " + cfg.scheme + " has no learning gain: nothing to tune");
  TunerParams p = tuner_of(tuner);
  Log10Interval in = search_interval(p, *gain);
  if (lo) in.lo = *lo;
  if (hi) in.hi = *hi;
  if (gain->key == "learning.eta")
    p.log10_lo = in.lo, p.log10_hi = in.hi;
  else
    p.bounds[gain->key] = {in.lo, in.hi};
  validate(p);
  warn_if_wide_linear(p, in);
  const auto [t, best, r] = interruptible([&](const std::atomic<bool>&) {
    const TuneResult t = tune_config(cfg, p);
    RunConfig best = cfg;
    apply_tuned(best, t, p);
    return std::tuple{t, best, run_closed_loop(best)};
  });
  py::dict out = tune_summary(t, gain->key, p.scale);
  out["result"] = result_dict(best, r, nullptr);
  return out;
}

// Tunes attribute `attribute` of the Python compensators `factory()` makes, on log10 in [lo, hi].
py::dict tune_python(const Params& params, const std::optional<std::string>& config,
                     const py::dict& tuner, const py::object& factory, const std::string& attribute,
                     double lo, double hi) {
  const RunConfig cfg = make_config(params, config);
  TunerParams p = tuner_of(tuner);
  p.log10_lo = lo, p.log10_hi = hi;
  validate(p);
  warn_if_wide_linear(p, {lo, hi});
  if (p.guarded())
    throw py::value_error(
        "tuner: the stability guard (guard_cycles, guard_margin, "
        "guard_ev_factor) tunes the C++ schemes only");
  if (!py::hasattr(factory(), attribute.c_str()))
    throw py::attribute_error("the compensator has no attribute '" + attribute + "' to tune");
  const auto at = [&](double value) {
    py::object c = factory();
    py::setattr(c, attribute.c_str(), py::float_(value));
    return c;
  };
  // Each candidate's run is kept, so the result at the best is the run the tuner scored (a Python
  // compensator need not be deterministic) and is not run again.
  std::map<double, RunResult> runs;
  const GainObjective f = [&](double value) {
    const RunResult& r =
        runs.insert_or_assign(value, run_python(cfg, at(value), nullptr)).first->second;
    return evaluation_of(value, cfg, r, p.objective);
  };
  const TuneResult t = tune_gain(f, p, {lo, hi}, cfg.task.period_s * cfg.cycles);
  py::dict out = tune_summary(t, attribute, p.scale);
  const double best = t.found ? t.best.value : std::pow(10.0, lo);
  const auto kept = runs.find(best);
  out["result"] = result_dict(
      cfg, kept != runs.end() ? kept->second : run_python(cfg, at(best), nullptr), nullptr);
  return out;
}

py::list parameters() {
  const RunConfig defaults;
  py::list out;
  for (const ParameterRow<RunConfig>& r : parameter_rows()) {
    py::dict d;
    d["key"] = r.key;
    d["description"] = r.description;
    d["default"] = typed_parameter(r, defaults);
    d["default_text"] = r.get(defaults);
    d["choices"] = r.choices;
    d["width"] = r.width;
    d["per_joint"] = r.per_joint;
    out.append(d);
  }
  return out;
}

template <class R>
py::list registry_list(const R& registry) {
  py::list out;
  for (const auto* e : registry.entries()) out.append(py::make_tuple(e->name, e->description));
  return out;
}

// A 1-D array of finite numbers of any length (the arm says how many it takes).
Eigen::VectorXd joint_values(const py::handle& v, const std::string& what) {
  py::array_t<double> a;
  try {
    a = py::array_t<double, py::array::forcecast>(py::reinterpret_borrow<py::object>(v));
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_Exception)) throw;  // KeyboardInterrupt, SystemExit: not a bad value
    throw py::value_error(what + ": not an array of numbers");
  }
  if (a.ndim() != 1) throw py::value_error(what + ": expected one number per joint");
  Eigen::VectorXd out(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    out[i] = a.at(i);
    if (!std::isfinite(out[i]))
      throw py::value_error(what + ": joint " + std::to_string(i + 1) + " is not finite");
  }
  return out;
}

py::dict model(const py::object& q, const py::object& qd, bool motor_inertia, bool friction,
               const std::string& robot) {
  const ArmDescription arm = robot_description(robot);
  const Eigen::VectorXd qv = joint_values(q, "q");
  const Eigen::VectorXd qdv =
      qd.is_none() ? Eigen::VectorXd(Eigen::VectorXd::Zero(arm.joints())) : joint_values(qd, "qd");
  ArmTerms t;
  try {
    t = arm_terms(arm, qv, qdv, motor_inertia, friction);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  py::dict d;
  d["D"] = t.D;
  d["Cqd"] = t.Cqd;
  d["G"] = t.G;
  d["F"] = t.F;
  d["x"] = t.x;
  return d;
}

}  // namespace

PYBIND11_MODULE(_rct, m) {
  m.doc() = "rct-bench's C++ core (use the `rct` package, not this module)";
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<RunCancelled>(m, "RunCancelled", PyExc_RuntimeError);

  py::class_<Sample>(m, "Sample", "What a compensator sees at sample k (t = k T): copies")
      .def_readonly("k", &Sample::k, "the sample index, from 0 at t = 0 (cycles run on)")
      .def_readonly("t", &Sample::t, "the time of the sample, k T [s]")
      .def_readonly("T", &Sample::T, "the sampling time [s]")
      .def_readonly("period", &Sample::period, "the path's period P, one cycle [s]")
      .def_readonly("k_cycle", &Sample::k_cycle,
                    "the sample's index within its cycle, 0 to P/T - 1 (k mod P/T)")
      .def_readonly("q_des", &Sample::q_des, "the reference's joint angles q_d [rad]")
      .def_readonly("qdot_des", &Sample::qdot_des, "the reference's joint velocities [rad/s]")
      .def_readonly("qddot_des", &Sample::qddot_des,
                    "the reference's joint accelerations [rad/s^2]")
      .def_readonly("q", &Sample::q, "the measured joint angles [rad] (after the sensing model)")
      .def_readonly("qdot", &Sample::qdot,
                    "the measured (or estimated, sensing.velocity) joint velocities [rad/s]")
      .def_readonly("e", &Sample::e, "the position error q_d - q of the measurements [rad]")
      .def_readonly("edot", &Sample::edot, "the velocity error [rad/s]")
      .def_readonly("eddot", &Sample::eddot,
                    "the acceleration error (sensing.acceleration; by default the paper's finite "
                    "difference of the measured velocity) [rad/s^2]")
      .def_readonly("kp", &Sample::kp, "the position gains K_P, one per joint [1/s^2]")
      .def_readonly("kd", &Sample::kd, "the velocity gains K_D, one per joint [1/s]")
      .def_readonly("D_hat", &Sample::D_hat,
                    "the nominal model's inertia matrix D^(q) at the measured q, N x N [kg m^2]")
      .def_readonly("h_hat", &Sample::h_hat,
                    "the nominal model's Coriolis, centrifugal and gravity torque h^(q, qdot) = "
                    "C^ qdot + G^ at the measured state [N m]")
      .def_readonly("f_hat", &Sample::f_hat,
                    "the nominal model's friction f^(qdot) at the measured qdot (zeros unless "
                    "model_error.friction_modelled) [N m]; the law is tau = D_hat u + h_hat + "
                    "f_hat + phi_tau")
      .def_readonly("tau_applied", &Sample::tau_applied,
                    "the torque applied over the previous sample, after the actuator's delay "
                    "and saturation (zeros at k = 0) [N m]; at a reset, the motion's before it")
      .def_readonly("reset", &Sample::reset,
                    "True in compensate at a sample where the arm was just put back at its start "
                    "state (sim.reset_each_cycle): q, qdot and e measure the start state, eddot is "
                    "zero, tau_applied is the torque of the motion before the reset (learn saw "
                    "the same sample before the reset, reset False, as the time series records "
                    "it)")
      .def("__repr__",
           [](const Sample& s) { return "<rct.Sample k=" + std::to_string(s.k) + ">"; });

  m.def("version", [] { return version_line(); });
  m.def("parameters", &parameters);
  m.def("schemes", [] { return registry_list(schemes()); });
  m.def("signals", [] { return registry_list(training_signals()); });
  m.def("integrators", [] { return registry_list(integrator_methods()); });
  m.def("file_formats", [] {
    py::list out;
    for (const FileFormat& f : file_formats()) {
      py::list tables;
      for (const TomlFormatDoc& t : f.tables) {
        py::list keys;
        for (const TomlFieldDoc& k : t.fields)
          keys.append(py::make_tuple(k.key, k.takes, k.meaning, k.required));
        tables.append(py::make_tuple(t.table, t.about, keys));
      }
      out.append(py::make_tuple(f.name, tables));
    }
    return out;
  });
  m.def("model", &model);
  m.def("robot_joints", [](const std::string& robot) {
    try {
      return robot_description(robot).joints();
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
  });
  m.def("run", &run);
  m.def("run_many", &run_many);
  m.def("tune", &tune);
  m.def("tune_python", &tune_python);
  m.def("sweep_csv", &sweep_csv);
  m.def("current_column_name", &current_column_name);
  // A Compensation's field: its shape checked here, a non-finite value left for the run to end
  // as diverged at its sample (PyCompensator::non_finite).
  m.def("validate_joint_vector", [](const py::object& v, const std::string& what) {
    return joint_vector(v, what, 0, false);
  });
}

}  // namespace rct::python
