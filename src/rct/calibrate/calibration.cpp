#include "rct/calibrate/calibration.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>

#include "rct/batch/job_pool.hpp"
#include "rct/calibrate/evaluator.hpp"
#include "rct/calibrate/local_search.hpp"
#include "rct/calibrate/profiles.hpp"
#include "rct/config/parameters.hpp"
#include "rct/config/run_identity.hpp"
#include "rct/io/number_text.hpp"

namespace rct {

namespace {

using namespace calibrate_detail;

// Discrete combinations (the first free parameter varies slowest), identical ones once: two
// combinations are the same when every target row's run identity is, the continuous parameters
// at the middle of their ranges.
Combinations enumerate_combinations(const CalibrationSpec& spec, const Evaluator& eval,
                                    const std::vector<std::size_t>& discrete,
                                    const std::vector<std::size_t>& continuous,
                                    const std::vector<std::string>& current) {
  Combinations out;
  std::size_t total = 1;
  for (const std::size_t d : discrete) total *= spec.free[d].values.size();
  std::map<std::string, std::size_t> seen;
  for (std::size_t c = 0; c < total; ++c) {
    std::vector<std::string> v = current;
    std::size_t rest = c;
    for (std::size_t k = discrete.size(); k-- > 0;) {
      const FreeParameter& f = spec.free[discrete[k]];
      v[discrete[k]] = f.values[rest % f.values.size()];
      rest /= f.values.size();
    }
    for (const std::size_t j : continuous) {  // identity at the middle of the continuous range
      const FreeParameter& f = spec.free[j];
      v[j] = format_double(f.from_axis(0.5 * (f.to_axis(f.lo) + f.to_axis(f.hi))));
    }
    std::string id;
    for (const TargetCell& t : spec.targets) id += run_identity(eval.config_at(t, v)) + "#";
    const auto [it, inserted] = seen.emplace(id, out.distinct.size());
    if (inserted) out.distinct.push_back(v);
    out.every.push_back(v);
    out.representative.push_back(it->second);
  }
  return out;
}

// Per distinct combination, the global pass and then the multi-start local refinement, `outer`
// combinations at a time with `cell_jobs` threads each; result.best is the best of them.
void search_combinations(const SearchContext& ctx, const Combinations& combos, int outer,
                         int cell_jobs, CalibrationResult& result) {
  const std::size_t n = combos.distinct.size();
  std::vector<std::vector<CalibrationPoint>> per_combo_points(n);
  std::vector<std::size_t> per_combo_best(n);
  result.combination_summaries.resize(n);
  run_jobs(n, outer, [&](std::size_t c) {
    LocalSearch s{.eval = ctx.eval,
                  .spec = ctx.spec,
                  .combination = c,
                  .values = combos.distinct[c],
                  .dims = ctx.continuous,
                  .cell_jobs = cell_jobs,
                  .on_point = ctx.on_point};
    result.combination_summaries[c] = s.run_combination();
    per_combo_points[c] = std::move(s.points);
    per_combo_best[c] = s.best;
  });
  for (std::size_t c = 0; c < n; ++c) {
    const CalibrationPoint& b = per_combo_points[c][per_combo_best[c]];
    if (c == 0 || b.objective < result.best.objective) result.best = b;
    for (const CalibrationPoint& p : per_combo_points[c]) result.evaluations.push_back(p);
  }
}

// Local identifiability: the weighted residuals' Jacobian on the unit box at the optimum.
Identifiability identifiability_at_best(const SearchContext& ctx, CalibrationResult& result) {
  const CalibrationSpec& spec = ctx.spec;
  const std::vector<std::size_t>& continuous = ctx.continuous;
  std::vector<double> u0;
  std::vector<std::string> names;
  for (const std::size_t d : continuous) {
    const FreeParameter& f = spec.free[d];
    const double lo = f.to_axis(f.lo), hi = f.to_axis(f.hi);
    u0.push_back((f.to_axis(parse_finite(result.best.values[d])) - lo) / (hi - lo));
    names.push_back(f.key);
  }
  const ResidualFunction residuals = [&](const std::vector<double>& u) {
    std::vector<std::string> v = result.best.values;
    for (std::size_t j = 0; j < continuous.size(); ++j) {
      const FreeParameter& f = spec.free[continuous[j]];
      const double lo = f.to_axis(f.lo), hi = f.to_axis(f.hi);
      v[continuous[j]] = format_double(f.from_axis(lo + u[j] * (hi - lo)));
    }
    CalibrationPoint p = v == result.best.values ? result.best : ctx.eval.evaluate(v, ctx.jobs);
    p.combination = result.best.combination;
    p.phase = "jacobian";
    if (v != result.best.values) {
      ctx.on_point(p);
      result.evaluations.push_back(p);
    }
    return ctx.eval.weighted_residuals(p);
  };
  return local_identifiability(residuals, u0, names, spec.search.jacobian_step, result.threshold);
}

}  // namespace

CalibrationResult calibrate(const CalibrationSpec& spec, int jobs,
                            const std::function<void(const CalibrationProgress&)>& progress,
                            CalibrationResume resume) {
  const auto clock_start = std::chrono::steady_clock::now();
  std::atomic<long> simulations{0};
  const Evaluator eval{spec, simulations, resume.journal, resume.stop};
  CalibrationResult result;
  for (const TargetCell& t : spec.targets) {
    const TableConfig& c = spec.plan.configs[t.config];
    for (const std::string& m : t.measures)
      result.cell_names.push_back(paper_key(c.table, c.gains, c.scheme, c.network ? c.signal : "") +
                                  ":" + m);
  }

  std::vector<std::size_t> discrete, continuous;
  for (std::size_t i = 0; i < spec.free.size(); ++i)
    (spec.free[i].discrete ? discrete : continuous).push_back(i);
  std::vector<std::string> current(spec.free.size());  // the experiment as it stands
  for (std::size_t i = 0; i < spec.free.size(); ++i)
    current[i] =
        spec.free[i].experiment_key
            ? format_double(spec.plan.paper_eta_scale)
            : get_parameter(spec.plan.configs[spec.targets[0].config].config, spec.free[i].key);
  const Combinations combos = enumerate_combinations(spec, eval, discrete, continuous, current);
  result.combinations = combos.every.size();
  result.distinct_combinations = combos.distinct.size();

  const CalibrationSearch& S = spec.search;
  const long per_combo =
      continuous.empty() ? 1 : S.global_evals + long(S.local_starts) * S.local_evals;
  const long profile_budget = long(continuous.size()) * S.profile_points * S.profile_combinations *
                              (continuous.size() > 1 ? S.profile_evals : 1);
  const long budget = 1 + long(combos.distinct.size()) * per_combo +
                      profile_budget * S.profile_rounds + 2 * long(continuous.size());
  std::atomic<long> evaluations{0};
  std::mutex report;
  double best_so_far = std::numeric_limits<double>::infinity();
  const std::function<void(const CalibrationPoint&)> on_point = [&](const CalibrationPoint& p) {
    ++evaluations;
    const std::lock_guard lock(report);
    best_so_far = std::min(best_so_far, p.objective);
    if (progress)
      progress(
          {evaluations.load(), budget, best_so_far,
           std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count()});
  };
  const SearchContext ctx{spec, eval, discrete, continuous, on_point, std::max(1, jobs)};

  const int outer =
      int(std::min<std::size_t>(combos.distinct.size(), std::size_t(std::max(1, jobs))));
  const int cell_jobs = std::max(1, jobs / std::max(1, outer));

  result.before = eval.evaluate(current, std::max(1, jobs), &result.targets_before);
  result.before.phase = "before";
  on_point(result.before);
  search_combinations(ctx, combos, outer, cell_jobs, result);
  const ProfileGrid grid = draw_profiles(ctx, result);
  result.profiles = profiles_of(ctx, combos, grid, result);
  result.identifiability = identifiability_at_best(ctx, result);

  // Every target and held-out row at the optimum, and the held-out rows before.
  const std::vector<std::string> best_values = result.best.values;
  result.targets_after = eval.run_rows(spec.targets, best_values, jobs);
  result.held_before = eval.run_rows(spec.held_out, current, jobs);
  result.held_after = eval.run_rows(spec.held_out, best_values, jobs);
  result.simulations = simulations.load();
  return result;
}

std::vector<Assignment> fitted_assignments(const CalibrationSpec& spec,
                                           const CalibrationResult& r) {
  std::vector<Assignment> out;
  for (std::size_t i = 0; i < spec.free.size(); ++i)
    out.push_back({spec.free[i].key, r.best.values[i], spec.source});
  return out;
}

}  // namespace rct
