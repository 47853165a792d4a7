#include "rct/experiment/reproduce.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "rct/batch/job_pool.hpp"
#include "rct/build_info.hpp"
#include "rct/experiment/reproduce_writers.hpp"
#include "rct/experiment/run_output.hpp"
#include "rct/experiment/tuner_settings.hpp"
#include "rct/io/atomic_file.hpp"

namespace rct {

namespace reproduce_detail {

// A parameter's text as a typed JSON value: true/false, a number, an array of numbers, or a string.
nlohmann::ordered_json typed_value(const std::string& text) {
  const TypedText t = typed_text(text);
  switch (t.kind) {
    case TypedText::kBool:
      return text == "true";
    case TypedText::kWhole:
      if (std::abs(t.numbers[0]) < 9.0e15) return static_cast<long long>(t.numbers[0]);
      return t.numbers[0];
    case TypedText::kNumber:
      return t.numbers[0];
    case TypedText::kNumbers:
      return t.numbers;
    case TypedText::kText:
      break;
  }
  return text;
}

std::string run_json(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out,
                     double wall_s) {
  const BuildInfo b = build_info();
  nlohmann::ordered_json j;
  j["experiment"] = plan.source;
  j["git_commit"] = b.git_commit;
  j["git_dirty"] = b.git_dirty;
  j["versions"] = {
      {"rct", b.version}, {"sundials", b.sundials}, {"nlopt", b.nlopt}, {"eigen", b.eigen}};
  j["wall_s"] = wall_s;
  j["paper_eta_scale"] = plan.paper_eta_scale;
  j["claim_seeds"] = plan.claim_seeds;
  if (plan.converged_cycles > 0)
    j["converged"] = {{"cycles", plan.converged_cycles}, {"reference", plan.converged_reference}};
  // The [tuner] table as the file spells it (tuner_settings.hpp), the guard's keys where set.
  j["tuner"] = nlohmann::ordered_json::object();
  for (const TunerSetting& s : tuner_settings())
    if (written(s, plan.tuner)) j["tuner"][s.row.key] = typed_value(s.row.get(plan.tuner));
  for (const auto& [key, b] : plan.tuner.bounds) j["tuner"]["bounds"][key] = {b.first, b.second};
  nlohmann::ordered_json configs = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    RunConfig resolved = c.config;
    // A gain given as a word (pid.ki = auto) stays that word: it reruns as the same run.
    if (c.learning_gain && std::isfinite(out[i].gain_used))
      set_gain(resolved, *c.learning_gain, out[i].gain_used);
    nlohmann::ordered_json params;
    for (const ParameterSpec& p : parameter_specs())
      params[p.key] = typed_value(get_parameter(resolved, p.key));
    nlohmann::ordered_json entry = {
        {"table", c.table},
        {"gain_tuned", c.tuned},
        {"tune_evaluations", out[i].tune ? out[i].tune->evaluations : 0}};
    if (plan.tuner.guarded())
      entry["guard_simulations"] = out[i].tune ? out[i].tune->guard_simulations : 0;
    entry["parameters"] = params;
    configs.push_back(entry);
  }
  j["configurations"] = configs;
  return j.dump(2) + "\n";
}

}  // namespace reproduce_detail

using namespace reproduce_detail;

void write_reproduction(const std::filesystem::path& out, const ExperimentPlan& plan,
                        const std::vector<ConfigOutcome>& outcomes, double wall_s) {
  std::set<int> tables;
  for (const TableConfig& c : plan.configs) tables.insert(c.table);
  // Build everything first, then write: a failure leaves no half-written set.
  std::vector<std::pair<std::string, std::string>> files;
  for (int t : tables)
    files.emplace_back("table" + std::to_string(t) + ".csv", table_csv(plan, outcomes, t, false));
  if (has_paper_values(plan))
    files.emplace_back("paper_eta.csv", table_csv(plan, outcomes, 0, true));
  files.emplace_back("cycles.csv", cycles_csv(plan, outcomes));
  if (std::any_of(plan.configs.begin(), plan.configs.end(),
                  [](const TableConfig& c) { return c.tuned; }))
    files.emplace_back("tuned_gains.csv", tuned_gains_csv(plan, outcomes));
  files.emplace_back("tables.md", tables_md(plan, outcomes));
  // The runs at the paper's eta and the paper's claims exist only beside the paper's values.
  if (has_paper_values(plan)) files.emplace_back("claims.md", claims_md(plan, outcomes));
  if (plan.claim_seeds > 1) files.emplace_back("claim_seeds.csv", claim_seeds_csv(plan, outcomes));
  if (plan.converged_cycles > 0) {
    files.emplace_back("converged.csv", converged_csv(plan, outcomes));
    if (plan.claim_seeds > 1)
      files.emplace_back("seed_cycles.csv", seed_cycles_csv(plan, outcomes));
  }
  files.emplace_back("run.json", run_json(plan, outcomes, wall_s));
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    if (!c.timeseries) continue;
    // A diverged run's series stops early; it is still what the run did, so it is written.
    files.emplace_back("timeseries/" + c.timeseries_name() + ".csv", outcomes[i].timeseries_csv);
  }
  for (const auto& [name, content] : files) write_file_atomically(out / name, content);
}

}  // namespace rct
