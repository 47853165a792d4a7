#include "rct/calibrate/calibration_output.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rct/io/atomic_file.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/io/number_text.hpp"
#include "rct/metrics/quantile.hpp"

namespace rct {

namespace {

std::string fmt(double v) { return format_double(v); }

std::string row_name(const CalibrationSpec& spec, const TargetCell& t) {
  const TableConfig& c = spec.plan.configs[t.config];
  std::string k = paper_key(c.table, c.gains, c.scheme, c.network ? c.signal : "");
  if (!k.empty() && k.back() == '/') k.pop_back();
  return k;
}

double log_ratio(const CellMeasures& m, const PaperValues& p, const std::string& measure) {
  const double ours = measure_value(m, measure);
  return m.diverged || !(ours > 0) ? std::nan("") : std::log10(ours / measure_value(p, measure));
}

std::string column_name(std::string cell) {
  for (char& c : cell)
    if (c == '/' || c == ':') c = '_';
  for (std::size_t i; (i = cell.find("__")) != std::string::npos;) cell.erase(i, 1);
  return "log10_ratio_" + cell;
}

std::string fit_csv(const CalibrationSpec& spec, const CalibrationResult& r) {
  std::ostringstream s;
  s << "evaluation,combination,phase,start";
  for (const FreeParameter& f : spec.free) s << "," << f.key;
  s << ",objective,diverged_rows";
  for (const std::string& c : r.cell_names) s << "," << column_name(c);
  s << "\n";
  std::vector<const CalibrationPoint*> all = {&r.before};
  for (const CalibrationPoint& p : r.evaluations) all.push_back(&p);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const CalibrationPoint& p = *all[i];
    s << i << "," << p.combination << "," << p.phase << "," << p.start;
    for (const std::string& v : p.values) s << "," << csv_cell(v);
    s << "," << fmt(p.objective) << "," << p.diverged;
    for (const double lr : p.log_ratios) s << "," << fmt(lr);
    s << "\n";
  }
  return s.str();
}

std::string profile_csv(const CalibrationSpec& spec, const CalibrationResult& r) {
  std::ostringstream s;
  s << "parameter,value,axis,objective,optimum,identified,combination\n";
  for (const Profile& p : r.profiles) {
    const std::string& best = r.best.values[p.parameter];
    for (std::size_t k = 0; k < p.values.size(); ++k)
      s << spec.free[p.parameter].key << "," << csv_cell(p.values[k]) << "," << fmt(p.axis[k])
        << "," << fmt(p.objective[k]) << "," << (p.values[k] == best ? 1 : 0) << ","
        << (p.identified ? 1 : 0) << "," << p.combinations[k] << "\n";
  }
  return s.str();
}

std::string combinations_csv(const CalibrationSpec& spec, const CalibrationResult& r) {
  std::ostringstream s;
  s << "combination";
  for (const FreeParameter& f : spec.free) s << "," << f.key;
  s << ",objective,starts,converged_starts,evaluations\n";
  for (std::size_t c = 0; c < r.combination_summaries.size(); ++c) {
    const CombinationSummary& m = r.combination_summaries[c];
    s << c;
    for (const std::string& v : m.values) s << "," << csv_cell(v);
    s << "," << fmt(m.objective) << "," << m.starts << "," << m.converged_starts << ","
      << m.evaluations << "\n";
  }
  return s.str();
}

// The Jacobian of the weighted residuals on the unit box (a row per target cell measure), then
// the singular values with their right singular vectors.
std::string identifiability_csv(const CalibrationResult& r) {
  const Identifiability& id = r.identifiability;
  std::ostringstream s;
  s << "kind,name";
  for (const std::string& p : id.parameters) s << "," << p;
  s << "\n";
  for (std::size_t i = 0; i < id.jacobian.size(); ++i) {
    s << "jacobian," << csv_cell(i < r.cell_names.size() ? r.cell_names[i] : std::to_string(i));
    for (const double v : id.jacobian[i]) s << "," << fmt(v);
    s << "\n";
  }
  for (std::size_t k = 0; k < id.singular_values.size(); ++k)
    s << "singular_value," << k << "," << fmt(id.singular_values[k])
      << std::string(id.parameters.size() > 1 ? id.parameters.size() - 1 : 0, ',') << "\n";
  for (const UnseenDirection& d : id.unseen) {
    s << "unseen_direction," << csv_cell(d.text);
    for (const double v : d.direction) s << "," << fmt(v);
    s << "\n";
  }
  return s.str();
}

struct CellRow {
  std::size_t config;
  std::string role, row, measure;
  double target, before, after, lr_before, lr_after;
  double iqr_before, iqr_after;  // log10 decades over seeds
  int seeds, diverged_seeds_after;
};

std::vector<CellRow> cell_rows(const CalibrationSpec& spec, const CalibrationResult& r) {
  std::vector<CellRow> rows;
  const auto add = [&](const char* role, const std::vector<TargetCell>& cells,
                       const std::vector<CellMeasures>& before,
                       const std::vector<CellMeasures>& after, bool fitted_part, bool every) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const TargetCell& t = cells[i];
      for (const char* m : {"Ep", "Ev", "Ec"}) {
        const bool fitted = std::find(t.measures.begin(), t.measures.end(), m) != t.measures.end();
        if (!every && fitted_part != fitted) continue;
        rows.push_back({t.config, role, row_name(spec, t), m, measure_value(t.target, m),
                        before[i].diverged ? std::nan("") : measure_value(before[i], m),
                        after[i].diverged ? std::nan("") : measure_value(after[i], m),
                        log_ratio(before[i], t.target, m), log_ratio(after[i], t.target, m),
                        measure_iqr(before[i], m), measure_iqr(after[i], m), after[i].seeds,
                        after[i].diverged_seeds});
      }
    }
  };
  // The target rows' fitted measures, their other measures, then every measure of the other rows.
  add("fitted", spec.targets, r.targets_before, r.targets_after, true, false);
  add("held-out", spec.targets, r.targets_before, r.targets_after, false, false);
  // Held-out rows that an earlier calibration fitted (the experiment marks them) are no test.
  std::vector<TargetCell> held, earlier;
  std::vector<CellMeasures> held_b, held_a, earlier_b, earlier_a;
  for (std::size_t i = 0; i < spec.held_out.size(); ++i) {
    const bool fitted_before = !spec.plan.configs[spec.held_out[i].config].fitted.empty();
    (fitted_before ? earlier : held).push_back(spec.held_out[i]);
    (fitted_before ? earlier_b : held_b).push_back(r.held_before[i]);
    (fitted_before ? earlier_a : held_a).push_back(r.held_after[i]);
  }
  add("held-out", held, held_b, held_a, false, true);
  add("earlier", earlier, earlier_b, earlier_a, false, true);
  return rows;
}

std::string cells_csv(const CalibrationSpec& spec, const std::vector<CellRow>& rows) {
  std::ostringstream s;
  s << "role,table,gains,scheme,signal,measure,target,before,after,log10_ratio_before,"
       "log10_ratio_after,seeds,seed_iqr_before,seed_iqr_after,diverged_seeds_after\n";
  for (const CellRow& c : rows) {
    const TableConfig& t = spec.plan.configs[c.config];
    s << c.role << "," << t.table << "," << t.gains << "," << t.scheme << ","
      << (t.network ? t.signal : "") << "," << c.measure << "," << fmt(c.target) << ","
      << fmt(c.before) << "," << fmt(c.after) << "," << fmt(c.lr_before) << "," << fmt(c.lr_after)
      << "," << c.seeds << "," << fmt(c.iqr_before) << "," << fmt(c.iqr_after) << ","
      << c.diverged_seeds_after << "\n";
  }
  return s.str();
}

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

std::string residuals_md(const CalibrationSpec& spec, const CalibrationResult& r,
                         const std::vector<CellRow>& rows, double wall_s) {
  std::ostringstream s;
  s << "# Calibration: `" << spec.source << "`\n\n"
    << "Experiment `" << spec.plan.source << "`, targets from `" << spec.targets_source
    << "`; network rows run "
    << (spec.eta_tuned ? "with η tuned as in `rct reproduce`" : "at the target values' own η and α")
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
  int starts = 0, converged = 0;
  for (const CombinationSummary& c : r.combination_summaries) {
    starts += c.starts;
    converged += c.converged_starts;
  }
  if (starts > 0)
    s << "- Local starts: " << converged << " of " << starts << " stopped on the tolerances"
      << (converged < starts ? " (**the others on the evaluation cap**: raise local_evals)" : "")
      << "\n";
  const bool any_network =
      std::any_of(spec.targets.begin(), spec.targets.end(),
                  [&](const TargetCell& t) { return spec.plan.configs[t.config].network; });
  if (spec.seeds > 1 && !any_network)
    s << "- Seeds: " << spec.seeds << " asked for, but no target row has a network: one run each\n";
  if (spec.seeds > 1 && any_network)
    s << "- Seeds: network rows run at " << spec.seeds
      << " network seeds (each row's network.seed and the next ones); a cell's log ratio is the "
         "median over them. The objective's seed noise at the optimum (the cells' seed IQRs "
         "combined as the objective combines log ratios): "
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

std::vector<Assignment> with_fitted_marks(ExperimentPlan& plan, const CalibrationSpec& spec,
                                          const CalibrationResult& r) {
  std::vector<std::pair<std::size_t, const TargetCell*>> marked;
  for (const TargetCell& t : spec.targets) marked.emplace_back(t.config, &t);
  for (const auto& [row, target] : spec.duplicates) marked.emplace_back(row, &spec.targets[target]);
  for (const auto& [row, target] : marked) {
    const TargetCell& t = *target;
    std::vector<std::string>& f = plan.configs[row].fitted;
    for (const std::string& m : t.measures)
      if (std::find(f.begin(), f.end(), m) == f.end()) f.push_back(m);
    std::sort(f.begin(), f.end(), [](const std::string& a, const std::string& b) {
      const auto rank = [](const std::string& x) { return x == "Ep" ? 0 : x == "Ev" ? 1 : 2; };
      return rank(a) < rank(b);
    });
  }
  // The eta scale is the experiment's own key, not a [base] one. A key the experiment's [base]
  // already sets is replaced, not repeated.
  const std::vector<Assignment> all = fitted_assignments(spec, r);  // in the order of spec.free
  std::vector<Assignment> fitted;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (spec.free[i].experiment_key)
      plan.paper_eta_scale = parse_finite(all[i].value);
    else
      fitted.push_back(all[i]);
  }
  std::vector<Assignment> base;
  for (const Assignment& a : plan.base)
    if (std::none_of(fitted.begin(), fitted.end(),
                     [&](const Assignment& f) { return f.key == a.key; }))
      base.push_back(a);
  plan.base = base;
  return fitted;
}

}  // namespace

void write_calibration(const std::filesystem::path& out, const CalibrationSpec& spec,
                       const CalibrationResult& result, double wall_s,
                       const std::optional<std::filesystem::path>& experiment_out) {
  const std::vector<CellRow> rows = cell_rows(spec, result);
  ExperimentPlan plan = spec.plan;
  const std::vector<Assignment> fitted = with_fitted_marks(plan, spec, result);
  const std::string header =
      "# Written by `rct calibrate " + spec.source + "`: the experiment " + spec.plan.source +
      " with the fitted values of its free parameters\n# (objective " +
      short_number(result.before.objective, 3) + " before, " +
      short_number(result.best.objective, 3) +
      " after; see residuals.md). Rows marked `fitted` were targets of a calibration.\n";
  std::vector<std::pair<std::filesystem::path, std::string>> files = {
      {out / "fit.csv", fit_csv(spec, result)},
      {out / "profile.csv", profile_csv(spec, result)},
      {out / "cells.csv", cells_csv(spec, rows)},
      {out / "combinations.csv", combinations_csv(spec, result)},
      {out / "identifiability.csv", identifiability_csv(result)},
      {out / "residuals.md", residuals_md(spec, result, rows, wall_s)},
      {out / "best.toml", experiment_toml(plan, fitted, out, header)}};
  if (experiment_out)
    files.emplace_back(
        *experiment_out,
        experiment_toml(plan, fitted,
                        experiment_out->has_parent_path() ? experiment_out->parent_path() : ".",
                        header));
  for (const auto& [path, content] : files) write_file_atomically(path, content);
}

}  // namespace rct
