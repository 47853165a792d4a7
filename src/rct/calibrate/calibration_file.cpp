#include "rct/calibrate/calibration_file.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <set>

#include "rct/calibrate/calibration_format.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/tune/gain_tuner.hpp"

namespace rct {

namespace {

// Keys every row sets itself (from its table, gains, scheme, signal and eta): a fitted value in
// [base] would be overwritten, so they cannot be free.
const std::set<std::string> kRowKeys = {"scheme",   "signal",   "gains.set",
                                        "gains.kp", "gains.kd", "learning.eta"};

void check_value(const CalibrationSpec& spec, const std::vector<TargetCell>& cells,
                 const std::string& key, const std::string& value, const std::string& at) {
  for (const TargetCell& c : cells) {
    RunConfig cfg = spec.plan.configs[c.config].config;
    try {
      set_parameter(cfg, key, value);
      validate(cfg);
    } catch (const ConfigError& e) {
      throw ConfigError(at + ": value " + value + ": " + e.what());
    }
  }
}

// A free paper_eta_scale needs network targets run at the paper's eta, and that eta must be the
// one the experiment's reproduction scales (its paper_values), or best.toml would apply the
// fitted factor to another eta.
void check_eta_scale_targets(const CalibrationSpec& spec, const std::string& at) {
  if (spec.gain_tuned) throw ConfigError(at + ": scales the paper's eta, but eta = \"tuned\"");
  bool network = false;
  for (const TargetCell& t : spec.targets) {
    const TableConfig& c = spec.plan.configs[t.config];
    if (!c.network) continue;
    network = true;
    if (!c.paper || !c.paper->eta || *c.paper->eta != *t.target.eta)
      throw ConfigError(at + ": target " + paper_key(c.table, c.gains, c.scheme, c.signal) +
                        ": its eta in " + spec.targets_source +
                        " is not the experiment's paper_values eta, which best.toml would scale");
  }
  if (!network) throw ConfigError(at + ": no target is a network row at the paper's eta");
}

// A [[target]] row resolved: the experiment's row it names, its values, and checks.
TargetCell resolve_target(const CalibrationSpec& spec, const TargetRow& row,
                          const std::map<std::string, PaperValues>& values) {
  const std::string& at = row.site.line;
  TargetCell cell = row.cell;
  if (cell.measures.empty()) cell.measures = {"Ep", "Ev", "Ec"};
  const bool network = scheme_has_network(row.scheme);
  const std::string row_name =
      paper_key(row.table, row.gains, row.scheme, network ? row.signal : "");
  bool found = false;
  for (std::size_t i = 0; i < spec.plan.configs.size() && !found; ++i) {
    const TableConfig& c = spec.plan.configs[i];
    if (c.table == row.table && c.gains == row.gains && c.scheme == row.scheme &&
        (!network || c.signal == row.signal)) {
      cell.config = i;
      found = true;
    }
  }
  if (!found)
    throw ConfigError(at + ": target " + row_name + ": no such row in " + spec.plan.source);
  const auto it = values.find(row_name);
  if (it == values.end())
    throw ConfigError(at + ": target " + row_name + ": no values in " + spec.targets_source);
  cell.target = it->second;
  for (const std::string& m : cell.measures) {
    const double v = measure_value(cell.target, m);
    if (!(v > 0) || !std::isfinite(v))
      throw ConfigError(at + ": target " + row_name + ": its " + m + " in " + spec.targets_source +
                        " is not a positive number");
  }
  if (network && !spec.gain_tuned && !cell.target.eta)
    throw ConfigError(at + ": target " + row_name + ": eta = \"paper\" but " + spec.targets_source +
                      " gives no eta for it");
  return cell;
}

// Held out: every row that is no target, has values (and, at the paper's eta, an eta for a
// network row) and repeats no target row (those are marked as duplicates).
void hold_out(CalibrationSpec& spec, const std::map<std::string, PaperValues>& values) {
  for (std::size_t i = 0; i < spec.plan.configs.size(); ++i) {
    const TableConfig& c = spec.plan.configs[i];
    if (std::any_of(spec.targets.begin(), spec.targets.end(),
                    [&](const TargetCell& t) { return t.config == i; }))
      continue;
    bool duplicate = false;
    for (std::size_t t = 0; t < spec.targets.size() && !duplicate; ++t)
      if (config_identity(spec.plan.configs[spec.targets[t].config]) == config_identity(c)) {
        spec.duplicates.emplace_back(i, t);
        duplicate = true;
      }
    if (duplicate) continue;
    const auto it = values.find(paper_key(c.table, c.gains, c.scheme, c.network ? c.signal : ""));
    if (it == values.end() || (c.network && !spec.gain_tuned && !it->second.eta)) continue;
    spec.held_out.push_back(TargetCell{i, {"Ep", "Ev", "Ec"}, 1.0, it->second});
  }
}

// A key the calibration sets on every row (`role`: "free" or "fixed"): one that no row sets itself,
// neither by its table, gains, scheme and eta nor in its own `set`.
void check_row_free_key(const CalibrationSpec& spec, const std::string& key, const std::string& at,
                        const char* role) {
  if (kRowKeys.count(key))
    throw ConfigError(at + ": set by every row of the experiment itself; it cannot be " + role);
  for (const TableConfig& c : spec.plan.configs)
    for (const Assignment& a : c.own)
      if (a.key == key)
        throw ConfigError(at + ": row " + a.origin + " sets it itself; it cannot be " + role);
}

// A [free] entry resolved: a run parameter (or paper_eta_scale) no row sets itself, its range or
// choices valid in every configuration the calibration runs.
FreeParameter resolve_free(const CalibrationSpec& spec, const FreeRow& row,
                           const std::vector<TargetCell>& all) {
  FreeParameter p = row.p;
  const std::string& key = p.key;
  const std::string at = row.site.line + ": " + row.site.key;
  p.experiment_key = key == kPaperEtaScaleKey;
  if (!p.experiment_key) try {
      get_parameter(RunConfig(), key);
    } catch (const ConfigError&) {
      throw ConfigError(at + ": unknown parameter (see `rct params` or " +
                        std::string(kPaperEtaScaleKey) + ")");
    }
  check_row_free_key(spec, key, at, "free");
  p.log_scale = row.scale == "log";
  if (p.experiment_key) {
    // Not a run parameter: a positive factor on every network row's paper eta.
    if (p.discrete || !row.has_lo || !row.has_hi)
      throw ConfigError(at + ": expected { lo = , hi = , scale = } (a continuous factor)");
    if (!(p.lo > 0) || !(p.lo < p.hi))
      throw ConfigError(at + ": expected 0 < lo < hi (a factor on the paper's eta)");
    check_eta_scale_targets(spec, at);
  } else if (p.discrete) {
    if (row.has_lo || row.has_hi) throw ConfigError(at + ": give either values or lo/hi, not both");
    p.log_scale = false;
    for (const std::string& v : p.values) check_value(spec, all, key, v, at);
  } else {
    if (!row.has_lo || !row.has_hi) throw ConfigError(at + ": expected lo and hi (or values)");
    if (!(p.lo < p.hi)) throw ConfigError(at + ": lo must be below hi");
    if (p.log_scale && !(p.lo > 0)) throw ConfigError(at + ": a log scale needs lo > 0");
    // The key must take fractional values, and the whole range must be valid.
    try {
      RunConfig probe;
      set_parameter(probe, key, "0.5");
    } catch (const ConfigError&) {
      throw ConfigError(at + ": takes whole numbers or names: give it as values = [...]");
    }
    for (const double v : {p.lo, p.hi, p.from_axis(0.5 * (p.to_axis(p.lo) + p.to_axis(p.hi)))})
      check_value(spec, all, key, format_double(v), at);
  }
  return p;
}

// [fixed]: each key a run parameter no row sets itself and not also free, its value valid in every
// row (refused at the calibration file's line). The plan is then read again with them in its
// [base], so the rows are resolved exactly as best.toml's will be.
void apply_fixed(CalibrationSpec& spec, const std::vector<Assignment>& fixed,
                 const std::vector<FreeRow>& free, const std::filesystem::path& experiment) {
  if (fixed.empty()) return;
  for (const Assignment& a : fixed) {
    const std::string at = a.origin + ": fixed." + a.key;
    try {
      get_parameter(RunConfig(), a.key);
    } catch (const ConfigError&) {
      throw ConfigError(at + ": unknown parameter (see `rct params`)");
    }
    check_row_free_key(spec, a.key, at, "fixed");
    if (std::any_of(free.begin(), free.end(), [&](const FreeRow& r) { return r.p.key == a.key; }))
      throw ConfigError(at + ": also in [free]: a parameter is fitted or fixed, not both");
    for (const TableConfig& c : spec.plan.configs) {
      RunConfig probe = c.config;
      try {
        set_parameter(probe, a.key, a.value);
        fit_to_arm(probe);
        validate(probe);
      } catch (const ConfigError& e) {
        throw ConfigError(at + ": value " + a.value + ": " + e.what());
      }
    }
  }
  spec.plan = load_plan(experiment, {}, fixed);
  spec.fixed = fixed;
}

// [quick]'s `free`: every key a [free] one; with --quick only those are fitted.
void keep_quick_free(CalibrationSpec& spec, const SearchPart& q, bool quick) {
  std::vector<FreeParameter> kept;
  for (const std::string& k : q.free) {
    const auto it = std::find_if(spec.free.begin(), spec.free.end(),
                                 [&](const FreeParameter& p) { return p.key == k; });
    if (it == spec.free.end())
      throw ConfigError(q.free_at + ": quick.free: '" + k + "' is not a [free] key");
    kept.push_back(*it);
  }
  if (quick && !kept.empty()) spec.free = kept;
}

// The experiment, and the values file its targets come from.
void read_experiment(CalibrationSpec& spec, const CalibrationFile& f,
                     const std::filesystem::path& file) {
  if (!f.experiment)
    throw ConfigError(spec.source + ": experiment: missing (the experiment file to calibrate)");
  const std::filesystem::path experiment = (file.parent_path() / *f.experiment).lexically_normal();
  spec.plan = load_plan(experiment, {});
  apply_fixed(spec, f.fixed, f.free ? *f.free : std::vector<FreeRow>{}, experiment);
  if (f.targets)
    spec.targets_source = (file.parent_path() / *f.targets).lexically_normal().string();
  else if (!spec.plan.paper_values.empty())
    spec.targets_source = spec.plan.paper_values.string();
  else
    throw ConfigError(spec.source + ": targets: missing, and the experiment names no paper_values");
}

}  // namespace

CalibrationSpec load_calibration(const std::filesystem::path& file, bool quick) {
  const std::string name = file.string();
  const auto text = read_text_file(file);
  if (!text) throw ConfigError("cannot read calibration file " + name);
  const toml::table doc = parse_toml(*text, name);
  CalibrationFile f;
  calibration_format().read(doc, f, document_site(name));
  CalibrationSpec spec;
  spec.source = name;
  spec.gain_tuned = f.gain_tuned;
  if (f.seeds) spec.seeds = *f.seeds;
  read_experiment(spec, f, file);
  const std::map<std::string, PaperValues> values = read_paper_values(spec.targets_source);

  if (!f.target || f.target->empty())
    throw ConfigError(name + ": expected [[target]] entries (the cells to fit)");
  for (const TargetRow& row : *f.target) {
    spec.targets.push_back(resolve_target(spec, row, values));
    for (std::size_t t = 0; t + 1 < spec.targets.size(); ++t)
      if (spec.targets[t].config == spec.targets.back().config)
        throw ConfigError(row.site.line + ": target " +
                          paper_key(row.table, row.gains, row.scheme,
                                    scheme_has_network(row.scheme) ? row.signal : "") +
                          ": listed twice");
  }
  hold_out(spec, values);

  if (f.search) spec.search = read_search(*f.search, f.search_site, spec.search, false).search;
  std::optional<SearchPart> q;
  if (f.quick) {
    q = read_search(*f.quick, f.quick_site, spec.search, true);
    if (quick && q->seeds) spec.seeds = *q->seeds;  // [quick] may run fewer network seeds
    if (quick) spec.search = q->search;
  }

  if (!f.free || f.free->empty())
    throw ConfigError(name + ": expected a [free] table (the parameters to fit)");
  std::vector<TargetCell> all = spec.targets;
  all.insert(all.end(), spec.held_out.begin(), spec.held_out.end());
  for (const FreeRow& row : *f.free) spec.free.push_back(resolve_free(spec, row, all));
  if (q) keep_quick_free(spec, *q, quick);
  return spec;
}

}  // namespace rct
