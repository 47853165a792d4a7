#include "rct/experiment/tuning.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "rct/config/parameters.hpp"
#include "rct/io/number_text.hpp"

namespace rct {

double measure(const RunConfig& cfg, const RunResult& r, const std::string& name) {
  if (r.diverged) return std::nan("");
  if (name == "Ep") return r.metrics.position.reading(cfg.reading);
  if (name == "Ev") return r.metrics.velocity.reading(cfg.reading);
  if (name == "Ec") return r.metrics.cartesian.reading(cfg.reading);
  throw std::invalid_argument("tuner objective '" + name + "' is not one of: Ep, Ev, Ec");
}

std::optional<LearningGain> tuned_gain(const RunConfig& cfg) {
  return scheme_learning_gain(cfg.scheme);
}

Log10Interval search_interval(const TunerParams& p, const LearningGain& g) {
  if (g.key == "learning.eta") return {p.log10_lo, p.log10_hi};
  if (const auto it = p.bounds.find(g.key); it != p.bounds.end())
    return {it->second.first, it->second.second};
  return {g.log10_lo, g.log10_hi};
}

void set_gain(RunConfig& cfg, const LearningGain& g, double value) {
  set_parameter(cfg, g.key, format_double(value));
}

double gain_value(const RunConfig& cfg, const LearningGain& g) {
  std::istringstream in(get_parameter(cfg, g.key));  // "a" or "a,b,c": the first joint's
  double v = std::nan("");
  // A word (pid.ki's auto) is no value: NaN, not the 0 a failed read leaves.
  if (!(in >> v)) return std::nan("");
  return v;
}

TuneEvaluation evaluation_of(double value, const RunConfig& cfg, const RunResult& r,
                             const std::string& objective) {
  TuneEvaluation e;
  e.value = value;
  e.diverged = r.diverged;
  e.diverged_at_s = r.diverged_at_s;
  e.objective = measure(cfg, r, objective);
  e.ev = measure(cfg, r, "Ev");
  return e;
}

TuneResult tune_config(const RunConfig& cfg, const TunerParams& p) {
  measure(cfg, RunResult{}, p.objective);  // validates the objective's name up front
  const std::optional<LearningGain> g = tuned_gain(cfg);
  if (!g) throw std::invalid_argument("scheme " + cfg.scheme + " has no learning gain to tune");
  const double run_length = cfg.task.period_s * cfg.cycles;
  // The configuration at one gain value, over `cycles` cycles: the search's run and the guard's.
  const auto run_at = [&cfg, &g](double value, int cycles) {
    RunConfig c = cfg;
    set_gain(c, *g, value);
    c.cycles = cycles;
    return std::pair{c, run_closed_loop(c)};
  };
  // The guard's E_v bound is relative to the uncompensated controller on the same configuration,
  // run once, when first needed.
  std::optional<double> uncompensated_ev;
  const GainGuard guard = [&](TuneEvaluation& e) {
    if (p.guard_ev_factor > 0) {
      if (!uncompensated_ev) {
        RunConfig u = cfg;
        u.scheme = "uncompensated";
        uncompensated_ev = measure(u, run_closed_loop(u), "Ev");
        ++e.guard_simulations;
      }
      if (!(e.ev <= p.guard_ev_factor * *uncompensated_ev)) {
        e.guard = "Ev";
        return;
      }
    }
    // Over the guard's horizon (the run's own when shorter): the candidate, then its margin.
    const auto diverges_at = [&](double value) -> std::optional<double> {
      const RunResult r = run_at(value, std::max(cfg.cycles, p.guard_cycles)).second;
      ++e.guard_simulations;
      return r.diverged ? std::optional(r.diverged_at_s) : std::nullopt;
    };
    if (p.guard_cycles > cfg.cycles) {
      if (const auto t = diverges_at(e.value)) {
        e.guard = "unstable";
        e.guard_diverged_at_s = *t;
        e.guard_unstable_value = e.value;
        return;
      }
    }
    if (p.guard_margin > 0) {
      const double above = e.value * std::pow(10.0, p.guard_margin);
      if (const auto t = diverges_at(above)) {
        e.guard = "margin";
        e.guard_diverged_at_s = *t;
        e.guard_unstable_value = above;
        return;
      }
    }
    e.guard = "ok";
  };
  return tune_gain(
      [&](double value) {
        const auto [c, r] = run_at(value, cfg.cycles);
        return evaluation_of(value, c, r, p.objective);
      },
      p, search_interval(p, *g), run_length, p.guarded() ? guard : GainGuard{});
}

void apply_tuned(RunConfig& cfg, const TuneResult& t, const TunerParams& p) {
  const std::optional<LearningGain> g = tuned_gain(cfg);
  if (!g) return;
  set_gain(cfg, *g, t.found ? t.best.value : std::pow(10.0, search_interval(p, *g).lo));
}

std::string trace_csv(const TuneResult& r) {
  // The guard's columns only where a guard was asked: traces of unguarded searches keep their
  // layout.
  bool guarded = false;
  for (const TuneEvaluation& e : r.trace) guarded = guarded || !e.guard.empty();
  std::string s = "value,objective,score,diverged,diverged_at_s";
  s += guarded ? ",guard,guard_diverged_at_s\n" : "\n";
  for (const TuneEvaluation& e : r.trace) {
    s += format_double(e.value) + "," + format_double(e.objective) + "," + format_double(e.score) +
         "," + (e.diverged ? "true" : "false") + "," +
         (e.diverged ? format_double(e.diverged_at_s) : std::string());
    if (guarded)
      s += "," + e.guard + "," +
           (e.guard == "unstable" || e.guard == "margin" ? format_double(e.guard_diverged_at_s)
                                                         : std::string());
    s += "\n";
  }
  return s;
}

double expected_cost(const RunConfig& cfg, bool tuned, const TunerParams& p) {
  const double samples = cfg.task.period_s * cfg.cycles / cfg.sample_time_s;
  double runs = tuned ? double(p.global_evals + p.local_evals) + 1.0 : 1.0;
  // The guard's long runs, each guard_cycles / cycles times as long: 7 to 25 a search on
  // experiments/baselines.toml (tuned_gains.csv's guard_simulations), about 15.
  if (tuned && p.guard_cycles > cfg.cycles) runs += 15.0 * p.guard_cycles / cfg.cycles;
  return samples * runs;
}

}  // namespace rct
