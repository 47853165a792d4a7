#include "rct/tune/eta_tuner.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlopt.hpp>
#include <stdexcept>

namespace rct {

namespace {

struct Search {
  const EtaObjective& f;
  const TunerParams& p;
  double run_length_s;
  std::map<double, TuneEvaluation> cache;  // DIRECT and BOBYQA revisit points
  TuneResult result;

  double score(double x) {
    if (const auto it = cache.find(x); it != cache.end()) return it->second.score;
    TuneEvaluation e = f(std::pow(10.0, x));
    if (e.diverged || !std::isfinite(e.objective) || e.objective <= 0.0) {
      const double depth = run_length_s > 0 ? 1.0 - e.diverged_at_s / run_length_s : 1.0;
      e.score = 20.0 + 10.0 * std::clamp(depth, 0.0, 1.0) + (x - p.log10_lo);
      e.diverged = e.diverged || !std::isfinite(e.objective);
    } else {
      e.score = std::log10(e.objective);
    }
    cache.emplace(x, e);
    result.trace.push_back(e);
    ++result.evaluations;
    if (!e.diverged && (!result.found || e.score < result.best.score)) {
      result.best = e;
      result.found = true;
    }
    return e.score;
  }

  static double callback(const std::vector<double>& x, std::vector<double>&, void* data) {
    return static_cast<Search*>(data)->score(x[0]);
  }

  void optimise(nlopt::algorithm alg, int evals, double start) {
    if (evals <= 0) return;
    nlopt::opt opt(alg, 1);
    opt.set_lower_bounds(p.log10_lo);
    opt.set_upper_bounds(p.log10_hi);
    opt.set_min_objective(&Search::callback, this);
    opt.set_maxeval(evals);
    opt.set_xtol_abs(1e-3);
    if (alg == nlopt::LN_BOBYQA) opt.set_initial_step(0.25);
    std::vector<double> x{start};
    double fx = 0.0;
    try {
      opt.optimize(x, fx);
    } catch (const nlopt::roundoff_limited&) {
      // The best point found so far is kept in the cache; nothing to add.
    } catch (const nlopt::forced_stop&) {
    }
  }
};

}  // namespace

TuneResult tune_eta(const EtaObjective& f, const TunerParams& p, double run_length_s) {
  if (!(p.log10_lo < p.log10_hi)) throw std::invalid_argument("tuner bounds: lo must be < hi");
  nlopt::srand(1);  // NLopt's random state is per thread; the chosen algorithms do not use it
  Search s{f, p, run_length_s, {}, {}};
  s.optimise(nlopt::GN_DIRECT_L, p.global_evals, 0.5 * (p.log10_lo + p.log10_hi));
  const double start =
      s.result.found ? std::log10(s.result.best.eta) : 0.5 * (p.log10_lo + p.log10_hi);
  // Keep BOBYQA's trust region inside the bounds.
  s.optimise(nlopt::LN_BOBYQA, p.local_evals,
             std::clamp(start, p.log10_lo + 1e-6, p.log10_hi - 1e-6));
  return s.result;
}

}  // namespace rct
