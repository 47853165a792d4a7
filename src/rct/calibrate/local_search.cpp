#include "rct/calibrate/local_search.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <nlopt.hpp>

#include "rct/io/number_text.hpp"

namespace rct::calibrate_detail {

namespace {

nlopt::algorithm algorithm_named(const std::string& name) {
  return static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(name.c_str()));
}

}  // namespace

double LocalSearch::lo(std::size_t j) const {
  return spec.free[dims[j]].to_axis(spec.free[dims[j]].lo);
}
double LocalSearch::hi(std::size_t j) const {
  return spec.free[dims[j]].to_axis(spec.free[dims[j]].hi);
}

std::vector<double> LocalSearch::axes_of(const std::vector<std::string>& v) const {
  std::vector<double> x;
  for (const std::size_t d : dims) x.push_back(spec.free[d].to_axis(parse_finite(v[d])));
  return x;
}

double LocalSearch::score(const std::vector<double>& x) { return points[point_at(x)].objective; }

// The index of the point at x (evaluated unless cached).
std::size_t LocalSearch::point_at(const std::vector<double>& x) {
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
bool LocalSearch::least_squares(int evals, std::vector<double> x, int* counted) {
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
double LocalSearch::callback(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto* self = static_cast<LocalSearch*>(data);
  if (self->failure) throw nlopt::forced_stop();  // DIRECT would finish its batch of points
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
bool LocalSearch::optimise(const std::string& algorithm, int evals, std::vector<double> x0,
                           bool local, int* used) {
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
std::vector<std::vector<double>> LocalSearch::distinct_best(int count, double separation) const {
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
bool LocalSearch::refine(int evals, std::vector<double> x0) {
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
CombinationSummary LocalSearch::run_combination() {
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

}  // namespace rct::calibrate_detail
