#include "rct/calibrate/profiles.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <tuple>

#include "rct/batch/job_pool.hpp"
#include "rct/calibrate/local_search.hpp"
#include "rct/io/number_text.hpp"

namespace rct::calibrate_detail {

double grid_value(const FreeParameter& f, int k, int points) {
  const double lo = f.to_axis(f.lo), hi = f.to_axis(f.hi);
  return lo + (hi - lo) * k / (points - 1);
}

// True profiles. A continuous parameter is held at each of its grid points while the other
// continuous ones are re-optimised (from each near combination's best); a discrete one takes,
// per value, the best combination holding it. A profile point better than the optimum moves the
// optimum there and the profiles are drawn again, up to profile_rounds times.
// One profile job per (continuous parameter, near combination): it walks the grid outward from
// the optimum, each point's re-optimisation starting from its neighbour's solution (a
// continuation, as profile likelihoods are traced), and fills one point per grid value.
ProfileGrid draw_profiles(const SearchContext& ctx, CalibrationResult& result) {
  const CalibrationSpec& spec = ctx.spec;
  const CalibrationSearch& S = spec.search;
  const Evaluator& eval = ctx.eval;
  ProfileGrid out;
  std::vector<ProfileGrid::Job>& profile_jobs = out.jobs;
  std::vector<std::vector<CalibrationPoint>>& job_best = out.best;  // per job, per grid point
  const auto grid = [&](const FreeParameter& f, int k) {
    return grid_value(f, k, S.profile_points);
  };
  for (result.profile_rounds = 1;; ++result.profile_rounds) {
    // The objective's seed noise at the (possibly moved) optimum, and the rise that counts as
    // pinned down.
    result.seed_noise = eval.seed_noise(result.best);
    result.threshold = std::max(S.identified_rise, result.seed_noise);
    std::vector<std::size_t> near;
    for (std::size_t c = 0; c < result.combination_summaries.size(); ++c)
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
    for (const std::size_t i : ctx.continuous)
      for (const std::size_t c : near) profile_jobs.push_back({i, c});
    job_best.assign(profile_jobs.size(), {});
    std::vector<std::vector<CalibrationPoint>> job_points(profile_jobs.size());
    run_jobs(profile_jobs.size(), std::max(1, ctx.jobs), [&](std::size_t k) {
      const ProfileGrid::Job& j = profile_jobs[k];
      const FreeParameter& f = spec.free[j.parameter];
      const std::vector<std::string> origin =
          j.combination == result.best.combination
              ? result.best.values
              : result.combination_summaries[j.combination].values;
      std::vector<std::size_t> others;
      for (const std::size_t d : ctx.continuous)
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
        LocalSearch s{.eval = eval,
                      .spec = spec,
                      .combination = j.combination,
                      .values = v,
                      .dims = others,
                      .cell_jobs = 1,
                      .on_point = ctx.on_point,
                      .phase = "profile"};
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
      LocalSearch s{.eval = eval,
                    .spec = spec,
                    .combination = from.combination,
                    .values = from.values,
                    .dims = ctx.continuous,
                    .cell_jobs = std::max(1, ctx.jobs),
                    .on_point = ctx.on_point,
                    .phase = "polish"};
      nlopt::srand(1);
      s.refine(S.local_evals, s.axes_of(from.values));
      result.best = s.points[s.best].objective < from.objective ? s.points[s.best] : from;
      for (CalibrationPoint& p : s.points) result.evaluations.push_back(std::move(p));
    }
    CombinationSummary& cs = result.combination_summaries[result.best.combination];
    cs.objective = result.best.objective;
    cs.values = result.best.values;
  }
  return out;
}

std::vector<Profile> profiles_of(const SearchContext& ctx, const Combinations& combos,
                                 const ProfileGrid& grid_points, const CalibrationResult& result) {
  const CalibrationSpec& spec = ctx.spec;
  const CalibrationSearch& S = spec.search;
  const std::vector<ProfileGrid::Job>& profile_jobs = grid_points.jobs;
  const std::vector<std::vector<CalibrationPoint>>& job_best = grid_points.best;
  const auto grid = [&](const FreeParameter& f, int k) {
    return grid_value(f, k, S.profile_points);
  };
  std::vector<Profile> profiles;
  for (std::size_t i = 0; i < spec.free.size(); ++i) {
    const FreeParameter& f = spec.free[i];
    Profile pr;
    pr.parameter = i;
    const std::string& bv = result.best.values[i];
    if (f.discrete) {
      for (std::size_t k = 0; k < f.values.size(); ++k) {
        double best = INFINITY;
        std::size_t at = 0;
        for (std::size_t c = 0; c < combos.every.size(); ++c) {
          const double o = result.combination_summaries[combos.representative[c]].objective;
          if (combos.every[c][i] == f.values[k] && o < best) {
            best = o;
            at = combos.representative[c];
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
    profiles.push_back(pr);
  }
  return profiles;
}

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

}  // namespace rct::calibrate_detail
