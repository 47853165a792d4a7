#include "rct/tune/gain_tuner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <nlopt.hpp>
#include <stdexcept>

namespace rct {

namespace {

// The search's axis: x = log10(value) on [in.lo, in.hi], or (linear) x = value on
// [10^in.lo, 10^in.hi]. `unit` is the length on x of what the log axis calls a decade (the
// interval's length over its length in decades; 1 on the log axis, whose arithmetic it leaves as
// it was).
struct Axis {
  Axis(Log10Interval in, bool linear)
      : linear(linear),
        lo(linear ? gain_at(in.lo) : in.lo),
        hi(linear ? gain_at(in.hi) : in.hi),
        unit(linear ? (hi - lo) / (in.hi - in.lo) : 1.0) {}
  // 10^x to 15 significant digits: a bound given as a decimal gain (400, 2.5e-4) comes back as
  // that gain, not 400.0000000000001 (pow's last bit), so the search never steps past it.
  static double gain_at(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.15g", std::pow(10.0, x));
    return std::strtod(text, nullptr);
  }
  double value(double x) const { return linear ? x : std::pow(10.0, x); }
  double x(double value) const { return linear ? value : std::log10(value); }
  bool linear;
  double lo, hi, unit;
};

struct Search {
  const GainObjective& f;
  const GainGuard& guard;
  const TunerParams& p;
  Axis in;
  double run_length_s;
  std::map<double, TuneEvaluation> cache;  // DIRECT and BOBYQA revisit points
  TuneResult result;

  double score(double x) {
    if (const auto it = cache.find(x); it != cache.end()) return it->second.score;
    TuneEvaluation e = f(in.value(x));
    const double past_lo = (x - in.lo) / in.unit;
    if (e.diverged || !std::isfinite(e.objective) || e.objective <= 0.0) {
      const double depth = run_length_s > 0 ? 1.0 - e.diverged_at_s / run_length_s : 1.0;
      e.score = 20.0 + 10.0 * std::clamp(depth, 0.0, 1.0) + past_lo;
      e.diverged = e.diverged || !std::isfinite(e.objective);
    } else {
      e.score = std::log10(e.objective);
      if (guard && (!result.found || e.score < result.best.score)) {
        guard(e);
        result.guard_simulations += e.guard_simulations;
        if (e.rejected()) {
          e.score = 20.0 + past_lo;
          ++result.rejected;
        }
      }
    }
    cache.emplace(x, e);
    result.trace.push_back(e);
    ++result.evaluations;
    if (!e.diverged && !e.rejected() && (!result.found || e.score < result.best.score)) {
      result.best = e;
      result.found = true;
    }
    return e.score;
  }

  // NLopt's C++ wrapper turns any exception of the objective into its own "nlopt failure": the
  // objective's (a run cancelled, a Python compensator's error) is kept here, NLopt stopped, and
  // it is rethrown after the run.
  std::exception_ptr failure;
  static double callback(const std::vector<double>& x, std::vector<double>&, void* data) {
    auto* self = static_cast<Search*>(data);
    // A forced stop is not seen by every algorithm at once (DIRECT finishes its batch of points):
    // once failed, no further simulation.
    if (self->failure) throw nlopt::forced_stop();
    try {
      return self->score(x[0]);
    } catch (...) {
      self->failure = std::current_exception();
      throw nlopt::forced_stop();
    }
  }

  // The coarse pass that knows the divergence edge: `evals` points evenly spaced on the axis over
  // the interval, from the smallest gain up; past a finite best, two diverging points in a row end
  // it (a larger gain only diverges sooner). Returns the grid's spacing.
  double grid(int evals) {
    if (evals <= 0) return 0.0;
    const double spacing = evals > 1 ? (in.hi - in.lo) / (evals - 1) : in.hi - in.lo;
    int diverging = 0;
    for (int i = 0; i < evals && diverging < 2; ++i) {
      const double x = evals > 1 ? in.lo + spacing * i : 0.5 * (in.lo + in.hi);
      score(x);
      diverging = result.found && cache.at(x).diverged ? diverging + 1 : 0;
    }
    return spacing;
  }

  // Golden-section search of the score over `spacing` either side of the best point (the whole
  // interval when the global pass found none), with `evals` evaluations inside the bracket.
  void golden(int evals, double spacing) {
    if (evals <= 0) return;
    const double x0 = result.found ? in.x(result.best.value) : 0.5 * (in.lo + in.hi);
    double a = result.found ? std::max(in.lo, x0 - spacing) : in.lo;
    double b = result.found ? std::min(in.hi, x0 + spacing) : in.hi;
    constexpr double kInvPhi = 0.6180339887498949;  // (sqrt(5) - 1) / 2
    double c = b - kInvPhi * (b - a), d = a + kInvPhi * (b - a);
    double fc = score(c);
    if (evals == 1) return;
    double fd = score(d);
    for (int used = 2; used < evals; ++used) {
      if (fc <= fd) {
        b = d, d = c, fd = fc;
        c = b - kInvPhi * (b - a);
        fc = score(c);
      } else {
        a = c, c = d, fc = fd;
        d = a + kInvPhi * (b - a);
        fd = score(d);
      }
    }
  }

  // initial_step > 0 (the local polish): the first move, on the axis; 0 leaves NLopt's.
  void optimise(nlopt::algorithm alg, int evals, double start, double initial_step) {
    if (evals <= 0) return;
    nlopt::opt opt(alg, 1);
    opt.set_lower_bounds(in.lo);
    opt.set_upper_bounds(in.hi);
    opt.set_min_objective(&Search::callback, this);
    opt.set_maxeval(evals);
    opt.set_xtol_abs(1e-3 * in.unit);
    if (initial_step > 0) opt.set_initial_step(initial_step);
    std::vector<double> x{start};
    double fx = 0.0;
    try {
      opt.optimize(x, fx);
    } catch (const nlopt::roundoff_limited&) {
      // The best point found so far is kept in the cache; nothing to add.
    } catch (const nlopt::forced_stop&) {
    }
    if (failure) std::rethrow_exception(failure);
  }
};

// The tuner's own one-dimensional passes beside NLopt's: a coarse grid and golden section.
constexpr const char* kGrid = "GRID";
constexpr const char* kGolden = "GOLDEN";

// `own` names the tuner's own pass for this role (GRID, GOLDEN), or is null where only NLopt's
// apply (the calibration's search).
nlopt::algorithm algorithm_named(const std::string& name, const char* prefix, const char* role,
                                 const char* own = nullptr) {
  const int a = nlopt_algorithm_from_string(name.c_str());
  if (a < 0 || name.rfind(prefix, 0) != 0)
    throw std::invalid_argument(std::string(role) + " algorithm '" + name +
                                "': expected an NLopt " + prefix +
                                "* name (derivative-free), e.g. " +
                                (std::string(prefix) == "GN_" ? "GN_DIRECT_L" : "LN_BOBYQA") +
                                (own ? std::string(", or ") + own : std::string()));
  return static_cast<nlopt::algorithm>(a);
}

void validate_budget(int global_evals, int local_evals) {
  if (global_evals < 0 || local_evals < 0)
    throw std::invalid_argument("budget: evaluation counts must be >= 0");
  if (global_evals + local_evals == 0)
    throw std::invalid_argument("budget: global_evals + local_evals must be at least 1");
}

// The tuner's search: NLopt's algorithms or its own one-dimensional passes.
void validate_tuner_search(const TunerParams& p) {
  validate_budget(p.global_evals, p.local_evals);
  if (p.global_algorithm != kGrid) algorithm_named(p.global_algorithm, "GN_", "global", kGrid);
  if (p.local_algorithm != kGolden) algorithm_named(p.local_algorithm, "LN_", "local", kGolden);
  if (p.local_algorithm == kGolden && p.local_evals > 0 && p.global_evals == 0)
    throw std::invalid_argument(
        "local algorithm GOLDEN: needs a global pass to bracket it "
        "(global_evals >= 1)");
}

}  // namespace

void validate_search(const std::string& global_algorithm, const std::string& local_algorithm,
                     int global_evals, int local_evals) {
  validate_budget(global_evals, local_evals);
  algorithm_named(global_algorithm, "GN_", "global");
  algorithm_named(local_algorithm, "LN_", "local");
}

void validate(const TunerParams& p) {
  if (!(std::isfinite(p.log10_lo) && std::isfinite(p.log10_hi) && p.log10_lo < p.log10_hi))
    throw std::invalid_argument("tuner bounds: log10_lo must be below log10_hi");
  for (const auto& [key, b] : p.bounds)
    if (!(std::isfinite(b.first) && std::isfinite(b.second) && b.first < b.second))
      throw std::invalid_argument("tuner bounds of '" + key +
                                  "': the lower log10 bound must be below the upper");
  // The search's algorithms and budget first, so that a file wrong in both is named by its search.
  try {
    if (p.global_evals < 0 || p.local_evals < 0 || p.global_evals + p.local_evals == 0)
      validate_tuner_search(p);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("tuner ") + e.what());
  }
  if (p.guard_cycles < 0) throw std::invalid_argument("tuner guard_cycles: expected a count >= 0");
  if (!(std::isfinite(p.guard_margin) && p.guard_margin >= 0))
    throw std::invalid_argument("tuner guard_margin: expected decades >= 0 (0: no margin)");
  if (!(std::isfinite(p.guard_ev_factor) && p.guard_ev_factor >= 0))
    throw std::invalid_argument("tuner guard_ev_factor: expected a number >= 0 (0: no E_v bound)");
  if (p.objective != "Ep" && p.objective != "Ev" && p.objective != "Ec")
    throw std::invalid_argument("tuner objective '" + p.objective + "': expected Ep, Ev or Ec");
  if (p.scale != "log" && p.scale != "linear")
    throw std::invalid_argument("tuner scale '" + p.scale + "': expected log or linear");
  try {
    validate_tuner_search(p);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("tuner ") + e.what());
  }
}

TuneResult tune_gain(const GainObjective& f, const TunerParams& p, Log10Interval in,
                     double run_length_s, const GainGuard& guard) {
  validate(p);
  if (!(std::isfinite(in.lo) && std::isfinite(in.hi) && in.lo < in.hi))
    throw std::invalid_argument("tuner bounds: the lower log10 bound must be below the upper");
  nlopt::srand(1);  // NLopt's random state is per thread: stochastic algorithms stay repeatable
  const Axis axis(in, p.scale == "linear");
  Search s{f, guard, p, axis, run_length_s, {}, {}, {}};
  const double decade = axis.unit;
  // The grid's spacing sets golden section's bracket; after an NLopt pass it is a quarter decade.
  double spacing = 0.25 * decade;
  if (p.global_algorithm == kGrid)
    spacing = s.grid(p.global_evals);
  else
    s.optimise(algorithm_named(p.global_algorithm, "GN_", "global"), p.global_evals,
               0.5 * (axis.lo + axis.hi), 0.0);
  const double start = s.result.found ? axis.x(s.result.best.value) : 0.5 * (axis.lo + axis.hi);
  if (p.local_algorithm == kGolden)
    s.golden(p.local_evals, spacing);
  else  // the local algorithm's first step (a quarter decade) and trust region inside the bounds
    s.optimise(algorithm_named(p.local_algorithm, "LN_", "local"), p.local_evals,
               std::clamp(start, axis.lo + 1e-6 * decade, axis.hi - 1e-6 * decade), 0.25 * decade);
  TuneResult& r = s.result;
  if (r.found) {
    for (const TuneEvaluation& e : r.trace) {
      const double v = e.diverged ? e.value : e.guard_unstable_value;  // NaN: neither
      if (v > r.best.value && !(v >= r.edge_value)) {  // NaN compares false: the first one found
        r.edge_value = v;
        r.edge_reason = e.diverged ? "diverged" : "unstable";
      }
      if (e.guard == "Ev" && e.value > r.best.value && !(e.value >= r.ev_limit_value))
        r.ev_limit_value = e.value;
    }
    const double x = axis.x(r.best.value);
    r.on_bound = (x - axis.lo) / decade < 0.01 || (axis.hi - x) / decade < 0.01;
  }
  return r;
}

}  // namespace rct
