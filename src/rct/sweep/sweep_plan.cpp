#include "rct/sweep/sweep_plan.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "rct/config/run_identity.hpp"
#include "rct/experiment/run_id.hpp"
#include "rct/experiment/tuning.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/schemes/scheme.hpp"
#include "rct/sweep/sweep_format.hpp"

namespace rct {

namespace {

constexpr std::size_t kMaxRuns = kMaxSweepRuns;

// One choice along a dimension: the assignments it makes (several for a zip group).
using Choice = std::vector<Assignment>;

struct Dimension {
  std::string name;  // the key, or "zip(k1, k2)"
  std::vector<Choice> choices;
};

bool known_key(const std::string& key) {
  if (key == "gains.set") return true;
  for (const ParameterSpec& p : parameter_specs())
    if (p.key == key) return true;
  return false;
}

// Applies a run's assignments; "learning.eta" = "tuned" marks the run's learning gain as tuned
// (eta for the network schemes, the scheme's own gain for the others).
void apply_run(RunConfig& cfg, bool& tuned, const std::vector<Assignment>& as) {
  std::vector<Assignment> rest;
  for (const Assignment& a : as) {
    if (a.key == "learning.eta" && trim(a.value) == "tuned") {
      tuned = true;
    } else {
      if (a.key == "learning.eta") tuned = false;
      rest.push_back(a);
    }
  }
  apply_assignments(cfg, rest);
}

std::string describe(const std::vector<Assignment>& as) {
  std::string s;
  for (const Assignment& a : as) s += (s.empty() ? "" : ", ") + a.key + "=" + a.value;
  return s.empty() ? "the base run" : s;
}

const Axis* find_axis(const std::vector<Axis>& axes, const std::string& key) {
  for (const Axis& a : axes)
    if (a.key == key) return &a;
  return nullptr;
}

// The runs' dimensions: each axis of [axes] (its [quick.axes] namesake in its place), then each
// zip group ([[quick.zip]] in place of every [[zip]]); every key known and swept once.
std::vector<Dimension> dimensions(const SweepPart& main, const SweepPart* q,
                                  const std::string& name) {
  std::vector<Dimension> dims;
  std::set<std::string> used;
  const auto claim = [&](const Axis& a) {
    if (!known_key(a.key)) throw ConfigError(a.at + ": unknown parameter key (see `rct params`)");
    if (!used.insert(a.key).second) throw ConfigError(a.at + ": the key is swept twice");
  };
  for (const Axis& own : main.axes.value_or(std::vector<Axis>())) {
    const Axis* quick_axis = q && q->axes ? find_axis(*q->axes, own.key) : nullptr;
    const Axis& a = quick_axis ? *quick_axis : own;
    claim(a);
    Dimension d{a.key, {}};
    for (const std::string& v : a.values) d.choices.push_back({{a.key, v, a.at}});
    dims.push_back(d);
  }
  const auto& groups = q && q->zip ? q->zip : main.zip;
  for (const std::vector<Axis>& group : groups.value_or(std::vector<std::vector<Axis>>())) {
    Dimension d{"zip", std::vector<Choice>(group.front().values.size())};
    for (const Axis& a : group) {
      claim(a);
      if (a.values.size() != d.choices.size())
        throw ConfigError(a.at + ": " + std::to_string(a.values.size()) + " values, but " +
                          group.front().label + " has " + std::to_string(d.choices.size()) +
                          " (a zip group varies together)");
      for (std::size_t i = 0; i < a.values.size(); ++i)
        d.choices[i].push_back({a.key, a.values[i], a.at});
      d.name += "," + a.key;
    }
    dims.push_back(d);
  }
  std::size_t total = 1;
  for (const Dimension& d : dims) {
    total *= d.choices.size();
    if (total > kMaxRuns)
      throw ConfigError(name + ": the sweep expands to more than " + std::to_string(kMaxRuns) +
                        " runs");
  }
  return dims;
}

// The Cartesian product of the dimensions over `base`, one run per distinct id (sorted), and the
// plan's hash of the ids.
void expand(SweepPlan& plan, const std::vector<Dimension>& dims, const RunConfig& base,
            bool base_tuned) {
  std::size_t total = 1;
  for (const Dimension& d : dims) total *= d.choices.size();
  std::map<std::string, SweepRun> runs;
  std::vector<std::size_t> index(dims.size(), 0);
  for (std::size_t n = 0; n < total; ++n) {
    std::vector<Assignment> as;
    for (std::size_t i = 0; i < dims.size(); ++i)
      for (const Assignment& a : dims[i].choices[index[i]]) as.push_back(a);
    SweepRun r{"", base, base_tuned};
    try {
      apply_run(r.config, r.tuned, as);
      validate(r.config);
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      // Messages that carry file:line already say where; others get the run's coordinates.
      throw ConfigError(what.rfind(plan.source, 0) == 0
                            ? what
                            : plan.source + ": run " + describe(as) + ": " + what);
    }
    if (!scheme_learning_gain(r.config.scheme)) r.tuned = false;
    r.id = run_id(r.config, r.tuned, plan.tuner);
    runs.emplace(r.id, r);  // identical runs (e.g. uncompensated along the eta axis) run once
    for (std::size_t i = dims.size(); i-- > 0;) {  // the last axis varies fastest
      if (++index[i] < dims[i].choices.size()) break;
      index[i] = 0;
    }
  }
  std::string ids;
  for (auto& [id, r] : runs) {
    ids += id + "\n";
    plan.runs.push_back(std::move(r));
  }
  plan.hash = hex16(fnv1a64(ids));
}

}  // namespace

int shard_of(const std::string& id, int n) {
  // Re-hash: ids are already hashes, but shard_of must not depend on how they were formed.
  return int(fnv1a64(id) % std::uint64_t(n)) + 1;
}

SweepPlan parse_sweep(const std::string& text, const std::string& name,
                      const std::vector<Assignment>& overrides, bool quick) {
  const toml::table doc = parse_toml(text, name);
  SweepFile f;
  sweep_format().read(doc, f, document_site(name));
  if (quick && !f.quick)
    throw ConfigError(name + ": no [quick] table: this sweep has no quick variant");
  const SweepPart* q = quick ? &*f.quick : nullptr;
  // [quick] is checked with or without --quick: the variant CI runs must stay valid.
  SweepPlan plan;
  plan.source = name;
  if (f.main.tuner) plan.tuner = tuner_from_toml(*f.main.tuner, f.main.tuner_site, {});
  if (f.quick && f.quick->tuner) {
    const TunerParams t = tuner_from_toml(*f.quick->tuner, f.quick->tuner_site, plan.tuner);
    if (q) plan.tuner = t;
  }
  if (!f.main.base && !f.main.axes && !f.main.zip)
    throw ConfigError(name +
                      ": nothing to sweep: no [base], [axes] or [[zip]] (a single run at the "
                      "defaults needs at least an empty [base] table)");
  if (f.quick && f.quick->axes)
    for (const Axis& a : *f.quick->axes)
      if (!f.main.axes || !find_axis(*f.main.axes, a.key))
        throw ConfigError(a.at + ": not an axis of [axes]");

  RunConfig base;
  bool base_tuned = false;
  if (f.main.base) apply_run(base, base_tuned, *f.main.base);
  if (f.quick && f.quick->base) {
    RunConfig with_quick = base;
    bool quick_tuned = base_tuned;
    apply_run(with_quick, quick_tuned, *f.quick->base);
    if (q) std::tie(base, base_tuned) = std::pair(with_quick, quick_tuned);
  }
  apply_run(base, base_tuned, overrides);
  expand(plan, dimensions(f.main, q, name), base, base_tuned);
  return plan;
}

SweepPlan load_sweep(const std::filesystem::path& file, const std::vector<Assignment>& overrides,
                     bool quick) {
  const auto text = read_text_file(file);
  if (!text) throw ConfigError("cannot read sweep file " + file.string());
  return parse_sweep(*text, file.string(), overrides, quick);
}

}  // namespace rct
