#include "rct/calibrate/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "rct/batch/job_pool.hpp"
#include "rct/config/parameters.hpp"
#include "rct/experiment/row_run.hpp"
#include "rct/experiment/run_id.hpp"
#include "rct/io/number_text.hpp"
#include "rct/metrics/quantile.hpp"

namespace rct::calibrate_detail {

double median_of(const std::vector<double>& v) { return quantile(v, 0.5); }

double iqr_of(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double hi = quantile(v, 0.75), lo = quantile(v, 0.25);
  if (std::isinf(hi) && std::isinf(lo)) return 0.0;  // both quartiles diverged: no spread
  return std::isinf(hi) ? std::nan("") : hi - lo;    // unknown: a quartile diverged
}

RunConfig Evaluator::config_at(const TargetCell& cell,
                               const std::vector<std::string>& values) const {
  RunConfig cfg = spec.plan.configs[cell.config].config;
  for (std::size_t i = 0; i < spec.free.size(); ++i) {
    if (spec.free[i].experiment_key) continue;  // not a run parameter: see eta_scale
    try {
      set_parameter(cfg, spec.free[i].key, values[i]);
      validate(cfg);
    } catch (const ConfigError& e) {
      throw ConfigError(spec.source + ": free." + spec.free[i].key + " = " + values[i] + ": " +
                        e.what());
    }
  }
  return cfg;
}

double Evaluator::eta_scale(const std::vector<std::string>& values) const {
  for (std::size_t i = 0; i < spec.free.size(); ++i)
    if (spec.free[i].experiment_key) return parse_finite(values[i]);
  return spec.plan.paper_eta_scale;
}

// A row whose run draws from a seed runs at `seeds` of them (as reproduce's claim seeds); any
// other row once.
int Evaluator::seeds_of(const TargetCell& cell, const std::vector<std::string>& values) const {
  return draws_from_seed(config_at(cell, values)) ? spec.seeds : 1;
}

// A row at seed offset `seed`: its gain tuned, or (a network row) at the target's eta at the
// free scale.
Evaluator::SeedRun Evaluator::run_seed(const TargetCell& cell,
                                       const std::vector<std::string>& values, int seed) const {
  if (stop && stop->load()) throw RunCancelled();
  std::optional<CancelScope> cancel;  // the runs in flight stop too, within 256 samples
  if (stop) cancel.emplace(stop);
  const TableConfig& row = spec.plan.configs[cell.config];
  RowJob job{at_seed(config_at(cell, values), seed),
             spec.gain_tuned && row.learning_gain.has_value(), std::nullopt};
  if (!job.tuned && row.network)
    job.config =
        at_paper_gain(job.config, {eta_scale(values) * *cell.target.eta, cell.target.alpha});
  const std::string id = journal ? run_id(job.config, job.tuned, spec.plan.tuner) : "";
  if (journal)
    if (const std::optional<JournalEntry> e = journal->find(id)) {
      simulations += e->simulations;
      return {e->ep, e->ev, e->ec, e->diverged, e->diverged_fraction};
    }
  const RowRun r = run_row(job, spec.plan.tuner);
  simulations += r.simulations;
  const RunConfig& cfg = r.config;
  SeedRun out{measure(cfg, r.run, "Ep"), measure(cfg, r.run, "Ev"), measure(cfg, r.run, "Ec"),
              r.run.diverged};
  const double length = cfg.task.period_s * cfg.cycles;
  out.diverged_fraction = r.run.diverged ? std::clamp(r.run.diverged_at_s / length, 0.0, 1.0) : 1.0;
  if (journal)
    journal->record(
        id, {out.ep, out.ev, out.ec, out.diverged, out.diverged_fraction, long(r.simulations)});
  return out;
}

std::vector<std::vector<Evaluator::SeedRun>> Evaluator::run_all(
    const std::vector<TargetCell>& cells, const std::vector<std::string>& values, int jobs) const {
  std::vector<std::vector<SeedRun>> runs(cells.size());
  std::vector<std::pair<std::size_t, int>> work;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int seeds = seeds_of(cells[i], values);
    runs[i].resize(std::size_t(seeds));
    for (int k = 0; k < seeds; ++k) work.emplace_back(i, k);
  }
  run_jobs(work.size(), jobs, [&](std::size_t w) {
    runs[work[w].first][std::size_t(work[w].second)] =
        run_seed(cells[work[w].first], values, work[w].second);
  });
  return runs;
}

double Evaluator::log_ratio(const SeedRun& r, const TargetCell& t, const std::string& m) const {
  const double ours = r.value(m);
  if (r.diverged || !std::isfinite(ours) || !(ours > 0))
    // Finite, beyond any plausible miss, and larger the earlier the run diverged.
    return spec.search.diverged_log_ratio + (1.0 - r.diverged_fraction);
  return std::log10(ours / measure_value(t.target, m));
}

CellMeasures Evaluator::aggregate(const std::vector<SeedRun>& runs) {
  CellMeasures c;
  c.seeds = int(runs.size());
  std::vector<double> lg[3];
  for (const SeedRun& r : runs) {
    c.diverged_seeds += r.diverged ? 1 : 0;
    const double v[3] = {r.ep, r.ev, r.ec};
    for (int k = 0; k < 3; ++k)
      lg[k].push_back(r.diverged || !(v[k] > 0) ? INFINITY : std::log10(v[k]));
  }
  double* value[3] = {&c.ep, &c.ev, &c.ec};
  double* iqr[3] = {&c.ep_iqr, &c.ev_iqr, &c.ec_iqr};
  for (int k = 0; k < 3; ++k) {
    const double m = median_of(lg[k]);
    c.diverged = c.diverged || !std::isfinite(m);
    *value[k] = std::isfinite(m) ? std::pow(10.0, m) : std::nan("");
    *iqr[k] = iqr_of(lg[k]);
  }
  return c;
}

double Evaluator::objective_of(const std::vector<double>& lr) const {
  double sum = 0.0, weights = 0.0;
  std::size_t c = 0;
  for (const TargetCell& t : spec.targets)
    for (std::size_t k = 0; k < t.measures.size(); ++k, ++c) {
      sum += t.weight * lr[c] * lr[c];
      weights += t.weight;
    }
  return std::sqrt(sum / weights);
}

std::vector<double> Evaluator::weighted_residuals(const CalibrationPoint& p) const {
  double weights = 0.0;
  for (const TargetCell& t : spec.targets) weights += t.weight * double(t.measures.size());
  std::vector<double> out;
  std::size_t c = 0;
  for (const TargetCell& t : spec.targets)
    for (std::size_t k = 0; k < t.measures.size(); ++k, ++c)
      out.push_back(std::sqrt(t.weight / weights) * p.log_ratios[c]);
  return out;
}

// How far the objective can move with the seeds: the norm of the cells' seed IQRs, weighted
// as in the objective (|‖a‖ − ‖b‖| ≤ ‖a − b‖). 0 with one seed; a cell whose IQR is unknown (a
// diverged quartile) counts as the penalty.
double Evaluator::seed_noise(const CalibrationPoint& p) const {
  std::vector<double> iqr = p.log_ratio_iqr;
  for (double& v : iqr)
    if (!std::isfinite(v)) v = spec.search.diverged_log_ratio;
  return objective_of(iqr);
}

CalibrationPoint Evaluator::evaluate(const std::vector<std::string>& values, int cell_jobs,
                                     std::vector<CellMeasures>* rows) const {
  const std::vector<std::vector<SeedRun>> runs = run_all(spec.targets, values, cell_jobs);
  CalibrationPoint p;
  p.values = values;
  std::vector<std::vector<double>> per_seed(std::size_t(spec.seeds));
  bool any_seeded = false;
  for (std::size_t i = 0; i < spec.targets.size(); ++i) {
    const TargetCell& t = spec.targets[i];
    const CellMeasures agg = aggregate(runs[i]);
    any_seeded = any_seeded || runs[i].size() > 1;
    if (agg.diverged) ++p.diverged;
    for (const std::string& m : t.measures) {
      std::vector<double> lr;
      for (const SeedRun& r : runs[i]) lr.push_back(log_ratio(r, t, m));
      p.log_ratios.push_back(median_of(lr));
      p.log_ratio_iqr.push_back(iqr_of(lr));
      p.ours.push_back(agg.diverged ? std::nan("") : measure_value(agg, m));
      for (std::size_t k = 0; k < per_seed.size(); ++k)
        per_seed[k].push_back(lr[std::min(k, lr.size() - 1)]);
    }
  }
  p.objective = objective_of(p.log_ratios);
  if (any_seeded)
    for (const std::vector<double>& lr : per_seed) p.seed_objectives.push_back(objective_of(lr));
  if (rows) {
    rows->clear();
    for (const std::vector<SeedRun>& r : runs) rows->push_back(aggregate(r));
  }
  return p;
}

std::vector<CellMeasures> Evaluator::run_rows(const std::vector<TargetCell>& cells,
                                              const std::vector<std::string>& values,
                                              int jobs) const {
  std::vector<CellMeasures> out;
  for (const std::vector<SeedRun>& r : run_all(cells, values, jobs)) out.push_back(aggregate(r));
  return out;
}

}  // namespace rct::calibrate_detail
