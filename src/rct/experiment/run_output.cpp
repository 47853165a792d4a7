#include "rct/experiment/run_output.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "rct/config/parameters.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/io/number_text.hpp"
#include "rct/schemes/scheme.hpp"

namespace rct {

namespace {
const char* kMeasures[] = {"p", "v", "c"};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ',';
    s += v[i];
  }
  return s;
}

}  // namespace

std::vector<std::string> metrics_columns() {
  std::vector<std::string> c = {"Ep", "Ev", "Ec"};
  for (const char* m : kMeasures)
    for (const char* v : {"sum_sq", "sum_norm", "rms", "max"})
      c.push_back(std::string("E") + m + "_" + v);
  for (const char* s : {"status", "diverged_at_s", "samples", "rhs_evaluations", "wall_s"})
    c.emplace_back(s);
  for (const ParameterSpec& p : parameter_specs()) c.push_back(p.key);
  return c;
}

std::vector<std::string> metrics_values(const RunConfig& cfg, const RunResult& r) {
  const NormAccumulator* acc[] = {&r.metrics.position, &r.metrics.velocity, &r.metrics.cartesian};
  const double nan = std::nan("");
  std::vector<std::string> v;
  for (const NormAccumulator* a : acc)
    v.push_back(format_double(r.diverged ? nan : a->reading(cfg.reading)));
  for (const NormAccumulator* a : acc) {
    for (double x : {a->sum_squared(), a->sum(), a->rms(), a->max()})
      v.push_back(format_double(r.diverged ? nan : x));
  }
  v.push_back(r.diverged ? "diverged" : "ok");
  v.push_back(r.diverged ? format_double(r.diverged_at_s) : "");
  v.push_back(std::to_string(r.samples));
  v.push_back(std::to_string(r.rhs_evaluations));
  v.push_back(format_double(r.wall_s));
  for (const ParameterSpec& p : parameter_specs()) v.push_back(csv_cell(get_parameter(cfg, p.key)));
  return v;
}

std::string metrics_csv(const RunConfig& cfg, const RunResult& r) {
  return join(metrics_columns()) + "\n" + join(metrics_values(cfg, r)) + "\n";
}

std::string summary_line(const RunConfig& cfg, const RunResult& r) {
  std::ostringstream s;
  s << "scheme=" << cfg.scheme;
  if (scheme_has_network(cfg.scheme)) s << " signal=" << cfg.signal << " eta=" << cfg.eta;
  s << " gains=" << cfg.gains_set << " (KD=" << get_parameter(cfg, "gains.kd")
    << " KP=" << get_parameter(cfg, "gains.kp") << ")";
  if (r.diverged) {
    s << " status=diverged: " << r.message;
  } else {
    s.precision(6);
    s << " Ep=" << r.metrics.position.reading(cfg.reading)
      << " Ev=" << r.metrics.velocity.reading(cfg.reading)
      << " Ec=" << r.metrics.cartesian.reading(cfg.reading) << " (" << to_string(cfg.reading)
      << ") status=ok";
  }
  return s.str();
}

void cycle_measures(const RunConfig& cfg, const RunResult& r, std::vector<double>& ep,
                    std::vector<double>& ev) {
  ep.clear();
  ev.clear();
  for (std::size_t k = 0; k < r.cycle_position.size(); ++k) {
    // A diverged run's last cycle with samples is cut short: not a cycle's measure either.
    const bool cut =
        r.diverged && (k + 1 == r.cycle_position.size() || r.cycle_position[k + 1].count() == 0);
    const bool empty = cut || r.cycle_position[k].count() == 0;
    ep.push_back(empty ? std::nan("") : r.cycle_position[k].reading(cfg.reading));
    ev.push_back(empty ? std::nan("") : r.cycle_velocity[k].reading(cfg.reading));
  }
}

std::string current_column_name(const std::string& name) {
  // The learning gain is not always eta; "qd" read as q-dot beside the code's qd for q-dot.
  if (name == "eta_tuned") return "gain_tuned";
  for (const char* axis : {"x", "y", "z"})
    if (name == std::string(axis) + "d") return std::string(axis) + "_des";
  for (const auto& [was, now] : {std::pair{"qd_", "q_des_"}, std::pair{"qdotd_", "qdot_des_"}}) {
    const std::string w = was;
    if (name.size() > w.size() && name.compare(0, w.size(), w) == 0 &&
        name.find_first_not_of("0123456789", w.size()) == std::string::npos)
      return now + name.substr(w.size());
  }
  return name;
}

TimeseriesCsv::TimeseriesCsv(int joints, int network_outputs, int stride, AtomicFile* file)
    : outputs_(network_outputs), stride_(stride), file_(file) {
  if (stride < 1) throw std::invalid_argument("time series stride must be at least 1");
  text_ = join(timeseries_columns(joints, outputs_)) + "\n";
}

int timeseries_network_outputs(const RunConfig& cfg) {
  return network_outputs(*schemes().make(cfg.scheme), cfg.joints());
}

std::vector<std::string> timeseries_columns(int joints, int network_outputs) {
  std::vector<std::string> h = {"t"};
  for (const char* g : {"q_des_", "q_", "qdot_des_", "qdot_", "tau_", "tau_applied_"})
    for (int i = 1; i <= joints; ++i) h.push_back(g + std::to_string(i));
  for (const char* g : {"x_des", "y_des", "z_des", "x", "y", "z"}) h.emplace_back(g);
  for (int i = 1; i <= network_outputs; ++i) h.push_back("nn_" + std::to_string(i));
  return h;
}

void append_timeseries_values(const SampleRecord& r, int network_outputs,
                              std::vector<double>& out) {
  out.push_back(r.t_s);
  const auto add = [&out](const auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  };
  add(r.ref->q);
  add(r.q);
  add(r.ref->qd);
  add(r.qd);
  add(r.tau);
  add(r.tau_applied);
  add(*r.x_desired);
  add(r.x);
  if (r.network_output)
    add(*r.network_output);
  else
    out.insert(out.end(), std::size_t(network_outputs), std::nan(""));
}

void TimeseriesCsv::on_sample(const SampleRecord& r) {
  if (seen_++ % stride_ != 0) return;
  values_.clear();
  append_timeseries_values(r, outputs_, values_);
  std::string row;
  for (std::size_t i = 0; i < values_.size(); ++i) {
    if (i) row += ',';
    row += format_double(values_[i]);
  }
  text_ += row + "\n";
  if (file_ && text_.size() >= (std::size_t(1) << 20)) finish();
}

void TimeseriesCsv::finish() {
  if (!file_) return;
  file_->append(text_);
  text_.clear();
}

}  // namespace rct
