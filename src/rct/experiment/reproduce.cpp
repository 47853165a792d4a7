#include "rct/experiment/reproduce.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "rct/batch/job_pool.hpp"
#include "rct/build_info.hpp"
#include "rct/config/assembly.hpp"
#include "rct/config/run_identity.hpp"
#include "rct/experiment/claims.hpp"
#include "rct/experiment/run_output.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/io/number_text.hpp"
#include "rct/metrics/converged_level.hpp"
#include "rct/metrics/quantile.hpp"

namespace rct {

std::string paper_key(int table, const std::string& gains, const std::string& scheme,
                      const std::string& signal) {
  return std::to_string(table) + "/" + gains + "/" + scheme + "/" + signal;
}

std::map<std::string, PaperValues> read_paper_values(const std::filesystem::path& file) {
  const auto text = read_text_file(file);
  if (!text) throw ConfigError("cannot read paper values " + file.string());
  std::vector<std::vector<std::string>> rows;
  try {
    rows = parse_csv(*text, file.string());
  } catch (const std::runtime_error& e) {
    throw ConfigError(e.what());
  }
  const std::vector<std::string> expected = {"table",  "gains",    "KD",  "KP",
                                             "scheme", "signal",   "eta", "alpha",
                                             "Ep_rad", "Ev_rad_s", "Ec_m"};
  if (rows.empty() || rows[0] != expected)
    throw ConfigError(file.string() + ":1: unexpected header (want " +
                      "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m)");
  std::map<std::string, PaperValues> m;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string>& c = rows[i];
    const std::string at = file.string() + ":" + std::to_string(i + 1);
    if (c.size() == 1 && c[0].empty()) continue;  // a blank line
    if (c.size() != expected.size()) throw ConfigError(at + ": expected 11 cells");
    PaperValues p;
    int table = 0;
    try {
      table = std::stoi(c[0]);
      if (!c[6].empty()) p.eta = std::stod(c[6]);
      if (!c[7].empty()) p.alpha = std::stod(c[7]);
      p.ep = std::stod(c[8]);
      p.ev = std::stod(c[9]);
      p.ec = std::stod(c[10]);
    } catch (const std::exception&) {
      throw ConfigError(at + ": malformed number");
    }
    m[paper_key(table, c[1], c[4], c[5])] = p;
  }
  return m;
}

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
    tc.seeded = scheme_random_start(tc.scheme);
    tc.gain = scheme_learning_gain(tc.scheme);
    tc.tuned = tc.tuned && tc.gain;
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
    tc.seeded = tc.seeded || tc.config.sensing.q_noise_rad > 0;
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
  s << "\n[tuner]\nlog10_lo = " << toml_value(format_double(t.log10_lo))
    << "\nlog10_hi = " << toml_value(format_double(t.log10_hi))
    << "\nglobal_evals = " << t.global_evals << "\nlocal_evals = " << t.local_evals
    << "\nglobal_algorithm = " << toml_value(t.global_algorithm)
    << "\nlocal_algorithm = " << toml_value(t.local_algorithm)
    << "\nobjective = " << toml_value(t.objective) << "\n";
  if (t.guarded())  // only where set: experiment files written before the guard stay as they were
    s << "guard_cycles = " << t.guard_cycles
      << "\nguard_margin = " << toml_value(format_double(t.guard_margin))
      << "\nguard_ev_factor = " << toml_value(format_double(t.guard_ev_factor)) << "\n";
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
    if (c.network)
      s << "eta = " << (c.tuned ? "\"tuned\"" : toml_value(format_double(c.fixed_eta))) << "\n";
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

std::string config_identity(const TableConfig& c) {
  return (c.tuned ? "tuned\n" : "fixed\n") + run_identity(c.config, c.tuned ? c.gain->key : "");
}

namespace {

// E_p and E_v of every cycle of a run in its reading (NaN where a divergence left it empty).
void cycle_measures(const RunConfig& cfg, const RunResult& r, std::vector<double>& ep,
                    std::vector<double>& ev) {
  ep.clear();
  ev.clear();
  for (std::size_t k = 0; k < r.cycle_position.size(); ++k) {
    // A diverged run's last cycle with samples is cut short: not a cycle's measure either.
    const bool cut =
        r.diverged && (k + 1 == r.cycle_position.size() || r.cycle_position[k + 1].count() == 0);
    const bool empty = cut || r.cycle_position[k].count() == 0;
    ep.push_back(empty ? std::nan("") : r.cycle_position[k].reading(cfg.reading));
    ev.push_back(empty ? std::nan("") : r.cycle_velocity[k].reading(cfg.reading));
  }
}

// One configuration at seed offset `seed` (0: the row's own seeds, with its time series).
ConfigOutcome run_one(const TableConfig& tc, bool timeseries, const ExperimentPlan& plan, int seed,
                      std::atomic<long>& evals) {
  ConfigOutcome o;
  RunConfig cfg = at_seed(tc.config, seed);
  if (tc.tuned) {
    const TuneResult t = tune_config(cfg, plan.tuner);
    evals += t.evaluations + t.guard_simulations;
    o.tune_evaluations = t.evaluations;
    o.tune_guard_simulations = t.guard_simulations;
    o.tune_ev_limit = t.ev_limit_value;
    o.tune_found = t.found;
    o.tune_edge = t.edge_value;
    o.tune_edge_reason = t.edge_reason;
    o.tune_on_bound = t.on_bound;
    o.tune_guard = t.found ? t.best.guard : "";
    o.tune_rejected = t.rejected;
    apply_tuned(cfg, t, plan.tuner);
  }
  if (tc.gain) o.gain = gain_value(cfg, *tc.gain);
  if (timeseries) {
    TimeseriesCsv series(network_outputs(*schemes().make(cfg.scheme)), kTimeseriesStride);
    o.run = run_closed_loop(cfg, &series);
    o.timeseries_csv = series.text();
  } else {
    o.run = run_closed_loop(cfg);
  }
  ++evals;
  o.seed_ep = {measure(cfg, o.run, "Ep")};
  o.seed_cycle_ep.resize(1);
  o.seed_cycle_ev.resize(1);
  cycle_measures(cfg, o.run, o.seed_cycle_ep[0], o.seed_cycle_ev[0]);
  if (tc.network && tc.paper && tc.paper->eta) {
    RunConfig p = at_seed(tc.config, seed);
    p.eta = scaled_paper_eta(plan, *tc.paper->eta);
    if (tc.paper->alpha) p.alpha = *tc.paper->alpha;
    o.paper_eta_run = run_closed_loop(p);
    o.seed_ep_paper = {measure(p, *o.paper_eta_run, "Ep")};
    ++evals;
  }
  return o;
}

}  // namespace

std::vector<ConfigOutcome> run_plan(const ExperimentPlan& plan, int jobs,
                                    const std::function<void(const Progress&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::size_t> unique_index(plan.configs.size());
  std::vector<std::size_t> unique;  // plan index of each distinct configuration
  std::vector<char> want_series;    // any configuration of the group asks for its time series
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const auto [it, inserted] = seen.emplace(config_identity(plan.configs[i]), unique.size());
    if (inserted) {
      unique.push_back(i);
      want_series.push_back(0);
    }
    unique_index[i] = it->second;
    want_series[it->second] |= char(plan.configs[i].timeseries);
  }
  // Work: every distinct configuration at each of its claim seeds (a row whose run draws from no
  // seed has one), the longest (tuned) first: the wall time is bound by the last.
  std::vector<std::pair<std::size_t, int>> work;  // (distinct configuration, seed offset)
  std::vector<double> cost;
  for (std::size_t k = 0; k < unique.size(); ++k) {
    const TableConfig& c = plan.configs[unique[k]];
    const double each =
        expected_cost(c.config, c.tuned, plan.tuner) + (c.network && c.paper ? 1.0 : 0.0);
    for (int seed = 0; seed < (c.seeded ? plan.claim_seeds : 1); ++seed) {
      work.emplace_back(k, seed);
      cost.push_back(each);
    }
  }
  std::vector<ConfigOutcome> ran(work.size());
  std::atomic<long> evals{0};
  int done = 0;
  std::mutex report;
  run_jobs(longest_first(cost), jobs, [&](std::size_t w) {  // results stay in work order: slot w
    const auto [k, seed] = work[w];
    ran[w] = run_one(plan.configs[unique[k]], seed == 0 && want_series[k] != 0, plan, seed, evals);
    const std::lock_guard lock(report);
    ++done;
    if (progress)
      progress({done, int(work.size()), evals.load(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  });
  // Seed 0 is the configuration's outcome; the other seeds add their E_p to it.
  std::vector<ConfigOutcome> results(unique.size());
  for (std::size_t w = 0; w < work.size(); ++w) {
    const auto [k, seed] = work[w];
    if (seed == 0) {
      results[k] = std::move(ran[w]);
    } else {
      results[k].seed_ep.push_back(ran[w].seed_ep.front());
      results[k].seed_cycle_ep.push_back(ran[w].seed_cycle_ep.front());
      results[k].seed_cycle_ev.push_back(ran[w].seed_cycle_ev.front());
      if (!ran[w].seed_ep_paper.empty())
        results[k].seed_ep_paper.push_back(ran[w].seed_ep_paper.front());
    }
  }
  std::vector<ConfigOutcome> out;
  for (std::size_t i = 0; i < plan.configs.size(); ++i) out.push_back(results[unique_index[i]]);
  return out;
}

namespace {

std::string fmt(double v) { return format_double(v); }

double ratio(double ours, double paper) { return paper != 0 ? ours / paper : std::nan(""); }

struct Measures {
  double ep, ev, ec;
  bool diverged;
};

Measures measures_of(const RunConfig& cfg, const RunResult& r) {
  return {measure(cfg, r, "Ep"), measure(cfg, r, "Ev"), measure(cfg, r, "Ec"), r.diverged};
}

// E_p and E_v of every cycle of every row (the learning curves), in the row's reading.
std::string cycles_csv(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  std::string s = "table,gains,scheme,signal,cycle,Ep,Ev\n";
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    const std::vector<NormAccumulator>& cycles = out[i].run.cycle_position;
    for (std::size_t k = 0; k < cycles.size(); ++k) {
      // A diverged run's later cycles hold no samples: no row rather than a misleading 0.
      if (cycles[k].count() == 0) continue;
      s += std::to_string(c.table) + "," + c.gains + "," + c.scheme + "," +
           (c.network ? c.signal : "") + "," + std::to_string(k + 1) + "," +
           format_double(cycles[k].reading(c.config.reading)) + "," +
           format_double(out[i].run.cycle_velocity[k].reading(c.config.reading)) + "\n";
    }
  }
  return s;
}

// E_p and E_v of every cycle of every seeded row at every claim seed.
std::string seed_cycles_csv(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  std::string s = "table,gains,scheme,signal,seed_offset,cycle,Ep,Ev\n";
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    const ConfigOutcome& o = out[i];
    for (std::size_t seed = 0; seed < o.seed_cycle_ep.size(); ++seed)
      for (std::size_t k = 0; k < o.seed_cycle_ep[seed].size(); ++k)
        s += std::to_string(c.table) + "," + c.gains + "," + c.scheme + "," +
             (c.network ? c.signal : "") + "," + std::to_string(seed) + "," +
             std::to_string(k + 1) + "," + format_double(o.seed_cycle_ep[seed][k]) + "," +
             format_double(o.seed_cycle_ev[seed][k]) + "\n";
  }
  return s;
}

// The rows the converged-level comparison covers (they run at least twice its cycles), each with
// its E_p and E_v levels, and the index of its table's reference row (or npos).
struct ConvergedRow {
  std::size_t index, reference;
  ConvergedLevel ep, ev;
};

std::vector<ConvergedRow> converged_rows(const ExperimentPlan& plan,
                                         const std::vector<ConfigOutcome>& out) {
  std::vector<ConvergedRow> rows;
  const int n = plan.converged_cycles;
  if (n == 0) return rows;
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    if (c.config.cycles < 2 * n) continue;
    rows.push_back({i, std::string::npos, converged_level(out[i].seed_cycle_ep, n),
                    converged_level(out[i].seed_cycle_ev, n)});
  }
  for (ConvergedRow& r : rows)
    for (const ConvergedRow& ref : rows)
      if (plan.configs[ref.index].table == plan.configs[r.index].table &&
          plan.configs[ref.index].scheme == plan.converged_reference) {
        r.reference = &ref - rows.data();
        break;
      }
  return rows;
}

std::string converged_csv(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  std::string s =
      "table,gains,scheme,signal,seeds,diverged_seeds,first_cycle,last_cycle,Ep,Ep_lo,Ep_hi,Ev,"
      "Ev_lo,Ev_hi,reference,Ep_verdict,Ep_ratio,Ev_verdict,Ev_ratio\n";
  const std::vector<ConvergedRow> rows = converged_rows(plan, out);
  for (const ConvergedRow& r : rows) {
    const TableConfig& c = plan.configs[r.index];
    s += std::to_string(c.table) + "," + c.gains + "," + c.scheme + "," +
         (c.network ? c.signal : "") + "," + std::to_string(r.ep.seeds) + "," +
         std::to_string(r.ep.diverged) + "," +
         std::to_string(c.config.cycles - plan.converged_cycles + 1) + "," +
         std::to_string(c.config.cycles) + "," + fmt(r.ep.level) + "," + fmt(r.ep.lo) + "," +
         fmt(r.ep.hi) + "," + fmt(r.ev.level) + "," + fmt(r.ev.lo) + "," + fmt(r.ev.hi) + ",";
    if (r.reference == std::string::npos) {
      s += ",,,,\n";
      continue;
    }
    const ConvergedRow& ref = rows[r.reference];
    const Verdict p = compare_levels(r.ep, ref.ep), v = compare_levels(r.ev, ref.ev);
    s += plan.converged_reference + "," + (&r == &ref ? "reference" : p.verdict) + "," +
         fmt(p.ratio) + "," + (&r == &ref ? "reference" : v.verdict) + "," + fmt(v.ratio) + "\n";
  }
  return s;
}

std::string level_cell(const ConvergedLevel& l) {
  if (l.diverged > 0)
    return "diverged (" + std::to_string(l.diverged) + " of " + std::to_string(l.seeds) + " seeds)";
  return short_number(l.level) + " [" + short_number(l.lo) + ", " + short_number(l.hi) + "]";
}

std::string verdict_cell(const Verdict& v, const ConvergedLevel& row) {
  if (v.verdict == "diverged") return row.diverged > 0 ? "—" : "reference diverged";
  const std::string ratio = short_number(v.ratio, 2) + "×";
  return v.verdict == "tie" ? "tie (" + ratio + ")" : "**" + v.verdict + "** (" + ratio + ")";
}

std::string converged_md(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  const std::vector<ConvergedRow> rows = converged_rows(plan, out);
  if (rows.empty()) return "";
  std::ostringstream s;
  const int n = plan.converged_cycles;
  s << "\n## Converged level: the last " << n << " cycles";
  if (plan.claim_seeds > 1) s << ", " << plan.claim_seeds << " seeds where the run draws from one";
  s << "\n\nPer row and seed, the median of E_p (and of E_v) over the last " << n
    << " cycles; the level is the median over the seeds (a row whose run draws from no seed has "
       "one), and [lo, hi] the smallest and largest single cycle over those cycles and seeds. "
       "Every gain tuned at each seed. Against `"
    << plan.converged_reference
    << "` in the same table: **ahead** only when the row's whole spread lies below the "
       "reference's, **behind** when above, *tie* when they overlap; the ratio is the row's level "
       "over the reference's (< 1: lower). Rows that run fewer than "
    << 2 * n << " cycles are left out.\n";
  int table = -1;
  for (const ConvergedRow& r : rows) {
    const TableConfig& c = plan.configs[r.index];
    if (c.table != table) {
      table = c.table;
      s << "\n| table | gains | scheme | signal | seeds | E_p level [lo, hi] | E_p vs "
        << plan.converged_reference << " | E_v level [lo, hi] | E_v vs " << plan.converged_reference
        << " |\n|---|---|---|---|---|---|---|---|---|\n";
    }
    s << "| " << c.table << " | " << c.gains << " | " << c.scheme << " | "
      << (c.network ? c.signal : "—") << " | " << r.ep.seeds << " | " << level_cell(r.ep) << " | ";
    if (r.reference == std::string::npos) {
      s << "— | " << level_cell(r.ev) << " | — |\n";
      continue;
    }
    const ConvergedRow& ref = rows[r.reference];
    const bool self = &r == &ref;
    s << (self ? "reference" : verdict_cell(compare_levels(r.ep, ref.ep), r.ep)) << " | "
      << level_cell(r.ev) << " | "
      << (self ? "reference" : verdict_cell(compare_levels(r.ev, ref.ev), r.ev)) << " |\n";
  }
  return s.str();
}

// The learning gain a row ran at: eta as a number, another scheme's gain with its symbol.
std::string gain_cell(const TableConfig& c, const ConfigOutcome& o) {
  if (!c.gain) return "—";
  if (c.gain->key == "learning.eta") return short_number(o.gain);
  return c.gain->symbol + " = " + short_number(o.gain);
}

std::string table_csv(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out, int table,
                      bool paper_eta) {
  std::string s =
      "table,gains,KD,KP,scheme,signal,eta,alpha,Ep,Ev,Ec,status,paper_eta,paper_Ep,paper_Ev,"
      "paper_Ec,ratio_Ep,ratio_Ev,ratio_Ec,gain_key,gain\n";
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    if (table && c.table != table) continue;
    const RunResult* r = &out[i].run;
    double eta = out[i].gain, alpha = c.config.alpha;
    if (paper_eta) {
      if (!out[i].paper_eta_run) continue;
      r = &*out[i].paper_eta_run;
      eta = scaled_paper_eta(plan, *c.paper->eta);
      if (c.paper->alpha) alpha = *c.paper->alpha;
    }
    const bool network = c.network;
    const Measures m = measures_of(c.config, *r);
    const PaperValues p = c.paper.value_or(
        PaperValues{std::nullopt, std::nullopt, std::nan(""), std::nan(""), std::nan("")});
    s += std::to_string(c.table) + "," + c.gains + "," + get_parameter(c.config, "gains.kd") + "," +
         get_parameter(c.config, "gains.kp") + "," + c.scheme + "," + (network ? c.signal : "") +
         "," + (network ? fmt(eta) : "") + "," + (network ? fmt(alpha) : "") + "," + fmt(m.ep) +
         "," + fmt(m.ev) + "," + fmt(m.ec) + "," + (m.diverged ? "diverged" : "ok") + "," +
         (p.eta ? fmt(*p.eta) : "") + "," + fmt(p.ep) + "," + fmt(p.ev) + "," + fmt(p.ec) + "," +
         fmt(ratio(m.ep, p.ep)) + "," + fmt(ratio(m.ev, p.ev)) + "," + fmt(ratio(m.ec, p.ec)) +
         "," + (c.gain ? c.gain->key + "," + fmt(paper_eta ? eta : out[i].gain) : ",") + "\n";
  }
  return s;
}

// Median |log10(ours / paper)| per row group and measure, at tuned and at the paper's eta; then
// one median over every network cell (all three measures) of the fitted and of the predicted rows,
// with the count of diverged rows: a diverged or missing cell counts as infinitely far.
std::string closeness_md(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out,
                         bool calibrated) {
  struct Group {
    const char* name;
    std::function<bool(const TableConfig&)> has;
  };
  const std::vector<Group> groups = {
      {"uncompensated", [](const TableConfig& c) { return c.scheme == "uncompensated"; }},
      {"A, B (Tables 1–2)",
       [](const TableConfig& c) { return c.table <= 2 && (c.scheme == "A" || c.scheme == "B"); }},
      {"C", [](const TableConfig& c) { return c.table <= 2 && c.scheme == "C"; }},
      {"feedforward",
       [](const TableConfig& c) { return c.table <= 2 && c.scheme == "feedforward"; }},
      {"Table 3 signals (B)", [](const TableConfig& c) { return c.table == 3; }}};
  const auto median = [](const std::vector<double>& v) { return quantile(v, 0.5); };
  const auto text = [](double v) {
    return std::isinf(v) ? std::string("diverged") : short_number(v, 2);
  };
  const auto far = [](const Measures& m, double ours, double paper) {
    return m.diverged || !(ours > 0) ? INFINITY : std::abs(std::log10(ours / paper));
  };
  // [tuned/paper][Ep/Ev/Ec] distances of one row.
  const auto distances = [&](std::size_t i) {
    const TableConfig& c = plan.configs[i];
    const Measures t = measures_of(c.config, out[i].run);
    const Measures p = out[i].paper_eta_run ? measures_of(c.config, *out[i].paper_eta_run) : t;
    std::array<std::array<double, 3>, 2> d{};
    for (int k = 0; k < 2; ++k) {
      const Measures& m = k == 0 ? t : p;
      d[k] = {far(m, m.ep, c.paper->ep), far(m, m.ev, c.paper->ev), far(m, m.ec, c.paper->ec)};
    }
    return d;
  };
  std::ostringstream s;
  s << "\n## How close to the paper\n\n"
    << "Median over the rows of each group of |log10(ours / paper)| (0 = the paper's value; 1 = "
       "ten times off; a diverged run counts as infinitely far).";
  if (plan.paper_eta_scale != 1.0)
    s << " \"Paper η\" runs use " << short_number(plan.paper_eta_scale, 3)
      << " × the paper's η (`paper_eta_scale`).";
  if (calibrated)
    s << " Fitted rows (a calibration fitted some of their measures, network rows at the "
         "calibration's η setting) apart from the held-out rows it never saw.";
  s << "\n\n| row group | cells | rows | E_p tuned η | E_p paper η | E_v tuned η | E_v paper η | "
       "E_c tuned η | E_c paper η |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const Group& g : groups) {
    for (const bool fitted_part : {true, false}) {
      if (!calibrated && fitted_part) continue;
      std::array<std::array<std::vector<double>, 3>, 2> d;
      std::size_t rows = 0;
      for (std::size_t i = 0; i < plan.configs.size(); ++i) {
        const TableConfig& c = plan.configs[i];
        if (!g.has(c) || !c.paper) continue;
        if (calibrated && c.fitted.empty() == fitted_part) continue;
        const auto di = distances(i);
        for (int k = 0; k < 2; ++k)
          for (int m = 0; m < 3; ++m) d[std::size_t(k)][std::size_t(m)].push_back(di[k][m]);
        ++rows;
      }
      if (rows == 0) continue;
      s << "| " << g.name << " | " << (calibrated ? (fitted_part ? "fitted" : "held out") : "all")
        << " | " << rows << " |";
      for (int m = 0; m < 3; ++m)
        for (int k = 0; k < 2; ++k)
          s << " " << text(median(d[std::size_t(k)][std::size_t(m)])) << " |";
      s << "\n";
    }
  }
  // One figure per part: every measure of every distinct network row (Table 3 repeats B/v of
  // Tables 1-2: counted once), and how many of those rows diverged. The paper-eta figures leave
  // out a row without a paper eta.
  s << "\nEvery distinct network row, all three measures pooled:\n\n"
    << "| network rows | rows | median tuned η | diverged rows tuned η | rows at paper η | "
       "median paper η | diverged rows paper η |\n|---|---|---|---|---|---|---|\n";
  for (const bool fitted_part : {true, false}) {
    if (!calibrated && fitted_part) continue;
    std::array<std::vector<double>, 2> pooled;
    std::array<int, 2> diverged{0, 0}, rows{0, 0};
    std::set<std::string> seen;
    for (std::size_t i = 0; i < plan.configs.size(); ++i) {
      const TableConfig& c = plan.configs[i];
      if (!c.network || !c.paper) continue;
      if (calibrated && c.fitted.empty() == fitted_part) continue;
      if (!seen.insert(config_identity(c)).second) continue;
      const auto di = distances(i);
      for (std::size_t k = 0; k < 2; ++k) {
        if (k == 1 && !out[i].paper_eta_run) continue;
        const RunResult& r = k == 0 ? out[i].run : *out[i].paper_eta_run;
        ++rows[k];
        diverged[k] += r.diverged ? 1 : 0;
        pooled[k].insert(pooled[k].end(), di[k].begin(), di[k].end());
      }
    }
    if (rows[0] == 0) continue;
    s << "| " << (calibrated ? (fitted_part ? "fitted" : "held out") : "all") << " | " << rows[0]
      << " | " << text(median(pooled[0])) << " | " << diverged[0] << " | " << rows[1] << " | "
      << (rows[1] ? text(median(pooled[1])) : std::string("—")) << " | " << diverged[1] << " |\n";
  }
  return s.str();
}

bool has_paper_values(const ExperimentPlan& plan) {
  return std::any_of(plan.configs.begin(), plan.configs.end(),
                     [](const TableConfig& c) { return c.paper.has_value(); });
}

// Decades from a tuned gain up to the smallest gain seen to diverge (or be rejected) above it.
double decades_to_edge(const ConfigOutcome& o) { return std::log10(o.tune_edge / o.gain); }

// Every tuned row's gain against its stability edge: the tuner's trace, read from above.
std::string tuned_gains_csv(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  std::string s =
      "table,gains,scheme,signal,gain_key,gain,edge,edge_reason,decades_to_edge,ev_limit,on_bound,"
      "guard,rejected,evaluations,guard_simulations\n";
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    const ConfigOutcome& o = out[i];
    if (!c.tuned) continue;
    s += std::to_string(c.table) + "," + c.gains + "," + c.scheme + "," +
         (c.network ? c.signal : "") + "," + c.gain->key + "," + fmt(o.gain) + "," +
         fmt(o.tune_edge) + "," + o.tune_edge_reason + "," + fmt(decades_to_edge(o)) + "," +
         fmt(o.tune_ev_limit) + "," + (o.tune_on_bound ? "true" : "false") + "," + o.tune_guard +
         "," + std::to_string(o.tune_rejected) + "," + std::to_string(o.tune_evaluations) + "," +
         std::to_string(o.tune_guard_simulations) + "\n";
  }
  return s;
}

std::string tuned_gains_md(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  std::ostringstream s;
  const TunerParams& t = plan.tuner;
  s << "\n## Tuned gains and their stability edge\n\n"
    << "The edge is the smallest gain above the tuned one that the tuner saw diverge: within the "
       "run";
  if (t.guarded()) {
    std::vector<std::string> rules;
    if (t.guard_cycles > 0)
      rules.push_back("stable over " + std::to_string(t.guard_cycles) + " cycles");
    if (t.guard_margin > 0)
      rules.push_back("so is the gain " + short_number(t.guard_margin) + " decades above");
    if (t.guard_ev_factor > 0)
      rules.push_back("E_v within " + short_number(t.guard_ev_factor) + " × uncompensated's");
    s << ", or over the stability guard's cycles (*later*: a candidate or its margin gain). The "
         "guard: ";
    for (std::size_t k = 0; k < rules.size(); ++k) s << (k ? ", " : "") << rules[k];
    s << ", asked of every candidate that would become the best; a rejected one scores as "
         "diverged";
  } else {
    s << " (no stability guard: `[tuner] guard_cycles`, `guard_margin`, `guard_ev_factor`)";
  }
  s << ". The true edge lies at or below it";
  if (t.guard_margin > 0)
    s << ", and above the tuned gain × 10^" << short_number(t.guard_margin) << ", which ran stable";
  s << "; \"—\": nothing diverged below the search's upper bound.";
  if (t.guard_ev_factor > 0)
    s << " *E_v limit*: the smallest gain above that the E_v bound rejected (a limit of the "
         "protocol, not of stability).";
  s << "\n\n| table | gains | scheme | signal | tuned gain | edge | diverged | decades to edge |"
    << (t.guard_ev_factor > 0 ? " E_v limit |" : "") << " on a bound |"
    << (t.guarded() ? " rejected | guard runs |" : "") << "\n|---|---|---|---|---|---|---|---|"
    << (t.guard_ev_factor > 0 ? "---|" : "") << "---|" << (t.guarded() ? "---|---|" : "") << "\n";
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    const ConfigOutcome& o = out[i];
    if (!c.tuned) continue;
    const bool edge = std::isfinite(o.tune_edge);
    s << "| " << c.table << " | " << c.gains << " | " << c.scheme << " | "
      << (c.network ? c.signal : "—") << " | " << gain_cell(c, o) << " | "
      << (edge ? short_number(o.tune_edge) : "—") << " | "
      << (edge ? (o.tune_edge_reason == "diverged" ? "in the run" : "later") : "—") << " | "
      << (edge ? short_number(decades_to_edge(o), 2) : "—") << " |";
    if (t.guard_ev_factor > 0)
      s << " " << (std::isfinite(o.tune_ev_limit) ? short_number(o.tune_ev_limit) : "—") << " |";
    s << " " << (o.tune_on_bound ? "**yes**" : "no") << " |";
    if (t.guarded()) s << " " << o.tune_rejected << " | " << o.tune_guard_simulations << " |";
    s << "\n";
  }
  return s.str();
}

std::string tables_md(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  std::ostringstream s;
  bool second_cycle = true;
  for (const TableConfig& c : plan.configs)
    second_cycle = second_cycle && c.config.measure_cycle == 2;
  s << "# " << (plan.title.empty() ? "Tables 1–3: ours beside the paper's" : plan.title) << "\n\n"
    << "Generated by `rct reproduce` from `" << plan.source << "`. Measures over "
    << (second_cycle ? "the second cycle" : "the cycle each table names")
    << "; E_p, E_v, E_c as sums of " << to_string(plan.configs.front().config.reading)
    << " norms (eq. 18). η (or the scheme's own learning gain) tuned per configuration";
  const bool with_paper = has_paper_values(plan);
  if (with_paper)
    s << " (ours) vs the paper's hand-optimised η. The right-hand column is ours at the paper's "
      << (plan.paper_eta_scale == 1.0
              ? std::string("own η")
              : "η times " + short_number(plan.paper_eta_scale, 3) + " (`paper_eta_scale`)")
      << ".\n";
  else
    s << ". No paper values: this experiment is not one the paper ran.\n";
  bool calibrated = false;
  for (const TableConfig& c : plan.configs) calibrated = calibrated || !c.fitted.empty();
  if (calibrated)
    s << "\nThis experiment was calibrated (`rct calibrate`): the column *cell* says which "
         "measures "
         "of each row were fitted to the paper's values (a network row's at the η the calibration "
         "used, the paper's by default: the column E_p at paper η); every other value is a "
         "prediction.\n";
  std::map<int, std::string> titles = {
      {1, "Table 1: high gains (K_D = 50, K_P = 625)"},
      {2, "Table 2: low gains (K_D = 10, K_P = 25)"},
      {3, "Table 3: Scheme B with the training signals v, vPD, vP"}};
  for (const auto& [n, title] : plan.titles) titles[n] = title;
  std::set<int> tables;
  for (const TableConfig& c : plan.configs) tables.insert(c.table);
  for (const int t : tables) {
    s << "\n## " << (titles.count(t) ? titles[t] : "Table " + std::to_string(t)) << "\n\n"
      << (with_paper
              ? "| gains | scheme | signal | η (gain) ours | η paper | E_p ours | E_p paper | "
                "E_v ours | E_v paper | E_c ours | E_c paper | E_p at paper η |"
              : "| gains | scheme | signal | η (gain) | E_p | E_v | E_c |")
      << (calibrated ? " cell |" : "") << "\n"
      << (with_paper ? "|---|---|---|---|---|---|---|---|---|---|---|---|"
                     : "|---|---|---|---|---|---|---|")
      << (calibrated ? "---|" : "") << "\n";
    for (std::size_t i = 0; i < plan.configs.size(); ++i) {
      const TableConfig& c = plan.configs[i];
      if (c.table != t) continue;
      const Measures m = measures_of(c.config, out[i].run);
      const bool network = c.network;
      std::string at_paper = "—";
      if (out[i].paper_eta_run) {
        const Measures pm = measures_of(c.config, *out[i].paper_eta_run);
        at_paper = pm.diverged ? "diverged" : short_number(pm.ep);
      }
      const auto paper = [&](double PaperValues::*f) {
        return c.paper ? short_number((*c.paper).*f) : std::string("—");
      };
      s << "| " << c.gains << " | " << c.scheme << " | " << (network ? c.signal : "—") << " | "
        << gain_cell(c, out[i]) << " | ";
      if (!with_paper) {
        s << (m.diverged ? "diverged" : short_number(m.ep)) << " | " << short_number(m.ev) << " | "
          << short_number(m.ec) << " |\n";
        continue;
      }
      s << (c.paper && c.paper->eta ? short_number(*c.paper->eta) : "—") << " | "
        << (m.diverged ? "diverged" : short_number(m.ep)) << " | " << paper(&PaperValues::ep)
        << " | " << short_number(m.ev) << " | " << paper(&PaperValues::ev) << " | "
        << short_number(m.ec) << " | " << paper(&PaperValues::ec) << " | " << at_paper << " |";
      if (calibrated) {
        std::string fitted;
        for (const std::string& f : c.fitted) fitted += (fitted.empty() ? "" : ", ") + f;
        s << (fitted.empty() ? " predicted" : " fitted: " + fitted) << " |";
      }
      s << "\n";
    }
  }
  if (with_paper) s << closeness_md(plan, out, calibrated);
  bool any_tuned = false;
  for (const TableConfig& c : plan.configs) any_tuned = any_tuned || c.tuned;
  s << converged_md(plan, out);
  if (any_tuned) s << tuned_gains_md(plan, out);
  return s.str();
}

// E_p lookup by (gains, scheme, signal) in the tuned results or the paper-eta runs, at claim seed
// `seed` (0: the rows' own). A row without a network has one value for every seed; at the paper's
// eta a network row without a paper eta is passed over, as if missing.
struct Lookup {
  const ExperimentPlan& plan;
  const std::vector<ConfigOutcome>& out;
  bool paper_eta;
  std::size_t seed = 0;
  double ep(const std::string& gains, const std::string& scheme, const std::string& signal) const {
    for (std::size_t i = 0; i < plan.configs.size(); ++i) {
      const TableConfig& c = plan.configs[i];
      if (c.gains != gains || c.scheme != scheme) continue;
      if (c.network && c.signal != signal) continue;
      if (!c.network) return out[i].seed_ep.at(0);
      const std::vector<double>& v = paper_eta ? out[i].seed_ep_paper : out[i].seed_ep;
      if (v.empty()) continue;
      return v.at(seed);
    }
    return std::nan("");
  }
  EpLookup function() const {
    return [this](const std::string& g, const std::string& sc, const std::string& si) {
      return ep(g, sc, si);
    };
  }
};

// E_p of every network row at every claim seed (what claims.md's tallies are judged on).
std::string claim_seeds_csv(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  std::string s = "table,gains,scheme,signal,network_seed,Ep,Ep_paper_eta\n";
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    if (!c.network) continue;
    for (std::size_t k = 0; k < out[i].seed_ep.size(); ++k)
      s += std::to_string(c.table) + "," + c.gains + "," + c.scheme + "," + c.signal + "," +
           std::to_string(c.config.network.seed + k) + "," + fmt(out[i].seed_ep[k]) + "," +
           (k < out[i].seed_ep_paper.size() ? fmt(out[i].seed_ep_paper[k]) : "") + "\n";
  }
  return s;
}

std::string claims_md(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  std::ostringstream s;
  const std::string paper_eta =
      plan.paper_eta_scale == 1.0
          ? std::string("the paper's own η")
          : short_number(plan.paper_eta_scale, 3) + " × the paper's η (`paper_eta_scale`)";
  s << "# The paper's claims, judged\n\n"
    << "Each claim is judged on the tuned-η tables (E_p, "
    << to_string(plan.configs.front().config.reading)
    << " reading) by the stated test, and again on our runs at " << paper_eta
    << ". A missing or diverged value fails the test.\n\n";
  if (plan.claim_seeds > 1) {
    const std::size_t n = std::size_t(plan.claim_seeds);
    s << "## Over " << n << " network seeds\n\n"
      << "Every network row run at its network.seed and the " << n - 1
      << " next ones (η retuned at each seed; the rows without a network do not depend on it; "
         "every E_p in claim_seeds.csv); the sections below judge each row's own seed alone.\n\n"
      << "| claim | tuned η | at " << paper_eta << " |\n|---|---|---|\n";
    int k = 0;
    for (const Claim& c : paper_claims()) {
      int pass = 0, pass_p = 0;
      for (std::size_t seed = 0; seed < n; ++seed) {
        pass += c.judge(Lookup{plan, out, false, seed}.function()).first ? 1 : 0;
        pass_p += c.judge(Lookup{plan, out, true, seed}.function()).first ? 1 : 0;
      }
      s << "| " << ++k << ". " << c.statement << " | PASS " << pass << "/" << n << " | PASS "
        << pass_p << "/" << n << " |\n";
    }
    s << "\n";
  }
  const Lookup tuned{plan, out, false}, paper{plan, out, true};
  int k = 0;
  for (const Claim& c : paper_claims()) {
    const auto [ok, figures] = c.judge(tuned.function());
    const auto [ok_p, figures_p] = c.judge(paper.function());
    s << "## " << ++k << ". " << (ok ? "PASS" : "FAIL") << " — " << c.statement << "\n\n"
      << "- Test: " << c.test << "\n- Tuned η: " << figures
      << "\n- At the paper's η: " << (ok_p ? "PASS" : "FAIL") << " ("
      << (ok_p == ok ? "agrees" : "disagrees") << "): " << figures_p << "\n\n";
  }
  return s.str();
}

// A parameter's text as a typed JSON value: true/false, a number, an array of numbers, or a string.
nlohmann::ordered_json typed_value(const std::string& text) {
  if (text == "true" || text == "false") return text == "true";
  try {
    const std::vector<double> v = parse_number_list(text);
    if (v.size() == 1) {
      if (text.find_first_of(".eE") == std::string::npos && std::abs(v[0]) < 9.0e15)
        return static_cast<long long>(v[0]);
      return v[0];
    }
    return v;
  } catch (const std::invalid_argument&) {
    return text;
  }
}

std::string run_json(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out,
                     double wall_s) {
  const BuildInfo b = build_info();
  nlohmann::ordered_json j;
  j["experiment"] = plan.source;
  j["git_commit"] = b.git_commit;
  j["versions"] = {
      {"rct", b.version}, {"sundials", b.sundials}, {"nlopt", b.nlopt}, {"eigen", b.eigen}};
  j["wall_s"] = wall_s;
  j["paper_eta_scale"] = plan.paper_eta_scale;
  j["claim_seeds"] = plan.claim_seeds;
  if (plan.converged_cycles > 0)
    j["converged"] = {{"cycles", plan.converged_cycles}, {"reference", plan.converged_reference}};
  j["tuner"] = {{"log10_lo", plan.tuner.log10_lo},       {"log10_hi", plan.tuner.log10_hi},
                {"global", plan.tuner.global_algorithm}, {"global_evals", plan.tuner.global_evals},
                {"local", plan.tuner.local_algorithm},   {"local_evals", plan.tuner.local_evals},
                {"objective", plan.tuner.objective}};
  for (const auto& [key, b] : plan.tuner.bounds) j["tuner"]["bounds"][key] = {b.first, b.second};
  if (plan.tuner.guarded())
    j["tuner"]["guard"] = {{"cycles", plan.tuner.guard_cycles},
                           {"margin_decades", plan.tuner.guard_margin},
                           {"ev_factor", plan.tuner.guard_ev_factor}};
  nlohmann::ordered_json configs = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    RunConfig resolved = c.config;
    if (c.gain) set_gain(resolved, *c.gain, out[i].gain);
    nlohmann::ordered_json params;
    for (const ParameterSpec& p : parameter_specs())
      params[p.key] = typed_value(get_parameter(resolved, p.key));
    nlohmann::ordered_json entry = {
        {"table", c.table}, {"eta_tuned", c.tuned}, {"tune_evaluations", out[i].tune_evaluations}};
    if (plan.tuner.guarded()) entry["guard_simulations"] = out[i].tune_guard_simulations;
    entry["parameters"] = params;
    configs.push_back(entry);
  }
  j["configurations"] = configs;
  return j.dump(2) + "\n";
}

}  // namespace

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
