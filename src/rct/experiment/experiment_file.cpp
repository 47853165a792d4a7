// `rct reproduce`'s experiment file: parsed into a plan (with `extends`), and written back.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "rct/experiment/reproduce.hpp"
#include "rct/experiment/run_output.hpp"
#include "rct/experiment/tuner_settings.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"

namespace rct {

namespace {

// An experiment file as one document: with `extends = "other.toml"` (relative to the file), the
// other file's document with this one's keys laid over it: the keys of its [base], [tuner],
// [titles] and [converged] tables one by one, any other key (the [[config]] list among them)
// whole (a nested table such as [tuner.bounds] too). Nodes keep the file they came from, so
// errors name it: they are moved, never copied (a copy of a toml++ node loses its source).
toml::table experiment_document(const std::filesystem::path& file, int depth = 0) {
  const std::string name = file.string();
  const auto text = read_text_file(file);
  if (!text) throw ConfigError("cannot read experiment file " + name);
  toml::table doc = parse_toml(*text, name);
  const toml::node* extends = doc.get("extends");
  if (!extends) return doc;
  const auto parent = extends->value<std::string>();
  if (!parent) throw ConfigError(line_of(name, *extends) + ": extends: expected a file name");
  if (depth >= 8)
    throw ConfigError(line_of(name, *extends) + ": extends: more than 8 files deep (a cycle?)");
  toml::table merged = experiment_document(file.parent_path() / *parent, depth + 1);
  for (auto&& [k, node] : doc) {
    const std::string key(k.str());
    if (key == "extends") continue;
    toml::table* into = merged.get_as<toml::table>(key);
    if (into && node.is_table() &&
        (key == "base" || key == "tuner" || key == "titles" || key == "converged")) {
      for (auto&& [k2, v2] : *node.as_table()) into->insert_or_assign(k2, std::move(v2));
    } else {
      merged.insert_or_assign(k, std::move(node));
    }
  }
  return merged;
}

}  // namespace

ExperimentPlan load_plan(const std::filesystem::path& file,
                         const std::vector<Assignment>& overrides) {
  const std::string name = file.string();
  const toml::table doc = experiment_document(file);
  for (const auto& [k, node] : doc) {
    static const std::set<std::string> known = {"paper_values",    "base",        "tuner",
                                                "config",          "title",       "titles",
                                                kPaperEtaScaleKey, "claim_seeds", "converged"};
    if (!known.count(std::string(k.str())))
      throw ConfigError(line_of(name, node) + ": unknown key '" + std::string(k.str()) + "'");
  }

  ExperimentPlan plan;
  plan.source = name;
  std::map<std::string, PaperValues> paper;
  if (const auto* pv = doc.get("paper_values")) {
    const auto s = pv->value<std::string>();
    if (!s) throw ConfigError(line_of(name, *pv) + ": paper_values: expected a file name");
    // Relative to the file that names it (the extended one, if it comes from there).
    const auto& from = pv->source().path;
    const std::filesystem::path dir =
        from && !from->empty() ? std::filesystem::path(*from).parent_path() : file.parent_path();
    plan.paper_values = (dir / *s).lexically_normal();
    paper = read_paper_values(plan.paper_values);
  }

  RunConfig base;
  if (const auto* b = doc.get("base")) {
    if (!b->is_table()) throw ConfigError(line_of(name, *b) + ": base: expected a table");
    plan.base = table_assignments(*b->as_table(), "", name);
    apply_assignments(base, plan.base);
  }

  if (const auto* t = doc.get("tuner")) plan.tuner = tuner_from_toml(*t, name);
  if (const auto* c = doc.get(kPaperEtaScaleKey)) {
    const auto v = c->value<double>();
    if (!v || !(*v > 0) || !std::isfinite(*v))
      throw ConfigError(line_of(name, *c) + ": " + kPaperEtaScaleKey +
                        ": expected a positive number");
    plan.paper_eta_scale = *v;
  }
  if (const auto* c = doc.get("claim_seeds")) {
    const auto v = c->value_exact<int64_t>();
    if (!v || *v < 1 || *v > 1000)
      throw ConfigError(line_of(name, *c) + ": claim_seeds: expected a whole number in 1..1000");
    plan.claim_seeds = int(*v);
  }
  if (const auto* c = doc.get("converged")) {
    if (!c->is_table()) throw ConfigError(line_of(name, *c) + ": converged: expected a table");
    for (const auto& [k, v] : *c->as_table()) {
      const std::string here = line_of(name, v) + ": converged." + std::string(k.str());
      if (k.str() == "cycles") {
        const auto n = v.value_exact<int64_t>();
        if (!n || *n < 1 || *n > 1000000)
          throw ConfigError(here + ": expected a whole number of cycles >= 1");
        plan.converged_cycles = int(*n);
      } else if (k.str() == "reference") {
        const auto s = v.value<std::string>();
        if (!s || !schemes().contains(*s))
          throw ConfigError(here + ": expected a scheme name; valid: " + schemes().names_joined());
        plan.converged_reference = *s;
      } else {
        throw ConfigError(here + ": unknown key (cycles, reference)");
      }
    }
    if (plan.converged_cycles == 0 || plan.converged_reference.empty())
      throw ConfigError(line_of(name, *c) + ": converged: needs cycles and reference");
  }
  if (const auto* t = doc.get("title")) {
    const auto s = t->value<std::string>();
    if (!s) throw ConfigError(line_of(name, *t) + ": title: expected a string");
    plan.title = *s;
  }
  if (const auto* t = doc.get("titles")) {
    if (!t->is_table())
      throw ConfigError(line_of(name, *t) + ": titles: expected a table of \"N\" = \"heading\"");
    for (const auto& [k, v] : *t->as_table()) {
      const std::string here = line_of(name, v) + ": titles." + std::string(k.str());
      const auto s = v.value<std::string>();
      int n = 0;
      const auto [end, ec] = std::from_chars(k.str().data(), k.str().data() + k.str().size(), n);
      if (ec != std::errc() || end != k.str().data() + k.str().size() || n < 1)
        throw ConfigError(here + ": expected a table number >= 1 as the key");
      if (!s) throw ConfigError(here + ": expected a string");
      plan.titles[n] = *s;
    }
  }

  const auto* configs = doc.get("config");
  if (!configs || !configs->is_array_of_tables())
    throw ConfigError(name + ": expected [[config]] entries");
  for (const toml::node& node : *configs->as_array()) {
    const toml::table& row = *node.as_table();
    const std::string at = line_of(name, node);
    TableConfig tc;
    tc.config = base;
    std::vector<Assignment> own;
    for (const auto& [k, v] : row) {
      const std::string key(k.str());
      const std::string here = line_of(name, v) + ": config." + key;
      if (key == "table") {
        const auto i = v.value<int64_t>();
        if (!i || *i < 1) throw ConfigError(here + ": expected a table number >= 1");
        tc.table = int(*i);
      } else if (key == "gains" || key == "scheme" || key == "signal") {
        const auto s = v.value<std::string>();
        if (!s) throw ConfigError(here + ": expected a string");
        (key == "gains" ? tc.gains : key == "scheme" ? tc.scheme : tc.signal) = *s;
        if (key == "scheme" && !schemes().contains(*s))
          throw ConfigError(here + ": unknown scheme '" + *s +
                            "'; valid: " + schemes().names_joined());
      } else if (key == "eta") {
        if (const auto s = v.value<std::string>(); s && *s == "tuned") {
          tc.tuned = true;
        } else if (const auto d = v.value<double>(); d && *d >= 0) {
          tc.fixed_eta = *d;
        } else {
          throw ConfigError(here + ": expected \"tuned\" or a number >= 0");
        }
      } else if (key == "timeseries") {
        if (!v.is_boolean()) throw ConfigError(here + ": expected true or false");
        tc.timeseries = *v.value<bool>();
      } else if (key == "set") {
        if (!v.is_table()) throw ConfigError(here + ": expected a table of parameter keys");
        own = table_assignments(*v.as_table(), "", name);
      } else if (key == "fitted") {
        const toml::array* a = v.as_array();
        if (!a) throw ConfigError(here + ": expected a list of measures (\"Ep\", \"Ev\", \"Ec\")");
        for (const toml::node& m : *a) {
          const auto s = m.value<std::string>();
          if (!s || (*s != "Ep" && *s != "Ev" && *s != "Ec"))
            throw ConfigError(here + ": expected \"Ep\", \"Ev\" or \"Ec\"");
          tc.fitted.push_back(*s);
        }
      } else {
        throw ConfigError(here + ": unknown key");
      }
    }
    if (tc.table == 0 || tc.gains.empty() || tc.scheme.empty())
      throw ConfigError(at + ": config needs table, gains and scheme");
    tc.network = scheme_has_network(tc.scheme);
    tc.learning_gain = scheme_learning_gain(tc.scheme);
    tc.tuned = tc.tuned && tc.learning_gain;
    std::vector<Assignment> fixed = {{"gains.set", tc.gains, at + ": config.gains"},
                                     {"scheme", tc.scheme, at + ": config.scheme"}};
    if (!tc.signal.empty()) fixed.push_back({"signal", tc.signal, at + ": config.signal"});
    if (!tc.tuned && tc.network)
      fixed.push_back({"learning.eta", format_double(tc.fixed_eta), at + ": config.eta"});
    apply_assignments(tc.config, fixed);
    apply_assignments(tc.config, own);
    apply_assignments(tc.config, overrides);
    tc.own = own;
    try {
      validate(tc.config);
    } catch (const ConfigError& e) {
      throw ConfigError(at + ": " + e.what());
    }
    tc.seeded = draws_from_seed(tc.config);
    // Without a network the training signal does not apply: the paper's row has none.
    if (const auto it =
            paper.find(paper_key(tc.table, tc.gains, tc.scheme, tc.network ? tc.signal : ""));
        it != paper.end())
      tc.paper = it->second;
    plan.configs.push_back(tc);
  }
  if (plan.converged_cycles > 0 &&
      std::none_of(plan.configs.begin(), plan.configs.end(),
                   [&](const TableConfig& c) { return c.scheme == plan.converged_reference; }))
    throw ConfigError(name + ": converged.reference: no [[config]] has scheme '" +
                      plan.converged_reference + "'");
  return plan;
}

std::string experiment_toml(const ExperimentPlan& plan, const std::vector<Assignment>& extra,
                            const std::filesystem::path& dir, const std::string& header) {
  std::ostringstream s;
  s << header;
  if (!plan.paper_values.empty())
    s << "paper_values = "
      << toml_value(std::filesystem::relative(std::filesystem::absolute(plan.paper_values),
                                              std::filesystem::absolute(dir))
                        .generic_string())
      << "\n";
  if (!plan.title.empty()) s << "title = " << toml_value(plan.title) << "\n";
  if (plan.paper_eta_scale != 1.0)
    s << kPaperEtaScaleKey << " = " << toml_value(format_double(plan.paper_eta_scale)) << "\n";
  if (plan.claim_seeds != 1) s << "claim_seeds = " << plan.claim_seeds << "\n";
  if (plan.converged_cycles > 0) {
    s << "\n[converged]\ncycles = " << plan.converged_cycles << "\n";
    if (!plan.converged_reference.empty())
      s << "reference = " << toml_value(plan.converged_reference) << "\n";
  }
  if (!plan.titles.empty()) {
    s << "\n[titles]\n";
    for (const auto& [n, title] : plan.titles)
      s << toml_quoted_key(std::to_string(n)) << " = " << toml_value(title) << "\n";
  }
  s << "\n[base]\n";
  for (const Assignment& a : plan.base)
    s << toml_quoted_key(a.key) << " = " << toml_value(a.value) << "\n";
  if (!extra.empty()) s << "# fitted by rct calibrate\n";
  for (const Assignment& a : extra)
    s << toml_quoted_key(a.key) << " = " << toml_value(a.value) << "\n";
  const TunerParams& t = plan.tuner;
  s << "\n[tuner]\n";
  // The guard's keys only where set: experiment files written before the guard stay as they were.
  for (const TunerSetting& setting : tuner_settings())
    if (setting.role != TunerSetting::Role::kGuard || t.guarded())
      s << setting.row.key << " = " << toml_value(setting.row.get(t)) << "\n";
  if (!t.bounds.empty()) {
    s << "\n[tuner.bounds]\n";
    for (const auto& [key, b] : t.bounds)
      s << toml_quoted_key(key) << " = [" << format_double(b.first) << ", "
        << format_double(b.second) << "]\n";
  }
  for (const TableConfig& c : plan.configs) {
    s << "\n[[config]]\ntable = " << c.table << "\ngains = " << toml_value(c.gains)
      << "\nscheme = " << toml_value(c.scheme) << "\n";
    if (!c.signal.empty()) s << "signal = " << toml_value(c.signal) << "\n";
    // A baseline's learning gain is tuned too (eta = "tuned"); only a network's is ever fixed.
    if (c.tuned)
      s << "eta = \"tuned\"\n";
    else if (c.network)
      s << "eta = " << toml_value(format_double(c.fixed_eta)) << "\n";
    if (c.timeseries) s << "timeseries = true\n";
    if (!c.fitted.empty()) {
      s << "fitted = [";
      for (std::size_t i = 0; i < c.fitted.size(); ++i)
        s << (i ? ", " : "") << toml_value(c.fitted[i]);
      s << "]\n";
    }
    if (!c.own.empty()) {
      s << "set = {";
      for (std::size_t i = 0; i < c.own.size(); ++i)
        s << (i ? ", " : " ") << toml_quoted_key(c.own[i].key) << " = "
          << toml_value(c.own[i].value);
      s << " }\n";
    }
  }
  return s.str();
}

std::string TableConfig::timeseries_name() const {
  std::string s = "table" + std::to_string(table) + "_" + scheme;
  if (network && !signal.empty()) s += "_" + signal;
  return s;
}

}  // namespace rct
