// `rct reproduce`'s tables: tableN.csv, paper_eta.csv, tuned_gains.*, and tables.md with its
// closeness to the paper.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "rct/experiment/reproduce.hpp"
#include "rct/experiment/reproduce_writers.hpp"
#include "rct/experiment/run_output.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/io/number_text.hpp"
#include "rct/metrics/quantile.hpp"
#include "rct/paper/paper_tables.hpp"

namespace rct::reproduce_detail {

namespace {

// The gain's number, or its key's word where it has one (pid.ki = auto).
std::string gain_text(const TableConfig& c, double gain, bool shortest) {
  if (std::isfinite(gain) || !c.learning_gain) return shortest ? fmt(gain) : short_number(gain);
  return get_parameter(c.config, c.learning_gain->key);
}

}  // namespace

// The learning gain a row ran at: eta as a number, another scheme's gain with its symbol.
std::string gain_cell(const TableConfig& c, const ConfigOutcome& o) {
  if (!c.learning_gain) return "—";
  if (c.learning_gain->key == "learning.eta") return gain_text(c, o.gain_used, false);
  return c.learning_gain->symbol + " = " + gain_text(c, o.gain_used, false);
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
    double eta = out[i].gain_used, alpha = c.config.alpha;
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
    s += csv_line({std::to_string(c.table),
                   c.gains,
                   get_parameter(c.config, "gains.kd"),
                   get_parameter(c.config, "gains.kp"),
                   c.scheme,
                   network ? c.signal : "",
                   network ? fmt(eta) : "",
                   network ? fmt(alpha) : "",
                   fmt(m.ep),
                   fmt(m.ev),
                   fmt(m.ec),
                   m.diverged ? "diverged" : "ok",
                   p.eta ? fmt(*p.eta) : "",
                   fmt(p.ep),
                   fmt(p.ev),
                   fmt(p.ec),
                   fmt(ratio(m.ep, p.ep)),
                   fmt(ratio(m.ev, p.ev)),
                   fmt(ratio(m.ec, p.ec)),
                   c.learning_gain ? c.learning_gain->key : "",
                   c.learning_gain ? gain_text(c, paper_eta ? eta : out[i].gain_used, true) : ""});
  }
  return s;
}

namespace {

// A distance as closeness_md writes it: "diverged" when infinitely far.
std::string distance_text(double v) {
  return std::isinf(v) ? std::string("diverged") : short_number(v, 2);
}

// |log10(ours / paper)| of row i's E_p, E_v and E_c, at tuned [0] and at the paper's eta [1] (its
// tuned run where it has none); a diverged or non-positive measure is infinitely far.
std::array<std::array<double, 3>, 2> row_distances(const ExperimentPlan& plan,
                                                   const std::vector<ConfigOutcome>& out,
                                                   std::size_t i) {
  const auto far = [](const Measures& m, double ours, double paper) {
    return m.diverged || !(ours > 0) ? INFINITY : std::abs(std::log10(ours / paper));
  };
  const TableConfig& c = plan.configs[i];
  const Measures t = measures_of(c.config, out[i].run);
  const Measures p = out[i].paper_eta_run ? measures_of(c.config, *out[i].paper_eta_run) : t;
  std::array<std::array<double, 3>, 2> d{};
  for (int k = 0; k < 2; ++k) {
    const Measures& m = k == 0 ? t : p;
    d[k] = {far(m, m.ep, c.paper->ep), far(m, m.ev, c.paper->ev), far(m, m.ec, c.paper->ec)};
  }
  return d;
}

// The row groups' table: the median distance per group, measure and eta (fitted and held-out
// rows apart in a calibrated reading).
void group_rows_md(std::ostringstream& s, const ExperimentPlan& plan,
                   const std::vector<ConfigOutcome>& out, bool calibrated) {
  for (const PaperRowGroup& g : paper_row_groups()) {
    for (const bool fitted_part : {true, false}) {
      if (!calibrated && fitted_part) continue;
      std::array<std::array<std::vector<double>, 3>, 2> d;
      std::size_t rows = 0;
      for (std::size_t i = 0; i < plan.configs.size(); ++i) {
        const TableConfig& c = plan.configs[i];
        if (!g.has(c.table, c.scheme) || !c.paper) continue;
        if (calibrated && c.fitted.empty() == fitted_part) continue;
        const auto di = row_distances(plan, out, i);
        for (int k = 0; k < 2; ++k)
          for (int m = 0; m < 3; ++m) d[std::size_t(k)][std::size_t(m)].push_back(di[k][m]);
        ++rows;
      }
      if (rows == 0) continue;
      s << "| " << g.name << " | " << (calibrated ? (fitted_part ? "fitted" : "held out") : "all")
        << " | " << rows << " |";
      for (int m = 0; m < 3; ++m)
        for (int k = 0; k < 2; ++k)
          s << " " << distance_text(quantile(d[std::size_t(k)][std::size_t(m)], 0.5)) << " |";
      s << "\n";
    }
  }
}

// One figure per part: every measure of every distinct network row (Table 3 repeats B/v of
// Tables 1-2: counted once), and how many of those rows diverged. The paper-eta figures leave
// out a row without a paper eta.
void pooled_rows_md(std::ostringstream& s, const ExperimentPlan& plan,
                    const std::vector<ConfigOutcome>& out, bool calibrated) {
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
      const auto di = row_distances(plan, out, i);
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
      << " | " << distance_text(quantile(pooled[0], 0.5)) << " | " << diverged[0] << " | "
      << rows[1] << " | " << (rows[1] ? distance_text(quantile(pooled[1], 0.5)) : std::string("—"))
      << " | " << diverged[1] << " |\n";
  }
}

}  // namespace

// Median |log10(ours / paper)| per row group and measure, at tuned and at the paper's eta; then
// one median over every network cell (all three measures) of the fitted and of the predicted rows,
// with the count of diverged rows: a diverged or missing cell counts as infinitely far.
std::string closeness_md(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out,
                         bool calibrated) {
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
  group_rows_md(s, plan, out, calibrated);
  s << "\nEvery distinct network row, all three measures pooled:\n\n"
    << "| network rows | rows | median tuned η | diverged rows tuned η | rows at paper η | "
       "median paper η | diverged rows paper η |\n|---|---|---|---|---|---|---|\n";
  pooled_rows_md(s, plan, out, calibrated);
  return s.str();
}

bool has_paper_values(const ExperimentPlan& plan) {
  return std::any_of(plan.configs.begin(), plan.configs.end(),
                     [](const TableConfig& c) { return c.paper.has_value(); });
}

// Decades from a tuned gain up to the smallest gain seen to diverge (or be rejected) above it.
double decades_to_edge(const ConfigOutcome& o) {
  return std::log10(o.tune->edge_value / o.gain_used);
}

// Every tuned row's gain against its stability edge: the tuner's trace, read from above.
std::string tuned_gains_csv(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  std::string s =
      "table,gains,scheme,signal,gain_key,gain,edge,edge_reason,decades_to_edge,ev_limit,on_bound,"
      "guard,rejected,evaluations,guard_simulations\n";
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    const ConfigOutcome& o = out[i];
    if (!c.tuned || !o.tune) continue;
    const TuneResult& t = *o.tune;
    s += csv_line({std::to_string(c.table), c.gains, c.scheme, c.network ? c.signal : "",
                   c.learning_gain->key, fmt(o.gain_used), fmt(t.edge_value), t.edge_reason,
                   fmt(decades_to_edge(o)), fmt(t.ev_limit_value), t.on_bound ? "true" : "false",
                   t.found ? t.best.guard : "", std::to_string(t.rejected),
                   std::to_string(t.evaluations), std::to_string(t.guard_simulations)});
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
    if (!c.tuned || !o.tune) continue;
    const TuneResult& r = *o.tune;
    const bool edge = std::isfinite(r.edge_value);
    s << "| " << c.table << " | " << c.gains << " | " << c.scheme << " | "
      << (c.network ? c.signal : "—") << " | " << gain_cell(c, o) << " | "
      << (edge ? short_number(r.edge_value) : "—") << " | "
      << (edge ? (r.edge_reason == "diverged" ? "in the run" : "later") : "—") << " | "
      << (edge ? short_number(decades_to_edge(o), 2) : "—") << " |";
    if (t.guard_ev_factor > 0)
      s << " " << (std::isfinite(r.ev_limit_value) ? short_number(r.ev_limit_value) : "—") << " |";
    s << " " << (r.on_bound ? "**yes**" : "no") << " |";
    if (t.guarded()) s << " " << r.rejected << " | " << r.guard_simulations << " |";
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
  std::map<int, std::string> titles = paper_table_titles();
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

}  // namespace rct::reproduce_detail
