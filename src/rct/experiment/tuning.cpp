#include "rct/experiment/tuning.hpp"

#include <stdexcept>

#include "rct/io/atomic_file.hpp"

namespace rct {

double measure(const RunConfig& cfg, const RunResult& r, const std::string& name) {
  if (r.diverged) return std::nan("");
  if (name == "Ep") return r.metrics.position.reading(cfg.reading);
  if (name == "Ev") return r.metrics.velocity.reading(cfg.reading);
  if (name == "Ec") return r.metrics.cartesian.reading(cfg.reading);
  throw std::invalid_argument("tuner objective '" + name + "' is not one of: Ep, Ev, Ec");
}

TuneResult tune_config(const RunConfig& cfg, const TunerParams& p) {
  measure(cfg, RunResult{}, p.objective);  // validates the objective's name up front
  const double run_length = cfg.task.period_s * cfg.cycles;
  return tune_eta(
      [&cfg, &p](double eta) {
        RunConfig c = cfg;
        c.eta = eta;
        const RunResult r = run_closed_loop(c);
        TuneEvaluation e;
        e.eta = eta;
        e.diverged = r.diverged;
        e.diverged_at_s = r.diverged_at_s;
        e.objective = measure(c, r, p.objective);
        return e;
      },
      p, run_length);
}

std::string trace_csv(const TuneResult& r) {
  std::string s = "eta,objective,score,diverged,diverged_at_s\n";
  for (const TuneEvaluation& e : r.trace) {
    s += format_double(e.eta) + "," + format_double(e.objective) + "," + format_double(e.score) +
         "," + (e.diverged ? "true" : "false") + "," +
         (e.diverged ? format_double(e.diverged_at_s) : std::string()) + "\n";
  }
  return s;
}

double expected_cost(const RunConfig& cfg, bool tuned, const TunerParams& p) {
  const double samples = cfg.task.period_s * cfg.cycles / cfg.sample_time_s;
  return samples * (tuned ? double(p.global_evals + p.local_evals) + 1.0 : 1.0);
}

}  // namespace rct
