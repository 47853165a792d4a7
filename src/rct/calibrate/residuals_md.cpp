#include "rct/calibrate/residuals_md.hpp"

#include <cmath>
#include <sstream>

#include "rct/io/number_text.hpp"
#include "rct/metrics/quantile.hpp"

namespace rct::calibrate_detail {

namespace {

// Median of |log10 ratio|; NaN (diverged) counts as infinitely far.
double median_abs(std::vector<double> v) {
  for (double& x : v) x = std::isnan(x) ? INFINITY : std::abs(x);
  return quantile(v, 0.5);
}

std::string ratio_text(double lr) { return std::isnan(lr) ? "diverged" : short_number(lr, 3); }
std::string value_text(double v) { return std::isnan(v) ? "diverged" : short_number(v); }

// The profile's values within `rise` of the optimum: a range for a continuous parameter, the
// list for a discrete one.
std::string band(const FreeParameter& f, const Profile& p, const CalibrationResult& r,
                 double rise) {
  if (!f.discrete) {
    const std::string lo = short_number(parse_finite(p.band_lo), 3);
    const std::string hi = short_number(parse_finite(p.band_hi), 3);
    return lo == hi ? lo : lo + " … " + hi;
  }
  std::string s;
  for (std::size_t k = 0; k < p.values.size(); ++k)
    if (p.objective[k] <= r.best.objective + rise) s += (s.empty() ? "" : ", ") + p.values[k];
  return s;
}

}  // namespace

std::string residuals_md(const CalibrationSpec& spec, const CalibrationResult& r,
                         const std::vector<CellRow>& rows, double wall_s) {
  std::ostringstream s;
  s << "# Calibration: `" << spec.source << "`\n\n"
    << "Experiment `" << spec.plan.source << "`, targets from `" << spec.targets_source
    << "`; network rows run "
    << (spec.gain_tuned ? "with η tuned as in `rct reproduce`"
                        : "at the target values' own η and α")
    << ". Objective: the weighted RMS over " << r.cell_names.size()
    << " target measures of log10(ours / target); a diverged row scores "
    << short_number(spec.search.diverged_log_ratio) << "–"
    << short_number(spec.search.diverged_log_ratio + 1) << " per measure.\n\n"
    << "- Objective: **" << short_number(r.before.objective, 3) << " before → "
    << short_number(r.best.objective, 3) << " after**\n"
    << "- Search: " << r.combinations << " combinations of the discrete choices ("
    << r.distinct_combinations << " distinct); per combination " << spec.search.global_algorithm
    << " " << spec.search.global_evals << " evaluations over the continuous parameters, then "
    << spec.search.local_algorithm << " from up to " << spec.search.local_starts
    << " distinct best points of that pass, each run stopping when its steps fall below "
    << short_number(spec.search.xtol) << " of every range and restarted from its result until a "
    << "restart improves the objective by less than " << short_number(spec.search.ftol)
    << " (at most " << spec.search.local_evals << " evaluations a start); "
    << r.evaluations.size() + 1 << " points, " << r.simulations << " simulations, "
    << short_number(wall_s, 3) << " s\n";
  if (!spec.fixed.empty()) {
    s << "- Fixed, not fitted (the calibration file's [fixed]):";
    for (std::size_t i = 0; i < spec.fixed.size(); ++i)
      s << (i ? ", `" : " `") << spec.fixed[i].key << "` = " << spec.fixed[i].value;
    s << "\n";
  }
  int starts = 0, converged = 0;
  for (const CombinationSummary& c : r.combination_summaries) {
    starts += c.starts;
    converged += c.converged_starts;
  }
  if (starts > 0)
    s << "- Local starts: " << converged << " of " << starts << " stopped on the tolerances"
      << (converged < starts ? " (**the others on the evaluation cap**: raise local_evals)" : "")
      << "\n";
  const bool any_seeded =
      std::any_of(spec.targets.begin(), spec.targets.end(),
                  [&](const TargetCell& t) { return spec.plan.configs[t.config].seeded; });
  if (spec.seeds > 1 && !any_seeded)
    s << "- Seeds: " << spec.seeds
      << " asked for, but no target row draws from a seed (a network, Lewis' weights, "
         "measurement noise): one run each\n";
  if (spec.seeds > 1 && any_seeded)
    s << "- Seeds: rows that draw from a seed run at " << spec.seeds
      << " seeds (each row's run seeds and the next ones: network.seed, lewis.seed, "
         "sensing.seed); a cell's log ratio is the median over them. The objective's seed noise "
         "at the optimum (the cells' seed IQRs combined as the objective combines log ratios): "
      << short_number(r.seed_noise, 3) << "\n";
  s << "- Pinned-down threshold: " << short_number(r.threshold, 3)
    << (r.threshold > spec.search.identified_rise
            ? " (the seed noise, above identified_rise " +
                  short_number(spec.search.identified_rise) + ")"
            : " (identified_rise)")
    << "\n";
  std::size_t n_cells = r.cell_names.size(), n_continuous = 0;
  for (const FreeParameter& f : spec.free) n_continuous += f.discrete ? 0 : 1;
  if (spec.free.size() >= n_cells)
    s << "- **Warning: " << spec.free.size() << " free parameters for " << n_cells
      << " target cells**: at least as many knobs as numbers fitted, so a close fit says little "
         "about the values; read the profiles and the identifiability section\n";
  if (r.profile_combinations_dropped > 0)
    s << "- **Warning: " << r.profile_combinations_dropped
      << " combinations within the threshold of the optimum were left out of the profiles** "
         "(profile_combinations = "
      << spec.search.profile_combinations
      << "): the continuous profiles may lie above the true ones, their intervals too narrow and "
         "their pinned-down verdicts too strong\n";
  if (r.identifiability.rank < int(n_continuous))
    s << "- **Warning: the targets see " << r.identifiability.rank << " of " << n_continuous
      << " continuous directions at the optimum** (see Local identifiability)\n";
  std::vector<double> fb, fa, hb, ha;
  bool any_earlier = false;
  for (const CellRow& c : rows) {
    if (c.role == "earlier") {
      any_earlier = true;
      continue;
    }
    (c.role == "fitted" ? fb : hb).push_back(c.lr_before);
    (c.role == "fitted" ? fa : ha).push_back(c.lr_after);
  }
  s << "- Median |log10(ours / target)|: fitted cells " << short_number(median_abs(fb), 3) << " → "
    << short_number(median_abs(fa), 3) << " (" << fb.size() << " cells)";
  if (!hb.empty())
    s << "; held-out cells " << short_number(median_abs(hb), 3) << " → "
      << short_number(median_abs(ha), 3) << " (" << hb.size() << " cells)";
  s << "\n- Profiles: drawn " << r.profile_rounds << " time" << (r.profile_rounds == 1 ? "" : "s");
  if (r.profile_rounds > 1)
    s << " (a profile point improved on the search's optimum; the optimum moved there and the "
         "profiles were drawn again)";
  if (r.profile_improvement > 0)
    s << "; **not converged**: the last profile still has a point "
      << short_number(r.profile_improvement, 3) << " below the optimum reported here";
  s << "\n";
  if (r.distinct_combinations > 1) {
    std::vector<std::size_t> order(r.combination_summaries.size());
    for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return r.combination_summaries[a].objective < r.combination_summaries[b].objective;
    });
    const double margin =
        r.combination_summaries[order[1]].objective - r.combination_summaries[order[0]].objective;
    s << "\n## Discrete choices\n\nThe best objective each combination reached "
         "(`combinations.csv` has all "
      << order.size() << "). The best won by **" << short_number(margin, 3) << "** over the next, "
      << (margin >= r.threshold ? "more than" : "**less than**") << " the threshold "
      << short_number(r.threshold, 3) << (margin >= r.threshold ? "." : ": a tie, not a choice.")
      << "\n\n| rank |";
    for (const FreeParameter& f : spec.free)
      if (f.discrete) s << " `" << f.key << "` |";
    s << " objective | above the best | local starts converged |\n|---|";
    for (const FreeParameter& f : spec.free)
      if (f.discrete) s << "---|";
    s << "---|---|---|\n";
    for (std::size_t k = 0; k < std::min<std::size_t>(order.size(), 10); ++k) {
      const CombinationSummary& c = r.combination_summaries[order[k]];
      s << "| " << k + 1 << " |";
      for (std::size_t i = 0; i < spec.free.size(); ++i)
        if (spec.free[i].discrete) s << " " << c.values[i] << " |";
      s << " " << short_number(c.objective, 3) << " | "
        << short_number(c.objective - r.best.objective, 3) << " | " << c.converged_starts << "/"
        << c.starts << " |\n";
    }
  }
  s << "\n## Fitted values\n\n"
    << "Each profile re-optimises the other continuous parameters at every one of its points (by "
    << spec.search.local_algorithm << ", within every combination of the discrete choices whose "
    << "best is within the threshold of the optimum, at most " << spec.search.profile_combinations
    << "); a discrete parameter's profile is the best combination holding each of its values. A "
       "parameter is *pinned down* when its profile rises by at least the threshold ("
    << short_number(r.threshold, 3)
    << ") within its bounds; the interval is where the profile stays within the threshold of the "
       "optimum (crossings interpolated between profile points).\n\n"
    << "| parameter | before | fitted | bounds | on a bound | profile rise | pinned down | within "
    << short_number(r.threshold, 3) << " of the optimum |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (const Profile& p : r.profiles) {
    const FreeParameter& f = spec.free[p.parameter];
    std::string bounds;
    if (f.discrete) {
      for (const std::string& v : f.values) bounds += (bounds.empty() ? "{" : ", ") + v;
      bounds += "}";
    } else {
      bounds = "[" + short_number(f.lo) + ", " + short_number(f.hi) + "] " +
               (f.log_scale ? "log" : "linear");
    }
    s << "| `" << f.key << "` | " << r.before.values[p.parameter] << " | "
      << r.best.values[p.parameter] << " | " << bounds << " | "
      << (p.bound.empty() ? "no" : "**" + p.bound + " bound**") << " | " << short_number(p.rise, 3)
      << " | " << (p.identified ? "yes" : "**no**") << " | " << band(f, p, r, r.threshold)
      << " |\n";
  }
  const Identifiability& id = r.identifiability;
  if (!id.parameters.empty()) {
    s << "\n## Local identifiability\n\n"
      << "The Jacobian of the weighted residuals (each target cell's log ratio times "
         "√(weight / total weight): their norm is the objective) with respect to the continuous "
         "parameters on their axes scaled to [0, 1] over their bounds, by central differences "
         "(step "
      << short_number(spec.search.jacobian_step)
      << " of each range) at the optimum (`identifiability.csv`). A singular value below the "
         "threshold ("
      << short_number(r.threshold, 3)
      << ") is a direction along which moving across a whole range changes the objective by less "
         "than the threshold, to first order.\n\n- Singular values: ";
    for (std::size_t k = 0; k < id.singular_values.size(); ++k)
      s << (k ? ", " : "") << short_number(id.singular_values[k], 3);
    s << " (" << id.rank << " of " << id.parameters.size() << " at or above the threshold; "
      << n_cells << " target cells)\n";
    if (id.unseen.empty()) s << "- Every direction is seen by the targets.\n";
    for (const UnseenDirection& d : id.unseen)
      s << "- Not seen (singular value " << short_number(d.singular_value, 3) << "): " << d.text
        << "\n";
  }
  const bool seeded = spec.seeds > 1;
  const auto table = [&](const char* title, const char* role) {
    s << "\n## " << title << "\n\n"
      << "| row | measure | target | ours before | ours after | log10 ratio before | after |"
      << (seeded ? " seed IQR after (decades) |" : "") << "\n"
      << "|---|---|---|---|---|---|---|" << (seeded ? "---|" : "") << "\n";
    for (const CellRow& c : rows)
      if (c.role == role) {
        s << "| " << c.row << " | " << c.measure << " | " << short_number(c.target) << " | "
          << value_text(c.before) << " | " << value_text(c.after) << " | "
          << ratio_text(c.lr_before) << " | " << ratio_text(c.lr_after) << " |";
        if (seeded)
          s << " " << (c.seeds > 1 ? short_number(c.iqr_after, 3) : "—")
            << (c.diverged_seeds_after ? " (" + std::to_string(c.diverged_seeds_after) + "/" +
                                             std::to_string(c.seeds) + " diverged)"
                                       : "")
            << " |";
        s << "\n";
      }
  };
  table("Target cells (fitted)", "fitted");
  if (!hb.empty()) table("Held-out cells (predicted, not fitted)", "held-out");
  if (any_earlier)
    table("Cells an earlier calibration fitted (not free here; neither fitted nor held out)",
          "earlier");
  if (!spec.duplicates.empty()) {
    s << "\nRows that repeat a target row exactly, counted once as that target: ";
    for (std::size_t i = 0; i < spec.duplicates.size(); ++i) {
      const TableConfig& c = spec.plan.configs[spec.duplicates[i].first];
      s << (i ? ", " : "") << c.table << "/" << c.gains << "/" << c.scheme
        << (c.network ? "/" + c.signal : "");
    }
    s << ".\n";
  }
  return s.str();
}

}  // namespace rct::calibrate_detail
