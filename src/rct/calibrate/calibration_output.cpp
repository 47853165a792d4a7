#include "rct/calibrate/calibration_output.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rct/calibrate/residuals_md.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/io/number_text.hpp"
#include "rct/metrics/quantile.hpp"

namespace rct {

namespace {

using namespace calibrate_detail;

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
