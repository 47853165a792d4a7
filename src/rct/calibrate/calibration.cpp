#include "rct/calibrate/calibration.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <nlopt.hpp>
#include <set>
#include <tuple>

#include "rct/batch/job_pool.hpp"
#include "rct/config/assembly.hpp"
#include "rct/config/run_identity.hpp"
#include "rct/experiment/row_run.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/metrics/quantile.hpp"

namespace rct {

namespace {

// Median and IQR of a sample (+inf counts as the largest value).
double median_of(const std::vector<double>& v) { return quantile(v, 0.5); }
double iqr_of(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double hi = quantile(v, 0.75), lo = quantile(v, 0.25);
  if (std::isinf(hi) && std::isinf(lo)) return 0.0;  // both quartiles diverged: no spread
  return std::isinf(hi) ? std::nan("") : hi - lo;    // unknown: a quartile diverged
}

struct Evaluator {
  const CalibrationSpec& spec;
  std::atomic<long>& simulations;

  RunConfig config_at(const TargetCell& cell, const std::vector<std::string>& values) const {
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

  // The factor on the paper's eta at `values`: free, or the experiment's own.
  double eta_scale(const std::vector<std::string>& values) const {
    for (std::size_t i = 0; i < spec.free.size(); ++i)
      if (spec.free[i].experiment_key) return parse_finite(values[i]);
    return spec.plan.paper_eta_scale;
  }

  // A row whose run draws from a seed runs at `seeds` of them (as reproduce's claim seeds); any
  // other row once.
  int seeds_of(const TargetCell& cell) const {
    return spec.plan.configs[cell.config].seeded ? spec.seeds : 1;
  }

  struct SeedRun {
    double ep = 0, ev = 0, ec = 0;
    bool diverged = false;
    double diverged_fraction = 1.0;  // t_div / run length
    double value(const std::string& m) const { return m == "Ep" ? ep : m == "Ev" ? ev : ec; }
  };

  // A row at seed offset `seed`: its gain tuned, or (a network row) at the target's eta at the
  // free scale.
  SeedRun run_seed(const TargetCell& cell, const std::vector<std::string>& values, int seed) const {
    const TableConfig& row = spec.plan.configs[cell.config];
    RowJob job{at_seed(config_at(cell, values), seed), spec.eta_tuned && row.gain.has_value(),
               std::nullopt};
    if (!job.tuned && row.network)
      job.config =
          at_paper_gain(job.config, {eta_scale(values) * *cell.target.eta, cell.target.alpha});
    const RowRun r = run_row(job, spec.plan.tuner);
    simulations += r.simulations;
    const RunConfig& cfg = r.config;
    SeedRun out{measure(cfg, r.run, "Ep"), measure(cfg, r.run, "Ev"), measure(cfg, r.run, "Ec"),
                r.run.diverged};
    const double length = cfg.task.period_s * cfg.cycles;
    out.diverged_fraction =
        r.run.diverged ? std::clamp(r.run.diverged_at_s / length, 0.0, 1.0) : 1.0;
    return out;
  }

  // Every (row, seed) of `cells` at `values`, on up to `jobs` threads: runs[row][seed].
  std::vector<std::vector<SeedRun>> run_all(const std::vector<TargetCell>& cells,
                                            const std::vector<std::string>& values,
                                            int jobs) const {
    std::vector<std::vector<SeedRun>> runs(cells.size());
    std::vector<std::pair<std::size_t, int>> work;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      runs[i].resize(std::size_t(seeds_of(cells[i])));
      for (int k = 0; k < seeds_of(cells[i]); ++k) work.emplace_back(i, k);
    }
    run_jobs(work.size(), jobs, [&](std::size_t w) {
      runs[work[w].first][std::size_t(work[w].second)] =
          run_seed(cells[work[w].first], values, work[w].second);
    });
    return runs;
  }

  double log_ratio(const SeedRun& r, const TargetCell& t, const std::string& m) const {
    const double ours = r.value(m);
    if (r.diverged || !std::isfinite(ours) || !(ours > 0))
      // Finite, beyond any plausible miss, and larger the earlier the run diverged.
      return spec.search.diverged_log_ratio + (1.0 - r.diverged_fraction);
    return std::log10(ours / measure_value(t.target, m));
  }

  // A row's measures over its seeds: the median in log10 (a diverged seed counts as +inf).
  static CellMeasures aggregate(const std::vector<SeedRun>& runs) {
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

  // The objective of per-cell log ratios (in the order of the targets' measures).
  double objective_of(const std::vector<double>& lr) const {
    double sum = 0.0, weights = 0.0;
    std::size_t c = 0;
    for (const TargetCell& t : spec.targets)
      for (std::size_t k = 0; k < t.measures.size(); ++k, ++c) {
        sum += t.weight * lr[c] * lr[c];
        weights += t.weight;
      }
    return std::sqrt(sum / weights);
  }

  // Per target cell measure: sqrt(weight / total weight) * log ratio, whose norm is the objective.
  std::vector<double> weighted_residuals(const CalibrationPoint& p) const {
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
  double seed_noise(const CalibrationPoint& p) const {
    std::vector<double> iqr = p.log_ratio_iqr;
    for (double& v : iqr)
      if (!std::isfinite(v)) v = spec.search.diverged_log_ratio;
    return objective_of(iqr);
  }

  // The point's objective; rows filled with every target row's measures.
  CalibrationPoint evaluate(const std::vector<std::string>& values, int cell_jobs,
                            std::vector<CellMeasures>* rows = nullptr) const {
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

  std::vector<CellMeasures> run_rows(const std::vector<TargetCell>& cells,
                                     const std::vector<std::string>& values, int jobs) const {
    std::vector<CellMeasures> out;
    for (const std::vector<SeedRun>& r : run_all(cells, values, jobs)) out.push_back(aggregate(r));
    return out;
  }
};

}  // namespace

const char* const kLeastSquares = "levenberg_marquardt";

namespace {

nlopt::algorithm algorithm_named(const std::string& name) {
  return static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(name.c_str()));
}

// An NLopt search over some of the continuous parameters (`dims`), the other parameters held at
// `values`: a combination's search (dims = every continuous parameter) or a profile point's
// re-optimisation (dims = all but the profiled one).
struct LocalSearch {
  const Evaluator& eval;
  const CalibrationSpec& spec;
  std::size_t combination;
  std::vector<std::string> values;  // held values; the dims are overwritten per point
  std::vector<std::size_t> dims;
  int cell_jobs;
  const std::function<void(const CalibrationPoint&)>& on_point;

  std::map<std::string, std::size_t> cache;  // DIRECT and BOBYQA revisit points
  std::vector<CalibrationPoint> points;
  std::size_t best = 0;
  std::string phase;
  int start = -1;

  double lo(std::size_t j) const { return spec.free[dims[j]].to_axis(spec.free[dims[j]].lo); }
  double hi(std::size_t j) const { return spec.free[dims[j]].to_axis(spec.free[dims[j]].hi); }

  std::vector<double> axes_of(const std::vector<std::string>& v) const {
    std::vector<double> x;
    for (const std::size_t d : dims) x.push_back(spec.free[d].to_axis(parse_finite(v[d])));
    return x;
  }

  double score(const std::vector<double>& x) { return points[point_at(x)].objective; }

  // The index of the point at x (evaluated unless cached).
  std::size_t point_at(const std::vector<double>& x) {
    std::vector<std::string> v = values;
    for (std::size_t j = 0; j < dims.size(); ++j)
      v[dims[j]] = format_double(spec.free[dims[j]].from_axis(x[j]));
    std::string key;
    for (const std::string& s : v) key += s + '\x1f';
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
    CalibrationPoint p = eval.evaluate(v, cell_jobs);
    p.combination = combination;
    p.phase = phase;
    p.start = start;
    cache.emplace(key, points.size());
    points.push_back(p);
    if (points.size() == 1 || p.objective < points[best].objective) best = points.size() - 1;
    // A tuned row's eta tuner re-seeds NLopt's random state on whichever thread ran it (this one
    // with one job, a worker with more): re-seed here from the point count, so a stochastic
    // algorithm's stream is the same whatever the job count.
    nlopt::srand(static_cast<unsigned long>(points.size()));
    on_point(points.back());
    return points.size() - 1;
  }

  // Levenberg-Marquardt on the weighted residuals (the objective is their norm: a least-squares
  // problem), with central-difference Jacobians and steps projected onto the bounds. Far better
  // than a model-based method where parameters trade off along a curved valley. True when it
  // stopped on ftol/xtol rather than the cap.
  bool least_squares(int evals, std::vector<double> x, int* counted) {
    const std::size_t n = dims.size();
    int used = 0;
    struct Count {
      int& used;
      int* out;
      ~Count() {
        if (out) *out = used;
      }
    } count{used, counted};
    const auto at = [&](const std::vector<double>& y) {
      const std::size_t before = points.size();
      const std::size_t k = point_at(y);
      used += points.size() > before ? 1 : 0;
      return k;
    };
    std::vector<double> l(n), h(n);
    for (std::size_t j = 0; j < n; ++j) {
      l[j] = lo(j);
      h[j] = hi(j);
      x[j] = std::clamp(x[j], l[j], h[j]);
    }
    std::size_t k0 = at(x);
    double lambda = 1e-3;
    while (used < evals) {
      const std::vector<double> r0 = eval.weighted_residuals(points[k0]);
      const double f0 = points[k0].objective;
      if (f0 == 0.0) return true;
      const Eigen::Index m = Eigen::Index(r0.size());
      Eigen::MatrixXd J(m, Eigen::Index(n));
      // Central differences where the bounds allow (forward ones are too coarse near the
      // optimum of a valley), one-sided at a bound.
      for (std::size_t j = 0; j < n; ++j) {
        const double step = spec.search.jacobian_step * (h[j] - l[j]);
        std::vector<double> up = x, down = x;
        up[j] = std::min(x[j] + step, h[j]);
        down[j] = std::max(x[j] - step, l[j]);
        const std::vector<double> ru = up[j] == x[j] ? r0 : eval.weighted_residuals(points[at(up)]);
        const std::vector<double> rd =
            down[j] == x[j] ? r0 : eval.weighted_residuals(points[at(down)]);
        for (Eigen::Index i = 0; i < m; ++i)
          J(i, Eigen::Index(j)) = (ru[std::size_t(i)] - rd[std::size_t(i)]) / (up[j] - down[j]);
      }
      Eigen::VectorXd r(m);
      for (Eigen::Index i = 0; i < m; ++i) r(i) = r0[std::size_t(i)];
      const Eigen::MatrixXd A = J.transpose() * J;
      const Eigen::VectorXd g = J.transpose() * r;
      bool improved = false;
      double f1 = f0;
      std::vector<double> x1 = x;
      std::size_t k1 = k0;
      // A parameter on a bound whose descent direction points out of the box is held there (an
      // active set): solving for it too would spend every step on a move the bound then undoes.
      std::vector<bool> held(n, false);
      for (std::size_t j = 0; j < n; ++j) {
        const double tol = 1e-12 * (h[j] - l[j]);
        held[j] = (x[j] <= l[j] + tol && g(Eigen::Index(j)) > 0) ||
                  (x[j] >= h[j] - tol && g(Eigen::Index(j)) < 0);
      }
      while (used < evals && lambda < 1e12) {
        Eigen::MatrixXd M = A;
        Eigen::VectorXd rhs = -g;
        for (Eigen::Index j = 0; j < M.rows(); ++j)
          M(j, j) += lambda * std::max(A(j, j), 1e-12 * (1.0 + A.diagonal().maxCoeff()));
        for (std::size_t j = 0; j < n; ++j)
          if (held[j]) {
            M.row(Eigen::Index(j)).setZero();
            M.col(Eigen::Index(j)).setZero();
            M(Eigen::Index(j), Eigen::Index(j)) = 1.0;
            rhs(Eigen::Index(j)) = 0.0;
          }
        const Eigen::VectorXd delta = M.ldlt().solve(rhs);
        std::vector<double> y = x;
        double largest = 0.0;
        for (std::size_t j = 0; j < n; ++j) {
          y[j] = std::clamp(x[j] + delta(Eigen::Index(j)), l[j], h[j]);
          largest = std::max(largest, std::abs(y[j] - x[j]) / (h[j] - l[j]));
        }
        if (largest < spec.search.xtol) return true;  // no step left to take
        const std::size_t k = at(y);
        if (points[k].objective < f0) {
          improved = true;
          f1 = points[k].objective;
          x1 = y;
          k1 = k;
          lambda = std::max(lambda / 3.0, 1e-9);
          break;
        }
        lambda *= 4.0;
      }
      if (!improved) return lambda >= 1e12;  // no descent at any damping: a minimum
      x = x1;
      k0 = k1;
      if (f0 - f1 < spec.search.ftol) return true;
    }
    return false;
  }

  // NLopt minimises the mean square, not the RMS: the same minimiser, but smooth where the
  // residuals vanish (the RMS has a kink there, like |x|, which stalls a quadratic model).
  // An exception inside NLopt would come out as NLopt's own ("nlopt invalid argument"), its text
  // lost: it is kept here, NLopt is stopped, and it is rethrown after the run.
  std::exception_ptr failure;
  static double callback(const std::vector<double>& x, std::vector<double>&, void* data) {
    auto* self = static_cast<LocalSearch*>(data);
    try {
      const double rms = self->score(x);
      return rms * rms;
    } catch (...) {
      self->failure = std::current_exception();
      throw nlopt::forced_stop();
    }
  }

  // One NLopt run; true when it stopped on its tolerances (not on the evaluation cap). `used`
  // gets the evaluations it asked for (cache hits included).
  bool optimise(const std::string& algorithm, int evals, std::vector<double> x0, bool local,
                int* used = nullptr) {
    if (used) *used = 0;
    if (evals <= 0) return false;
    if (dims.empty()) {
      score({});
      if (used) *used = 1;
      return true;
    }
    const std::size_t n = dims.size();
    nlopt::opt opt(algorithm_named(algorithm), unsigned(n));
    std::vector<double> l(n), h(n), step(n), xtol(n);
    for (std::size_t j = 0; j < n; ++j) {
      l[j] = lo(j);
      h[j] = hi(j);
      step[j] = 0.1 * (h[j] - l[j]);
      xtol[j] = spec.search.xtol * (h[j] - l[j]);
      // Keep the local method's start strictly inside its bounds (BOBYQA's trust region).
      if (local) x0[j] = std::clamp(x0[j], l[j] + xtol[j], h[j] - xtol[j]);
    }
    opt.set_lower_bounds(l);
    opt.set_upper_bounds(h);
    opt.set_min_objective(&LocalSearch::callback, this);
    opt.set_maxeval(evals);
    opt.set_xtol_abs(xtol);
    if (local) opt.set_initial_step(step);
    double fx = 0.0;
    nlopt::result r = nlopt::FAILURE;
    try {
      r = opt.optimize(x0, fx);
    } catch (const nlopt::roundoff_limited&) {
      r = nlopt::ROUNDOFF_LIMITED;  // as far as the objective's resolution allows
    } catch (const nlopt::forced_stop&) {
    }
    if (failure) std::rethrow_exception(failure);
    if (used) *used = opt.get_numevals();
    return r == nlopt::FTOL_REACHED || r == nlopt::XTOL_REACHED || r == nlopt::SUCCESS ||
           r == nlopt::ROUNDOFF_LIMITED || r == nlopt::STOPVAL_REACHED;
  }

  // Up to `count` of the points so far, best first, each at least `separation` of some range
  // away from every one taken before it.
  std::vector<std::vector<double>> distinct_best(int count, double separation) const {
    std::vector<std::size_t> order(points.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return points[a].objective < points[b].objective;
    });
    std::vector<std::vector<double>> out;
    for (const std::size_t i : order) {
      if (int(out.size()) >= count) break;
      const std::vector<double> x = axes_of(points[i].values);
      const bool far = std::all_of(out.begin(), out.end(), [&](const std::vector<double>& y) {
        for (std::size_t j = 0; j < x.size(); ++j)
          if (std::abs(x[j] - y[j]) >= separation * (hi(j) - lo(j))) return true;
        return false;
      });
      if (far) out.push_back(x);
    }
    return out;
  }

  // A local refinement from x0: the local algorithm restarted from its own result (a fresh trust
  // region) until a run improves the objective by less than ftol, within `evals` in all. True
  // when it stopped that way, its last run on the parameter tolerance.
  bool refine(int evals, std::vector<double> x0) {
    if (dims.empty()) return optimise("LN_BOBYQA", 1, x0, true);
    const bool lm = spec.search.local_algorithm == kLeastSquares;
    const std::size_t first = points.size();
    double before = INFINITY;
    for (int left = evals; left > 0;) {
      int used = 0;
      const bool stopped = lm ? least_squares(left, x0, &used)
                              : optimise(spec.search.local_algorithm, left, x0, true, &used);
      left -= std::max(1, used);
      // This refinement's own best (the points of other starts are not its business).
      std::size_t own = first;
      for (std::size_t i = first; i < points.size(); ++i)
        if (points[i].objective < points[own].objective) own = i;
      if (own >= points.size()) return stopped;  // every point it asked for was cached
      const double now = points[own].objective;
      x0 = axes_of(points[own].values);
      if (!stopped) return false;
      if (before - now < spec.search.ftol) return true;
      before = now;
    }
    return false;
  }

  // The global pass, then a local refinement from each of its best distinct points.
  CombinationSummary run_combination() {
    nlopt::srand(1);  // per thread: a stochastic algorithm stays repeatable
    CombinationSummary s;
    if (dims.empty()) {
      phase = "global";
      score({});
    } else {
      std::vector<double> mid;
      for (std::size_t j = 0; j < dims.size(); ++j) mid.push_back(0.5 * (lo(j) + hi(j)));
      phase = "global";
      optimise(spec.search.global_algorithm, spec.search.global_evals, mid, false);
      std::vector<std::vector<double>> starts =
          distinct_best(spec.search.local_starts, spec.search.start_separation);
      if (starts.empty()) starts.push_back(mid);
      phase = "local";
      for (std::size_t k = 0; k < starts.size(); ++k) {
        start = int(k);
        ++s.starts;
        if (refine(spec.search.local_evals, starts[k])) ++s.converged_starts;
      }
      start = -1;
    }
    s.values = points[best].values;
    s.objective = points[best].objective;
    s.evaluations = long(points.size());
    return s;
  }
};

// A continuous profile's interval around the optimum: outward from it while the profile stays
// within `threshold`, the crossing interpolated linearly on the axis; a bound where it never
// leaves.
std::pair<double, double> interval_around(const std::vector<double>& axis,
                                          const std::vector<double>& objective, std::size_t at,
                                          double best, double threshold) {
  const double limit = best + threshold;
  const auto crossing = [&](std::size_t in, std::size_t out) {
    const double f0 = objective[in], f1 = objective[out];
    const double t = f1 > f0 ? std::clamp((limit - f0) / (f1 - f0), 0.0, 1.0) : 1.0;
    return axis[in] + t * (axis[out] - axis[in]);
  };
  std::size_t k = at;
  while (k > 0 && objective[k - 1] <= limit) --k;
  const double lo = k > 0 ? crossing(k, k - 1) : axis.front();
  k = at;
  while (k + 1 < axis.size() && objective[k + 1] <= limit) ++k;
  const double hi = k + 1 < axis.size() ? crossing(k, k + 1) : axis.back();
  return {lo, hi};
}

}  // namespace

CalibrationResult calibrate(const CalibrationSpec& spec, int jobs,
                            const std::function<void(const CalibrationProgress&)>& progress) {
  const auto clock_start = std::chrono::steady_clock::now();
  std::atomic<long> simulations{0};
  const Evaluator eval{spec, simulations};
  CalibrationResult result;
  for (const TargetCell& t : spec.targets) {
    const TableConfig& c = spec.plan.configs[t.config];
    for (const std::string& m : t.measures)
      result.cell_names.push_back(paper_key(c.table, c.gains, c.scheme, c.network ? c.signal : "") +
                                  ":" + m);
  }

  // Discrete combinations (the first free parameter varies slowest), identical ones once;
  // every combination remembers its distinct representative (for the discrete profiles).
  std::vector<std::size_t> discrete, continuous;
  for (std::size_t i = 0; i < spec.free.size(); ++i)
    (spec.free[i].discrete ? discrete : continuous).push_back(i);
  std::vector<std::string> current(spec.free.size());
  for (std::size_t i = 0; i < spec.free.size(); ++i)
    current[i] =
        spec.free[i].experiment_key
            ? format_double(spec.plan.paper_eta_scale)
            : get_parameter(spec.plan.configs[spec.targets[0].config].config, spec.free[i].key);
  std::vector<std::vector<std::string>> combos, every_combo;
  std::vector<std::size_t> representative;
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
    const auto [it, inserted] = seen.emplace(id, combos.size());
    if (inserted) combos.push_back(v);
    every_combo.push_back(v);
    representative.push_back(it->second);
  }
  result.combinations = total;
  result.distinct_combinations = combos.size();

  const CalibrationSearch& S = spec.search;
  const long per_combo =
      continuous.empty() ? 1 : S.global_evals + long(S.local_starts) * S.local_evals;
  const long profile_budget = long(continuous.size()) * S.profile_points * S.profile_combinations *
                              (continuous.size() > 1 ? S.profile_evals : 1);
  const long budget = 1 + long(combos.size()) * per_combo + profile_budget * S.profile_rounds +
                      2 * long(continuous.size());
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

  const int outer = int(std::min<std::size_t>(combos.size(), std::size_t(std::max(1, jobs))));
  const int cell_jobs = std::max(1, jobs / std::max(1, outer));

  // Before: the experiment as it stands.
  result.before = eval.evaluate(current, std::max(1, jobs), &result.targets_before);
  result.before.phase = "before";
  on_point(result.before);

  // Per combination: the global pass, then the multi-start local refinement.
  std::vector<std::vector<CalibrationPoint>> per_combo_points(combos.size());
  std::vector<std::size_t> per_combo_best(combos.size());
  result.combination_summaries.resize(combos.size());
  run_jobs(combos.size(), outer, [&](std::size_t c) {
    LocalSearch s{eval, spec, c, combos[c], continuous, cell_jobs, on_point, {}, {}, 0, {}, -1, {}};
    result.combination_summaries[c] = s.run_combination();
    per_combo_points[c] = std::move(s.points);
    per_combo_best[c] = s.best;
  });
  for (std::size_t c = 0; c < combos.size(); ++c) {
    const CalibrationPoint& b = per_combo_points[c][per_combo_best[c]];
    if (c == 0 || b.objective < result.best.objective) result.best = b;
    for (const CalibrationPoint& p : per_combo_points[c]) result.evaluations.push_back(p);
  }

  // True profiles. A continuous parameter is held at each of its grid points while the other
  // continuous ones are re-optimised (from each near combination's best); a discrete one takes,
  // per value, the best combination holding it. A profile point better than the optimum moves the
  // optimum there and the profiles are drawn again, up to profile_rounds times.
  // One profile job per (continuous parameter, near combination): it walks the grid outward from
  // the optimum, each point's re-optimisation starting from its neighbour's solution (a
  // continuation, as profile likelihoods are traced), and fills one point per grid value.
  struct Job {
    std::size_t parameter, combination;
  };
  std::vector<Job> profile_jobs;
  std::vector<std::vector<CalibrationPoint>> job_best;  // per job, per grid point
  const auto grid = [&](const FreeParameter& f, int k) {
    const double lo = f.to_axis(f.lo), hi = f.to_axis(f.hi);
    return lo + (hi - lo) * k / (S.profile_points - 1);
  };
  for (result.profile_rounds = 1;; ++result.profile_rounds) {
    // The objective's seed noise at the (possibly moved) optimum, and the rise that counts as
    // pinned down.
    result.seed_noise = eval.seed_noise(result.best);
    result.threshold = std::max(S.identified_rise, result.seed_noise);
    std::vector<std::size_t> near;
    for (std::size_t c = 0; c < combos.size(); ++c)
      if (result.combination_summaries[c].objective <= result.best.objective + result.threshold)
        near.push_back(c);
    std::stable_sort(near.begin(), near.end(), [&](std::size_t a, std::size_t b) {
      return result.combination_summaries[a].objective < result.combination_summaries[b].objective;
    });
    near.erase(std::remove(near.begin(), near.end(), result.best.combination), near.end());
    near.insert(near.begin(), result.best.combination);
    result.profile_combinations_dropped = std::max(0, int(near.size()) - S.profile_combinations);
    if (int(near.size()) > S.profile_combinations) near.resize(std::size_t(S.profile_combinations));
    profile_jobs.clear();
    for (const std::size_t i : continuous)
      for (const std::size_t c : near) profile_jobs.push_back({i, c});
    job_best.assign(profile_jobs.size(), {});
    std::vector<std::vector<CalibrationPoint>> job_points(profile_jobs.size());
    run_jobs(profile_jobs.size(), std::max(1, jobs), [&](std::size_t k) {
      const Job& j = profile_jobs[k];
      const FreeParameter& f = spec.free[j.parameter];
      const std::vector<std::string> origin =
          j.combination == result.best.combination
              ? result.best.values
              : result.combination_summaries[j.combination].values;
      std::vector<std::size_t> others;
      for (const std::size_t d : continuous)
        if (d != j.parameter) others.push_back(d);
      // The grid point at or just above the combination's own optimum splits the walk.
      const double x0 = f.to_axis(parse_finite(origin[j.parameter]));
      int split = 0;
      while (split < S.profile_points && grid(f, split) < x0) ++split;
      std::vector<int> order;
      for (int g = split; g < S.profile_points; ++g) order.push_back(g);
      for (int g = split - 1; g >= 0; --g) order.push_back(g);
      job_best[k].resize(std::size_t(S.profile_points));
      std::vector<std::string> from = origin;
      for (const int g : order) {
        if (g == split - 1) from = origin;  // the downward walk starts at the optimum again
        std::vector<std::string> v = from;
        v[j.parameter] = format_double(f.from_axis(grid(f, g)));
        LocalSearch s{eval, spec, j.combination, v,  others, 1, on_point, {},
                      {},   0,    "profile",     -1, {}};
        nlopt::srand(1);
        s.refine(others.empty() ? 1 : S.profile_evals, s.axes_of(v));
        job_best[k][std::size_t(g)] = s.points[s.best];
        from = s.points[s.best].values;
        for (CalibrationPoint& p : s.points) job_points[k].push_back(std::move(p));
      }
    });
    for (std::vector<CalibrationPoint>& pts : job_points)
      for (CalibrationPoint& p : pts) result.evaluations.push_back(std::move(p));
    const CalibrationPoint* lowest = nullptr;  // the lowest grid point of every profile
    for (const std::vector<CalibrationPoint>& b : job_best)
      for (const CalibrationPoint& p : b)
        if (!lowest || p.objective < lowest->objective) lowest = &p;
    result.profile_improvement =
        lowest ? std::max(0.0, result.best.objective - lowest->objective) : 0.0;
    // Improvements within the local search's own tolerance are no better optimum.
    if (result.profile_improvement <= S.ftol || result.profile_rounds >= S.profile_rounds) {
      if (result.profile_improvement <= S.ftol) result.profile_improvement = 0.0;
      break;
    }
    // The better point holds one parameter on a grid value: refine every continuous parameter
    // from it before the profiles are drawn again through it.
    {
      const CalibrationPoint from = *lowest;
      LocalSearch s{
          eval, spec, from.combination, from.values, continuous, std::max(1, jobs), on_point, {},
          {},   0,    "polish",         -1,          {}};
      nlopt::srand(1);
      s.refine(S.local_evals, s.axes_of(from.values));
      result.best = s.points[s.best].objective < from.objective ? s.points[s.best] : from;
      for (CalibrationPoint& p : s.points) result.evaluations.push_back(std::move(p));
    }
    CombinationSummary& cs = result.combination_summaries[result.best.combination];
    cs.objective = result.best.objective;
    cs.values = result.best.values;
  }

  for (std::size_t i = 0; i < spec.free.size(); ++i) {
    const FreeParameter& f = spec.free[i];
    Profile pr;
    pr.parameter = i;
    const std::string& bv = result.best.values[i];
    if (f.discrete) {
      for (std::size_t k = 0; k < f.values.size(); ++k) {
        double best = INFINITY;
        std::size_t at = 0;
        for (std::size_t c = 0; c < every_combo.size(); ++c) {
          const double o = result.combination_summaries[representative[c]].objective;
          if (every_combo[c][i] == f.values[k] && o < best) {
            best = o;
            at = representative[c];
          }
        }
        pr.values.push_back(f.values[k]);
        pr.axis.push_back(double(k));
        pr.objective.push_back(best);
        pr.combinations.push_back(at);
      }
      for (std::size_t k = 0; k < pr.values.size(); ++k)
        if (pr.objective[k] <= result.best.objective + result.threshold) {
          if (pr.band_lo.empty()) pr.band_lo = pr.values[k];
          pr.band_hi = pr.values[k];
        }
    } else {
      // Per grid point the best over the near combinations; the optimum is a point of its own.
      std::vector<std::tuple<double, std::string, double, std::size_t>> pts;
      for (int g = 0; g < S.profile_points; ++g) {
        const CalibrationPoint* b = nullptr;
        for (std::size_t k = 0; k < profile_jobs.size(); ++k)
          if (profile_jobs[k].parameter == i &&
              (!b || job_best[k][std::size_t(g)].objective < b->objective))
            b = &job_best[k][std::size_t(g)];
        if (b) pts.emplace_back(grid(f, g), b->values[i], b->objective, b->combination);
      }
      const double bx = f.to_axis(parse_finite(bv));
      if (std::none_of(pts.begin(), pts.end(), [&](const auto& p) { return std::get<1>(p) == bv; }))
        pts.emplace_back(bx, bv, result.best.objective, result.best.combination);
      std::stable_sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
        return std::get<0>(a) < std::get<0>(b);
      });
      std::size_t at = 0;
      for (const auto& [x, v, o, c] : pts) {
        if (v == bv) at = pr.values.size();
        pr.axis.push_back(x);
        pr.values.push_back(v);
        pr.objective.push_back(o);
        pr.combinations.push_back(c);
      }
      const auto [lo_x, hi_x] =
          interval_around(pr.axis, pr.objective, at, result.best.objective, result.threshold);
      pr.band_lo = format_double(f.from_axis(lo_x));
      pr.band_hi = format_double(f.from_axis(hi_x));
      const double lo = f.to_axis(f.lo), hi = f.to_axis(f.hi), tol = 1e-3 * (hi - lo);
      if (bx <= lo + tol) pr.bound = "lower";
      if (bx >= hi - tol) pr.bound = "upper";
    }
    double top = result.best.objective;
    for (const double o : pr.objective)
      if (std::isfinite(o)) top = std::max(top, o);
    pr.rise = top - result.best.objective;
    pr.identified = pr.rise >= result.threshold;
    result.profiles.push_back(pr);
  }

  // Local identifiability: the weighted residuals' Jacobian on the unit box at the optimum.
  {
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
      CalibrationPoint p = v == result.best.values ? result.best : eval.evaluate(v, jobs);
      p.combination = result.best.combination;
      p.phase = "jacobian";
      if (v != result.best.values) {
        on_point(p);
        result.evaluations.push_back(p);
      }
      return eval.weighted_residuals(p);
    };
    result.identifiability =
        local_identifiability(residuals, u0, names, S.jacobian_step, result.threshold);
  }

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
