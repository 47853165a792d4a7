#include "rct/calibrate/calibration_file.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <set>

#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/tune/gain_tuner.hpp"

namespace rct {

namespace {

// Keys every row sets itself (from its table, gains, scheme, signal and eta): a fitted value in
// [base] would be overwritten, so they cannot be free.
const std::set<std::string> kRowKeys = {"scheme",   "signal",   "gains.set",
                                        "gains.kp", "gains.kd", "learning.eta"};

int count_of(const toml::node& n, const std::string& at) {
  const auto v = n.value<double>();
  if (!v || *v < 0 || *v != std::floor(*v) || *v > 1e6)
    throw ConfigError(at + ": expected a count >= 0");
  return int(*v);
}

double number_of(const toml::node& n, const std::string& at) {
  const auto v = n.value<double>();
  if (!v || !std::isfinite(*v)) throw ConfigError(at + ": expected a number");
  return *v;
}

// The search's whole-number settings with their least values, and its fractions of a range.
struct CountKey {
  const char* key;
  int CalibrationSearch::*field;
  int least;
};
const CountKey kCountKeys[] = {
    {"global_evals", &CalibrationSearch::global_evals, 0},
    {"local_evals", &CalibrationSearch::local_evals, 0},
    {"local_starts", &CalibrationSearch::local_starts, 1},
    {"profile_points", &CalibrationSearch::profile_points, 2},
    {"profile_evals", &CalibrationSearch::profile_evals, 1},
    {"profile_rounds", &CalibrationSearch::profile_rounds, 1},
    {"profile_combinations", &CalibrationSearch::profile_combinations, 1}};
const std::pair<const char*, double CalibrationSearch::*> kFractionKeys[] = {
    {"start_separation", &CalibrationSearch::start_separation},
    {"xtol", &CalibrationSearch::xtol},
    {"jacobian_step", &CalibrationSearch::jacobian_step}};
const std::pair<const char*, double CalibrationSearch::*> kPositiveKeys[] = {
    {"ftol", &CalibrationSearch::ftol},
    {"diverged_log_ratio", &CalibrationSearch::diverged_log_ratio},
    {"identified_rise", &CalibrationSearch::identified_rise}};

// A count of seeds, 1 to 1000.
int seeds_value(const toml::node& n, const std::string& name, const std::string& key) {
  const auto v = n.value<double>();
  if (!v || *v < 1 || *v != std::floor(*v) || *v > 1000)
    throw ConfigError(line_of(name, n) + ": " + key +
                      ": expected a whole number of network seeds from 1 to 1000");
  return int(*v);
}

// [search] or [quick]; [quick] also takes `free` (keep_free) and `seeds` (quick_seeds).
void read_search(const toml::table& t, const std::string& name, const std::string& prefix,
                 CalibrationSearch& s, std::vector<std::string>* keep_free,
                 std::string* free_at = nullptr, std::optional<int>* quick_seeds = nullptr) {
  // The algorithm keys' lines, for their errors (the table's when a key is absent).
  std::string global_at = line_of(name, t), local_at = global_at;
  for (const auto& [k, node] : t) {
    const std::string key(k.str());
    const std::string at = line_of(name, node) + ": " + prefix + "." + key;
    if (key == "global_algorithm" || key == "local_algorithm") {
      const auto v = node.value<std::string>();
      if (!v) throw ConfigError(at + ": expected an NLopt algorithm name");
      (key == "global_algorithm" ? global_at : local_at) = line_of(name, node);
      (key == "global_algorithm" ? s.global_algorithm : s.local_algorithm) = *v;
    } else if (const auto c = std::find_if(std::begin(kCountKeys), std::end(kCountKeys),
                                           [&](const CountKey& e) { return key == e.key; });
               c != std::end(kCountKeys)) {
      const int v = count_of(node, at);
      if (v < c->least) throw ConfigError(at + ": expected at least " + std::to_string(c->least));
      s.*(c->field) = v;
    } else if (const auto f = std::find_if(std::begin(kFractionKeys), std::end(kFractionKeys),
                                           [&](const auto& e) { return key == e.first; });
               f != std::end(kFractionKeys)) {
      const double v = number_of(node, at);
      if (!(v > 0 && v < 1)) throw ConfigError(at + ": expected a fraction of the range in (0, 1)");
      s.*(f->second) = v;
    } else if (const auto p = std::find_if(std::begin(kPositiveKeys), std::end(kPositiveKeys),
                                           [&](const auto& e) { return key == e.first; });
               p != std::end(kPositiveKeys)) {
      const double v = number_of(node, at);
      if (v <= 0) throw ConfigError(at + ": must be positive");
      s.*(p->second) = v;
    } else if (key == "seeds" && quick_seeds) {
      *quick_seeds = seeds_value(node, name, prefix + ".seeds");
    } else if (key == "free" && keep_free) {
      const toml::array* a = node.as_array();
      if (!a || a->empty()) throw ConfigError(at + ": expected a non-empty list of free keys");
      for (const toml::node& e : *a) {
        const auto v = e.value<std::string>();
        if (!v) throw ConfigError(at + ": expected key names");
        keep_free->push_back(*v);
        if (free_at) *free_at = line_of(name, node);
      }
    } else {
      throw ConfigError(line_of(name, node) + ": unknown key '" + prefix + "." + key + "'");
    }
  }
  // The search's validation of algorithm names and budgets (shared with the tuner's).
  try {
    validate_search(s.global_algorithm,
                    s.local_algorithm == kLeastSquares ? "LN_BOBYQA" : s.local_algorithm,
                    s.global_evals, s.local_evals);
  } catch (const std::invalid_argument& e) {
    std::string why = e.what();
    const bool local = why.find("local algorithm") != std::string::npos;
    if (local)
      why += " (or \"" + std::string(kLeastSquares) + "\", Levenberg-Marquardt on the residuals)";
    throw ConfigError((local ? local_at : global_at) + ": " + prefix + ": " + why);
  }
}

// Applies `value` of `key` to every configuration the calibration runs and validates it there.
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

}  // namespace

CalibrationSpec load_calibration(const std::filesystem::path& file, bool quick) {
  const std::string name = file.string();
  const auto text = read_text_file(file);
  if (!text) throw ConfigError("cannot read calibration file " + name);
  const toml::table doc = parse_toml(*text, name);
  CalibrationSpec spec;
  spec.source = name;
  static const std::set<std::string> known = {"experiment", "targets", "eta",   "target",
                                              "free",       "search",  "quick", "seeds"};
  for (const auto& [k, node] : doc)
    if (!known.count(std::string(k.str())))
      throw ConfigError(line_of(name, node) + ": unknown key '" + std::string(k.str()) + "'");

  const auto string_at = [&](const char* key) -> std::optional<std::string> {
    const toml::node* n = doc.get(key);
    if (!n) return std::nullopt;
    const auto s = n->value<std::string>();
    if (!s || s->empty())
      throw ConfigError(line_of(name, *n) + ": " + key + ": expected a file name");
    return s;
  };
  const auto experiment = string_at("experiment");
  if (!experiment)
    throw ConfigError(name + ": experiment: missing (the experiment file to calibrate)");
  spec.plan = load_plan((file.parent_path() / *experiment).lexically_normal(), {});

  std::map<std::string, PaperValues> values;
  if (const auto targets = string_at("targets")) {
    spec.targets_source = (file.parent_path() / *targets).lexically_normal().string();
  } else if (!spec.plan.paper_values.empty()) {
    spec.targets_source = spec.plan.paper_values.string();
  } else {
    throw ConfigError(name + ": targets: missing, and the experiment names no paper_values");
  }
  values = read_paper_values(spec.targets_source);

  if (const toml::node* e = doc.get("eta")) {
    const auto s = e->value<std::string>();
    if (!s || (*s != "paper" && *s != "tuned"))
      throw ConfigError(line_of(name, *e) + ": eta: expected \"paper\" or \"tuned\"");
    spec.gain_tuned = *s == "tuned";
  }

  if (const toml::node* n = doc.get("seeds")) spec.seeds = seeds_value(*n, name, "seeds");

  // Targets.
  const toml::node* targets = doc.get("target");
  if (!targets || !targets->is_array_of_tables() || targets->as_array()->empty())
    throw ConfigError(name + ": expected [[target]] entries (the cells to fit)");
  std::set<std::size_t> used;
  for (const toml::node& node : *targets->as_array()) {
    const toml::table& row = *node.as_table();
    const std::string at = line_of(name, node);
    int table = 0;
    std::string gains, scheme, signal = "v";
    TargetCell cell;
    for (const auto& [k, v] : row) {
      const std::string key(k.str());
      const std::string here = line_of(name, v) + ": target." + key;
      if (key == "table") {
        const auto i = v.value<int64_t>();
        if (!i || *i < 1) throw ConfigError(here + ": expected a table number >= 1");
        table = int(*i);
      } else if (key == "gains" || key == "scheme" || key == "signal") {
        const auto s = v.value<std::string>();
        if (!s) throw ConfigError(here + ": expected a string");
        (key == "gains" ? gains : key == "scheme" ? scheme : signal) = *s;
        if (key == "scheme" && !schemes().contains(*s))  // found by fuzzing (tests/fuzz)
          throw ConfigError(here + ": unknown scheme '" + *s +
                            "'; valid: " + schemes().names_joined());
      } else if (key == "measures") {
        const toml::array* a = v.as_array();
        if (!a || a->empty()) throw ConfigError(here + ": expected a non-empty list");
        for (const toml::node& m : *a) {
          const auto s = m.value<std::string>();
          if (!s || (*s != "Ep" && *s != "Ev" && *s != "Ec"))
            throw ConfigError(here + ": expected \"Ep\", \"Ev\" or \"Ec\"");
          cell.measures.push_back(*s);
        }
      } else if (key == "weight") {
        cell.weight = number_of(v, here);
        if (cell.weight <= 0) throw ConfigError(here + ": must be positive");
      } else {
        throw ConfigError(here + ": unknown key");
      }
    }
    if (table == 0 || gains.empty() || scheme.empty())
      throw ConfigError(at + ": target needs table, gains and scheme");
    if (cell.measures.empty()) cell.measures = {"Ep", "Ev", "Ec"};
    const bool network = scheme_has_network(scheme);
    const std::string row_name = paper_key(table, gains, scheme, network ? signal : "");
    bool found = false;
    for (std::size_t i = 0; i < spec.plan.configs.size() && !found; ++i) {
      const TableConfig& c = spec.plan.configs[i];
      if (c.table == table && c.gains == gains && c.scheme == scheme &&
          (!network || c.signal == signal)) {
        cell.config = i;
        found = true;
      }
    }
    if (!found)
      throw ConfigError(at + ": target " + row_name + ": no such row in " + spec.plan.source);
    if (!used.insert(cell.config).second)
      throw ConfigError(at + ": target " + row_name + ": listed twice");
    const auto it = values.find(row_name);
    if (it == values.end())
      throw ConfigError(at + ": target " + row_name + ": no values in " + spec.targets_source);
    cell.target = it->second;
    for (const std::string& m : cell.measures) {
      const double v = measure_value(cell.target, m);
      if (!(v > 0) || !std::isfinite(v))
        throw ConfigError(at + ": target " + row_name + ": its " + m + " in " +
                          spec.targets_source + " is not a positive number");
    }
    if (network && !spec.gain_tuned && !cell.target.eta)
      throw ConfigError(at + ": target " + row_name + ": eta = \"paper\" but " +
                        spec.targets_source + " gives no eta for it");
    spec.targets.push_back(cell);
  }
  // Held out: every other row with values (and, at the paper's eta, an eta for a network row).
  for (std::size_t i = 0; i < spec.plan.configs.size(); ++i) {
    const TableConfig& c = spec.plan.configs[i];
    if (used.count(i)) continue;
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

  // Search settings, then the quick variant's.
  std::vector<std::string> keep_free;
  std::string quick_free_at = name;
  if (const toml::node* s = doc.get("search")) {
    if (!s->is_table()) throw ConfigError(line_of(name, *s) + ": search: expected a table");
    read_search(*s->as_table(), name, "search", spec.search, nullptr);
  }
  if (const toml::node* q = doc.get("quick")) {
    if (!q->is_table()) throw ConfigError(line_of(name, *q) + ": quick: expected a table");
    CalibrationSearch quick_search = spec.search;
    std::optional<int> quick_seeds;  // [quick] may run fewer network seeds
    read_search(*q->as_table(), name, "quick", quick_search, &keep_free, &quick_free_at,
                &quick_seeds);
    if (quick && quick_seeds) spec.seeds = *quick_seeds;
    if (quick) spec.search = quick_search;
  }

  // Free parameters.
  const toml::node* free = doc.get("free");
  if (!free || !free->is_table() || free->as_table()->empty())
    throw ConfigError(name + ": expected a [free] table (the parameters to fit)");
  std::vector<TargetCell> all = spec.targets;
  all.insert(all.end(), spec.held_out.begin(), spec.held_out.end());
  const RunConfig defaults;
  for (const auto& [k, node] : *free->as_table()) {
    const std::string key(k.str());
    const std::string at = line_of(name, node) + ": free." + key;
    const bool experiment_key = key == kPaperEtaScaleKey;
    if (!experiment_key) try {
        get_parameter(defaults, key);
      } catch (const ConfigError&) {
        throw ConfigError(at + ": unknown parameter (see `rct params` or " +
                          std::string(kPaperEtaScaleKey) + ")");
      }
    if (kRowKeys.count(key))
      throw ConfigError(at + ": set by every row of the experiment itself; it cannot be free");
    for (const TableConfig& c : spec.plan.configs)
      for (const Assignment& a : c.own)
        if (a.key == key)
          throw ConfigError(at + ": row " + a.origin + " sets it itself; it cannot be free");
    const toml::table* t = node.as_table();
    if (!t) throw ConfigError(at + ": expected { lo = , hi = , scale = } or { values = [...] }");
    FreeParameter p;
    p.key = key;
    p.experiment_key = experiment_key;
    std::string scale = "linear";
    bool has_lo = false, has_hi = false;
    for (const auto& [fk, fv] : *t) {
      const std::string f(fk.str());
      const std::string here = at + "." + f;
      if (f == "lo" || f == "hi") {
        (f == "lo" ? p.lo : p.hi) = number_of(fv, here);
        (f == "lo" ? has_lo : has_hi) = true;
      } else if (f == "scale") {
        const auto s = fv.value<std::string>();
        if (!s || (*s != "log" && *s != "linear"))
          throw ConfigError(here + ": expected \"log\" or \"linear\"");
        scale = *s;
      } else if (f == "values") {
        const toml::array* a = fv.as_array();
        if (!a || a->empty()) throw ConfigError(here + ": expected a non-empty list of choices");
        p.discrete = true;
        std::set<std::string> seen;
        for (const toml::node& e : *a) {
          const std::string v = toml_scalar_text(e).value_or("");
          if (v.empty()) throw ConfigError(here + ": expected numbers, booleans or strings");
          if (!seen.insert(v).second) throw ConfigError(here + ": value " + v + " listed twice");
          p.values.push_back(v);
        }
      } else {
        throw ConfigError(here + ": unknown key (lo, hi, scale or values)");
      }
    }
    if (experiment_key) {
      // Not a run parameter: a positive factor on every network row's paper eta.
      if (p.discrete || !has_lo || !has_hi)
        throw ConfigError(at + ": expected { lo = , hi = , scale = } (a continuous factor)");
      if (!(p.lo > 0) || !(p.lo < p.hi))
        throw ConfigError(at + ": expected 0 < lo < hi (a factor on the paper's eta)");
      p.log_scale = scale == "log";
      check_eta_scale_targets(spec, at);
    } else if (p.discrete) {
      if (has_lo || has_hi) throw ConfigError(at + ": give either values or lo/hi, not both");
      for (const std::string& v : p.values) check_value(spec, all, key, v, at);
    } else {
      if (!has_lo || !has_hi) throw ConfigError(at + ": expected lo and hi (or values)");
      if (!(p.lo < p.hi)) throw ConfigError(at + ": lo must be below hi");
      p.log_scale = scale == "log";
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
    spec.free.push_back(p);
  }
  if (!keep_free.empty() && quick) {
    std::vector<FreeParameter> kept;
    for (const std::string& k : keep_free) {
      bool found = false;
      for (const FreeParameter& p : spec.free)
        if (p.key == k) {
          kept.push_back(p);
          found = true;
        }
      if (!found)
        throw ConfigError(quick_free_at + ": quick.free: '" + k + "' is not a [free] key");
    }
    spec.free = kept;
  } else if (!keep_free.empty()) {
    for (const std::string& k : keep_free) {
      bool found = false;
      for (const FreeParameter& p : spec.free) found = found || p.key == k;
      if (!found)
        throw ConfigError(quick_free_at + ": quick.free: '" + k + "' is not a [free] key");
    }
  }
  return spec;
}

}  // namespace rct
