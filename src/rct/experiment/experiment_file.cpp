// `rct reproduce`'s experiment file: parsed into a plan (with `extends`), and written back.
#include <algorithm>
#include <map>

#include "rct/experiment/experiment_format.hpp"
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
  if (!parent) document_site(name).at(*extends, "extends").fail("expected a file name");
  if (depth >= 8)
    document_site(name).at(*extends, "extends").fail("more than 8 files deep (a cycle?)");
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

// A row resolved: [base], then its table, gains, scheme, signal and fixed eta, then its own
// keys, then --set; validated, and matched to the paper's values.
TableConfig resolve_row(ConfigRow row, const RunConfig& base,
                        const std::vector<Assignment>& overrides,
                        const std::map<std::string, PaperValues>& paper) {
  TableConfig tc = std::move(row.tc);
  const std::string& at = row.site.line;
  tc.config = base;
  tc.network = scheme_has_network(tc.scheme);
  tc.learning_gain = scheme_learning_gain(tc.scheme);
  tc.tuned = tc.tuned && tc.learning_gain;
  std::vector<Assignment> fixed = {{"gains.set", tc.gains, at + ": config.gains"},
                                   {"scheme", tc.scheme, at + ": config.scheme"}};
  if (!tc.signal.empty()) fixed.push_back({"signal", tc.signal, at + ": config.signal"});
  if (!tc.tuned && tc.network)
    fixed.push_back({"learning.eta", format_double(tc.fixed_eta), at + ": config.eta"});
  apply_assignments(tc.config, fixed);
  apply_assignments(tc.config, tc.own);
  apply_assignments(tc.config, overrides);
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
  return tc;
}

}  // namespace

ExperimentPlan load_plan(const std::filesystem::path& file,
                         const std::vector<Assignment>& overrides,
                         const std::vector<Assignment>& base_additions) {
  const std::string name = file.string();
  ExperimentFile f;
  experiment_format().read(experiment_document(file), f, document_site(name));
  if (f.rows.empty()) throw ConfigError(name + ": expected [[config]] entries");
  ExperimentPlan plan = std::move(f.plan);
  plan.source = name;
  const std::map<std::string, PaperValues> paper = plan.paper_values.empty()
                                                       ? std::map<std::string, PaperValues>()
                                                       : read_paper_values(plan.paper_values);
  for (const Assignment& a : base_additions) {
    // Key order, as a [base] table reads: a file written from the plan reads back to itself.
    const auto same = std::find_if(plan.base.begin(), plan.base.end(),
                                   [&](const Assignment& b) { return b.key == a.key; });
    if (same != plan.base.end())
      *same = a;
    else
      plan.base.insert(std::find_if(plan.base.begin(), plan.base.end(),
                                    [&](const Assignment& b) { return b.key > a.key; }),
                       a);
  }
  RunConfig base;
  apply_assignments(base, plan.base);
  for (ConfigRow& row : f.rows)
    plan.configs.push_back(resolve_row(std::move(row), base, overrides, paper));
  if (plan.converged_cycles > 0 &&
      std::none_of(plan.configs.begin(), plan.configs.end(),
                   [&](const TableConfig& c) { return c.scheme == plan.converged_reference; }))
    throw ConfigError(name + ": converged.reference: no [[config]] has scheme '" +
                      plan.converged_reference + "'");
  return plan;
}

std::string experiment_toml(const ExperimentPlan& plan, const std::vector<Assignment>& extra,
                            const std::filesystem::path& dir, const std::string& header) {
  ExperimentFile f;
  f.plan = plan;
  f.extra = extra;
  f.dir = dir;
  return header + experiment_format().write(f);
}

std::string TableConfig::timeseries_name() const {
  std::string s = "table" + std::to_string(table) + "_" + scheme;
  if (network && !signal.empty()) s += "_" + signal;
  return s;
}

}  // namespace rct
