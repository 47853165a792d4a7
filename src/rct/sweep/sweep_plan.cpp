#include "rct/sweep/sweep_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "rct/config/run_identity.hpp"
#include "rct/experiment/run_id.hpp"
#include "rct/experiment/tuning.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/schemes/scheme.hpp"

namespace rct {

namespace {

constexpr std::size_t kMaxRuns = 1000000;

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

std::string value_text(const toml::node& n, const std::string& at) {
  if (auto s = toml_scalar_text(n)) return *s;  // the text experiment files give it too
  if (auto a = n.as_array()) {                  // a three-vector value
    std::string joined;
    for (const toml::node& e : *a) {
      if (!e.is_number()) throw ConfigError(at + ": vector elements must be numbers");
      if (!joined.empty()) joined += ',';
      joined += value_text(e, at);
    }
    if (joined.empty()) throw ConfigError(at + ": empty vector");
    return joined;
  }
  throw ConfigError(at + ": expected a number, boolean, string or vector");
}

std::vector<double> range_values(const toml::table& r, const std::string& at) {
  std::optional<double> from, to, step;
  std::optional<long> count;
  std::string scale = "linear";
  for (const auto& [k, node] : r) {
    const std::string key(k.str());
    if (key == "scale") {
      const auto s = node.value<std::string>();
      if (!s || (*s != "linear" && *s != "log"))
        throw ConfigError(at + ": scale: expected \"linear\" or \"log\"");
      scale = *s;
      continue;
    }
    const auto v = node.value<double>();
    if (!v || !std::isfinite(*v)) throw ConfigError(at + ": " + key + ": expected a number");
    if (key == "from") {
      from = *v;
    } else if (key == "to") {
      to = *v;
    } else if (key == "step") {
      step = *v;
    } else if (key == "count") {
      if (*v < 1 || *v != std::floor(*v))
        throw ConfigError(at + ": count: expected an integer >= 1");
      count = long(*v);
    } else {
      throw ConfigError(at + ": unknown range key '" + key + "' (from, to, count, step, scale)");
    }
  }
  if (!from || !to) throw ConfigError(at + ": a range needs from and to");
  if (count && step) throw ConfigError(at + ": give count or step, not both");
  std::vector<double> v;
  if (scale == "log") {
    if (!count) throw ConfigError(at + ": a log range needs count");
    if (!(*from > 0 && *to > 0)) throw ConfigError(at + ": a log range needs from, to > 0");
    for (long i = 0; i < *count; ++i)
      v.push_back(*count == 1 ? *from
                              : *from * std::pow(*to / *from, double(i) / double(*count - 1)));
    if (*count > 1) v.back() = *to;
  } else if (count) {
    for (long i = 0; i < *count; ++i)
      v.push_back(*count == 1 ? *from : *from + (*to - *from) * double(i) / double(*count - 1));
    if (*count > 1) v.back() = *to;
  } else {
    const double s = step.value_or(1.0);
    if (!(s > 0) || *to < *from)
      throw ConfigError(at + ": a stepped range needs step > 0, to >= from");
    const long n = long(std::floor((*to - *from) / s + 1e-9)) + 1;
    if (n > long(kMaxRuns)) throw ConfigError(at + ": range too long");
    for (long i = 0; i < n; ++i) v.push_back(*from + s * double(i));
  }
  return v;
}

// The values of one axis, as text; `label` is "axes.key" or "zip.key" for messages.
std::vector<std::string> axis_values(const toml::node& n, const std::string& name,
                                     const std::string& label) {
  const std::string at = line_of(name, n) + ": " + label;
  std::vector<std::string> out;
  if (const toml::table* r = n.as_table()) {
    for (double x : range_values(*r, at)) out.push_back(format_double(x));
  } else if (const toml::array* a = n.as_array()) {
    for (const toml::node& e : *a) out.push_back(value_text(e, line_of(name, e) + ": " + label));
  } else {
    out.push_back(value_text(n, at));  // a single value: an axis of one
  }
  if (out.empty()) throw ConfigError(at + ": empty axis");
  return out;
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

}  // namespace

int shard_of(const std::string& id, int n) {
  // Re-hash: ids are already hashes, but shard_of must not depend on how they were formed.
  return int(fnv1a64(id) % std::uint64_t(n)) + 1;
}

SweepPlan parse_sweep(const std::string& text, const std::string& name,
                      const std::vector<Assignment>& overrides, bool quick) {
  const toml::table doc = parse_toml(text, name);
  static const std::set<std::string> top = {"sweep", "base", "tuner", "axes", "zip", "quick"};
  for (const auto& [k, node] : doc)
    if (!top.count(std::string(k.str())))
      throw ConfigError(line_of(name, node) + ": unknown key '" + std::string(k.str()) +
                        "' (sweep, base, tuner, axes, zip, quick)");
  const toml::table* q = nullptr;
  if (const auto* qn = doc.get("quick")) {
    if (!qn->is_table()) throw ConfigError(line_of(name, *qn) + ": quick: expected a table");
    q = qn->as_table();
    for (const auto& [k, node] : *q) {
      static const std::set<std::string> inner = {"base", "tuner", "axes", "zip"};
      if (!inner.count(std::string(k.str())))
        throw ConfigError(line_of(name, node) + ": unknown key 'quick." + std::string(k.str()) +
                          "' (base, tuner, axes, zip)");
    }
  }
  if (quick && !q) throw ConfigError(name + ": no [quick] table: this sweep has no quick variant");
  if (!quick) q = nullptr;
  if (const auto* s = doc.get("sweep")) {
    if (!s->is_table()) throw ConfigError(line_of(name, *s) + ": sweep: expected a table");
    for (const auto& [k, node] : *s->as_table())
      if (k.str() != "description" || !node.is_string())
        throw ConfigError(line_of(name, node) + ": sweep." + std::string(k.str()) +
                          ": only description (a string) is allowed here");
  }

  SweepPlan plan;
  plan.source = name;
  if (const auto* t = doc.get("tuner")) plan.tuner = tuner_from_toml(*t, name);
  if (q && q->get("tuner")) plan.tuner = tuner_from_toml(*q->get("tuner"), name, plan.tuner);
  if (!doc.get("base") && !doc.get("axes") && !doc.get("zip"))
    throw ConfigError(name +
                      ": nothing to sweep: no [base], [axes] or [[zip]] (a single run at the "
                      "defaults needs at least an empty [base] table)");

  RunConfig base;
  bool base_tuned = false;
  if (const auto* b = doc.get("base")) {
    if (!b->is_table()) throw ConfigError(line_of(name, *b) + ": base: expected a table");
    apply_run(base, base_tuned, table_assignments(*b->as_table(), "", name));
  }
  if (q && q->get("base")) {
    if (!q->get("base")->is_table())
      throw ConfigError(line_of(name, *q->get("base")) + ": quick.base: expected a table");
    apply_run(base, base_tuned, table_assignments(*q->get("base")->as_table(), "", name));
  }
  apply_run(base, base_tuned, overrides);

  std::vector<Dimension> dims;
  std::set<std::string> used;
  const auto claim = [&](const std::string& key, const std::string& at) {
    if (!known_key(key)) throw ConfigError(at + ": unknown parameter key (see `rct params`)");
    if (!used.insert(key).second) throw ConfigError(at + ": the key is swept twice");
  };
  if (const auto* a = doc.get("axes")) {
    if (!a->is_table()) throw ConfigError(line_of(name, *a) + ": axes: expected a table");
    const toml::table* qa = q && q->get("axes") ? q->get("axes")->as_table() : nullptr;
    if (q && q->get("axes") && !qa)
      throw ConfigError(line_of(name, *q->get("axes")) + ": quick.axes: expected a table");
    if (qa)
      for (const auto& [k, node] : *qa)
        if (!a->as_table()->get(k.str()))
          throw ConfigError(line_of(name, node) + ": quick.axes." + std::string(k.str()) +
                            ": not an axis of [axes]");
    for (const auto& [k, n] : *a->as_table()) {
      const toml::node& node = qa && qa->get(k.str()) ? *qa->get(k.str()) : n;
      const std::string key(k.str());
      const std::string at = line_of(name, node) + ": axes." + key;
      claim(key, at);
      Dimension d{key, {}};
      for (const std::string& v : axis_values(node, name, "axes." + key))
        d.choices.push_back({{key, v, at}});
      dims.push_back(d);
    }
  }
  // [[quick.zip]] groups replace every [[zip]] group.
  if (const auto* z = q && q->get("zip") ? q->get("zip") : doc.get("zip")) {
    if (!z->is_array_of_tables())
      throw ConfigError(line_of(name, *z) + ": zip: expected [[zip]] tables");
    for (const toml::node& g : *z->as_array()) {
      const std::string gat = line_of(name, g) + ": zip";
      Dimension d{"zip", {}};
      std::size_t length = 0;
      std::string first;
      for (const auto& [k, node] : *g.as_table()) {
        const std::string key(k.str());
        const std::string at = line_of(name, node) + ": zip." + key;
        claim(key, at);
        const std::vector<std::string> values = axis_values(node, name, "zip." + key);
        if (d.choices.empty()) {
          length = values.size();
          d.choices.resize(length);
          first = key;
        } else if (values.size() != length) {
          throw ConfigError(at + ": " + std::to_string(values.size()) + " values, but zip." +
                            first + " has " + std::to_string(length) +
                            " (a zip group varies together)");
        }
        for (std::size_t i = 0; i < length; ++i) d.choices[i].push_back({key, values[i], at});
        d.name += "," + key;
      }
      if (d.choices.empty()) throw ConfigError(gat + ": empty zip group");
      dims.push_back(d);
    }
  }

  std::size_t total = 1;
  for (const Dimension& d : dims) {
    total *= d.choices.size();
    if (total > kMaxRuns)
      throw ConfigError(name + ": the sweep expands to more than " + std::to_string(kMaxRuns) +
                        " runs");
  }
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
      throw ConfigError(what.rfind(name, 0) == 0 ? what
                                                 : name + ": run " + describe(as) + ": " + what);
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
  return plan;
}

SweepPlan load_sweep(const std::filesystem::path& file, const std::vector<Assignment>& overrides,
                     bool quick) {
  const auto text = read_text_file(file);
  if (!text) throw ConfigError("cannot read sweep file " + file.string());
  return parse_sweep(*text, file.string(), overrides, quick);
}

}  // namespace rct
