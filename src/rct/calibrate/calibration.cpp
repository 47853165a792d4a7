#include "rct/calibrate/calibration.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <nlopt.hpp>
#include <set>
#include <thread>

#include "rct/experiment/tuning.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"

namespace rct {

namespace {

// Runs fn(0..n-1) on up to `jobs` threads; fn writes only its own slot, so the outcome does not
// depend on the thread count.
void parallel_for(std::size_t n, int jobs, const std::function<void(std::size_t)>& fn) {
  const std::size_t threads = std::min<std::size_t>(n, std::size_t(std::max(1, jobs)));
  if (threads <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex m;
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < n;) {
        try {
          fn(i);
        } catch (...) {
          const std::lock_guard lock(m);
          if (!failure) failure = std::current_exception();
        }
      }
    });
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

// A configuration's identity for the integrator-independent settings: CVODE and ERKStep ignore
// substeps,
// the fixed-step methods ignore CVODE's tolerances, so combinations differing only there are one.
std::string canonical_identity(RunConfig cfg) {
  const IntegratorParams d;
  if (is_adaptive_method(cfg.integrator.method)) {
    cfg.integrator.substeps = d.substeps;
  } else {
    const IntegratorParams::Method m = cfg.integrator.method;
    const int sub = cfg.integrator.substeps;
    cfg.integrator = d;
    cfg.integrator.method = m;
    cfg.integrator.substeps = sub;
  }
  std::string s;
  for (const ParameterSpec& p : parameter_specs()) s += get_parameter(cfg, p.key) + "|";
  return s;
}

struct Evaluator {
  const CalibrationSpec& spec;
  std::atomic<long>& simulations;

  RunConfig config_at(const TargetCell& cell, const std::vector<std::string>& values) const {
    RunConfig cfg = spec.plan.configs[cell.config].config;
    for (std::size_t i = 0; i < spec.free.size(); ++i) {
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

  struct RowRun {
    CellMeasures m;
    double diverged_fraction = 1.0;  // t_div / run length
  };

  RowRun run_row(const TargetCell& cell, const std::vector<std::string>& values) const {
    RunConfig cfg = config_at(cell, values);
    const TableConfig& row = spec.plan.configs[cell.config];
    if (spec.eta_tuned && row.gain) {
      const TuneResult t = tune_config(cfg, spec.plan.tuner);
      simulations += t.evaluations;
      apply_tuned(cfg, t, spec.plan.tuner);
    } else if (row.network) {
      cfg.eta = *cell.target.eta;
      if (cell.target.alpha) cfg.alpha = *cell.target.alpha;
    }
    const RunResult r = run_closed_loop(cfg);
    ++simulations;
    RowRun out;
    out.m = {measure(cfg, r, "Ep"), measure(cfg, r, "Ev"), measure(cfg, r, "Ec"), r.diverged};
    const double length = cfg.task.period_s * cfg.cycles;
    out.diverged_fraction = r.diverged ? std::clamp(r.diverged_at_s / length, 0.0, 1.0) : 1.0;
    return out;
  }

  // The point's objective; rows filled with every target row's measures.
  CalibrationPoint evaluate(const std::vector<std::string>& values, int cell_jobs,
                            std::vector<CellMeasures>* rows = nullptr) const {
    std::vector<RowRun> runs(spec.targets.size());
    parallel_for(spec.targets.size(), cell_jobs,
                 [&](std::size_t i) { runs[i] = run_row(spec.targets[i], values); });
    CalibrationPoint p;
    p.values = values;
    double sum = 0.0, weights = 0.0;
    for (std::size_t i = 0; i < spec.targets.size(); ++i) {
      const TargetCell& t = spec.targets[i];
      if (runs[i].m.diverged) ++p.diverged;
      for (const std::string& m : t.measures) {
        const double ours = measure_value(runs[i].m, m);
        double lr;
        if (runs[i].m.diverged || !std::isfinite(ours) || !(ours > 0)) {
          // Finite, beyond any plausible miss, and larger the earlier the run diverged.
          lr = spec.search.diverged_log_ratio + (1.0 - runs[i].diverged_fraction);
          p.ours.push_back(std::nan(""));
        } else {
          lr = std::log10(ours / measure_value(t.target, m));
          p.ours.push_back(ours);
        }
        p.log_ratios.push_back(lr);
        sum += t.weight * lr * lr;
        weights += t.weight;
      }
    }
    p.objective = std::sqrt(sum / weights);
    if (rows) {
      rows->clear();
      for (const RowRun& r : runs) rows->push_back(r.m);
    }
    return p;
  }

  std::vector<CellMeasures> run_rows(const std::vector<TargetCell>& cells,
                                     const std::vector<std::string>& values, int jobs) const {
    std::vector<CellMeasures> out(cells.size());
    parallel_for(cells.size(), jobs, [&](std::size_t i) { out[i] = run_row(cells[i], values).m; });
    return out;
  }
};

nlopt::algorithm algorithm_named(const std::string& name) {
  return static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(name.c_str()));
}

// The NLopt search over the continuous parameters of one combination of discrete values.
struct CombinationSearch {
  const Evaluator& eval;
  const CalibrationSpec& spec;
  std::size_t combination;
  std::vector<std::string> values;  // discrete filled in; continuous overwritten per point
  std::vector<std::size_t> continuous;
  int cell_jobs;
  const std::function<void(const CalibrationPoint&)>& on_point;

  std::map<std::string, std::size_t> cache;  // DIRECT and BOBYQA revisit points
  std::vector<CalibrationPoint> points;
  std::size_t best = 0;
  std::string phase;

  double score(const std::vector<double>& x) {
    std::vector<std::string> v = values;
    for (std::size_t j = 0; j < continuous.size(); ++j)
      v[continuous[j]] = format_double(spec.free[continuous[j]].from_axis(x[j]));
    std::string key;
    for (const std::string& s : v) key += s + '\x1f';
    if (const auto it = cache.find(key); it != cache.end()) return points[it->second].objective;
    CalibrationPoint p = eval.evaluate(v, cell_jobs);
    p.combination = combination;
    p.phase = phase;
    cache.emplace(key, points.size());
    points.push_back(p);
    if (points.size() == 1 || p.objective < points[best].objective) best = points.size() - 1;
    on_point(p);
    return p.objective;
  }

  static double callback(const std::vector<double>& x, std::vector<double>&, void* data) {
    return static_cast<CombinationSearch*>(data)->score(x);
  }

  void optimise(const std::string& algorithm, int evals, std::vector<double> start, bool local) {
    if (evals <= 0) return;
    const std::size_t n = continuous.size();
    nlopt::opt opt(algorithm_named(algorithm), unsigned(n));
    std::vector<double> lo(n), hi(n), step(n), xtol(n);
    for (std::size_t j = 0; j < n; ++j) {
      const FreeParameter& f = spec.free[continuous[j]];
      lo[j] = f.to_axis(f.lo);
      hi[j] = f.to_axis(f.hi);
      step[j] = 0.1 * (hi[j] - lo[j]);
      xtol[j] = 1e-4 * (hi[j] - lo[j]);
      // Keep the local method's start strictly inside its bounds (BOBYQA's trust region).
      if (local) start[j] = std::clamp(start[j], lo[j] + xtol[j], hi[j] - xtol[j]);
    }
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(&CombinationSearch::callback, this);
    opt.set_maxeval(evals);
    opt.set_xtol_abs(xtol);
    if (local) opt.set_initial_step(step);
    double fx = 0.0;
    try {
      opt.optimize(start, fx);
    } catch (const nlopt::roundoff_limited&) {
    } catch (const nlopt::forced_stop&) {
    }
  }

  void run() {
    nlopt::srand(1);  // per thread: a stochastic algorithm stays repeatable
    if (continuous.empty()) {
      phase = "global";
      score({});
      return;
    }
    std::vector<double> mid;
    for (const std::size_t j : continuous) {
      const FreeParameter& f = spec.free[j];
      mid.push_back(0.5 * (f.to_axis(f.lo) + f.to_axis(f.hi)));
    }
    phase = "global";
    optimise(spec.search.global_algorithm, spec.search.global_evals, mid, false);
    std::vector<double> start = mid;
    if (!points.empty())
      for (std::size_t j = 0; j < continuous.size(); ++j)
        start[j] =
            spec.free[continuous[j]].to_axis(parse_finite(points[best].values[continuous[j]]));
    phase = "local";
    optimise(spec.search.local_algorithm, spec.search.local_evals, start, true);
  }
};

}  // namespace

CalibrationResult calibrate(const CalibrationSpec& spec, int jobs,
                            const std::function<void(const CalibrationProgress&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  std::atomic<long> simulations{0};
  const Evaluator eval{spec, simulations};
  CalibrationResult result;
  for (const TargetCell& t : spec.targets) {
    const TableConfig& c = spec.plan.configs[t.config];
    for (const std::string& m : t.measures)
      result.cell_names.push_back(paper_key(c.table, c.gains, c.scheme, c.network ? c.signal : "") +
                                  ":" + m);
  }

  // Discrete combinations (the first free parameter varies slowest), identical ones once.
  std::vector<std::size_t> discrete, continuous;
  for (std::size_t i = 0; i < spec.free.size(); ++i)
    (spec.free[i].discrete ? discrete : continuous).push_back(i);
  std::vector<std::string> current(spec.free.size());
  for (std::size_t i = 0; i < spec.free.size(); ++i)
    current[i] = get_parameter(spec.plan.configs[spec.targets[0].config].config, spec.free[i].key);
  std::vector<std::vector<std::string>> combos;
  std::size_t total = 1;
  for (const std::size_t d : discrete) total *= spec.free[d].values.size();
  std::set<std::string> seen;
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
    for (const TargetCell& t : spec.targets) id += canonical_identity(eval.config_at(t, v)) + "#";
    if (seen.insert(id).second) combos.push_back(v);
  }
  result.combinations = total;
  result.distinct_combinations = combos.size();

  const long per_combo =
      continuous.empty() ? 1 : spec.search.global_evals + spec.search.local_evals;
  long profile_budget = 0;
  for (const FreeParameter& f : spec.free)
    profile_budget += long(f.discrete ? f.values.size() : std::size_t(spec.search.profile_points));
  const long budget =
      1 + long(combos.size()) * per_combo + profile_budget * spec.search.profile_rounds;
  std::atomic<long> evaluations{0};
  std::mutex report;
  double best_so_far = std::numeric_limits<double>::infinity();
  const std::function<void(const CalibrationPoint&)> on_point = [&](const CalibrationPoint& p) {
    ++evaluations;
    const std::lock_guard lock(report);
    best_so_far = std::min(best_so_far, p.objective);
    if (progress)
      progress({evaluations.load(), budget, best_so_far,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  };

  const int outer = int(std::min<std::size_t>(combos.size(), std::size_t(std::max(1, jobs))));
  const int cell_jobs = std::max(1, jobs / std::max(1, outer));

  // Before: the experiment as it stands.
  result.before = eval.evaluate(current, std::max(1, jobs), &result.targets_before);
  result.before.phase = "before";
  on_point(result.before);

  std::vector<std::vector<CalibrationPoint>> per_combo_points(combos.size());
  std::vector<std::size_t> per_combo_best(combos.size());
  parallel_for(combos.size(), outer, [&](std::size_t c) {
    CombinationSearch s{eval, spec, c, combos[c], continuous, cell_jobs, on_point, {}, {}, 0, {}};
    s.run();
    per_combo_points[c] = std::move(s.points);
    per_combo_best[c] = s.best;
  });
  bool have = false;
  for (std::size_t c = 0; c < combos.size(); ++c) {
    const CalibrationPoint& b = per_combo_points[c][per_combo_best[c]];
    if (!have || b.objective < result.best.objective) result.best = b;
    have = true;
    for (const CalibrationPoint& p : per_combo_points[c]) result.evaluations.push_back(p);
  }

  // Profiles through the optimum.
  struct Job {
    std::size_t parameter;
    std::string value;
    double axis;
  };
  std::vector<Job> profile_jobs;
  for (std::size_t i = 0; i < spec.free.size(); ++i) {
    const FreeParameter& f = spec.free[i];
    if (f.discrete) {
      for (std::size_t k = 0; k < f.values.size(); ++k)
        profile_jobs.push_back({i, f.values[k], double(k)});
    } else {
      const double lo = f.to_axis(f.lo), hi = f.to_axis(f.hi);
      const int n = spec.search.profile_points;
      for (int k = 0; k < n; ++k) {
        const double x = lo + (hi - lo) * k / (n - 1);
        profile_jobs.push_back({i, format_double(f.from_axis(x)), x});
      }
    }
  }
  // A profile point better than the search's optimum moves the optimum there and the profiles are
  // drawn again through it (a coordinate polish), up to profile_rounds times.
  std::vector<CalibrationPoint> profile_points(profile_jobs.size());
  std::vector<CalibrationPoint> earlier_rounds;
  for (result.profile_rounds = 1;; ++result.profile_rounds) {
    parallel_for(profile_jobs.size(), std::max(1, jobs), [&](std::size_t k) {
      std::vector<std::string> v = result.best.values;
      v[profile_jobs[k].parameter] = profile_jobs[k].value;
      profile_points[k] = v == result.best.values ? result.best : eval.evaluate(v, 1);
      profile_points[k].combination = result.best.combination;
      profile_points[k].phase = "profile";
      on_point(profile_points[k]);
    });
    std::size_t k_min = 0;
    for (std::size_t k = 1; k < profile_points.size(); ++k)
      if (profile_points[k].objective < profile_points[k_min].objective) k_min = k;
    result.profile_improvement =
        profile_points.empty()
            ? 0.0
            : std::max(0.0, result.best.objective - profile_points[k_min].objective);
    if (result.profile_improvement == 0.0 || result.profile_rounds >= spec.search.profile_rounds)
      break;
    earlier_rounds.insert(earlier_rounds.end(), profile_points.begin(), profile_points.end());
    result.best = profile_points[k_min];
  }
  for (const CalibrationPoint& p : earlier_rounds) result.evaluations.push_back(p);
  for (std::size_t i = 0; i < spec.free.size(); ++i) {
    const FreeParameter& f = spec.free[i];
    Profile pr;
    pr.parameter = i;
    // The optimum itself is a point of every continuous profile.
    std::vector<std::pair<double, std::pair<std::string, double>>> pts;
    for (std::size_t k = 0; k < profile_jobs.size(); ++k)
      if (profile_jobs[k].parameter == i)
        pts.push_back({profile_jobs[k].axis, {profile_jobs[k].value, profile_points[k].objective}});
    const std::string& bv = result.best.values[i];
    if (!f.discrete) {
      const double bx = f.to_axis(parse_finite(bv));
      if (std::none_of(pts.begin(), pts.end(), [&](const auto& p) { return p.second.first == bv; }))
        pts.push_back({bx, {bv, result.best.objective}});
      std::stable_sort(pts.begin(), pts.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      const double lo = f.to_axis(f.lo), hi = f.to_axis(f.hi), tol = 1e-3 * (hi - lo);
      if (bx <= lo + tol) pr.bound = "lower";
      if (bx >= hi - tol) pr.bound = "upper";
    }
    double top = result.best.objective;
    for (const auto& [x, vo] : pts) {
      pr.axis.push_back(x);
      pr.values.push_back(vo.first);
      pr.objective.push_back(vo.second);
      top = std::max(top, vo.second);
      if (vo.second <= result.best.objective + spec.search.identified_rise) {
        if (pr.band_lo.empty()) pr.band_lo = vo.first;
        pr.band_hi = vo.first;
      }
    }
    pr.rise = top - result.best.objective;
    pr.identified = pr.rise >= spec.search.identified_rise;
    result.profiles.push_back(pr);
  }
  for (const CalibrationPoint& p : profile_points) result.evaluations.push_back(p);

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
