// `rct reproduce`'s learning curves and converged levels: cycles.csv, seed_cycles.csv,
// converged.csv and the converged section of tables.md.
#include <sstream>

#include "rct/experiment/reproduce.hpp"
#include "rct/experiment/reproduce_writers.hpp"
#include "rct/io/number_text.hpp"
#include "rct/metrics/converged_level.hpp"

namespace rct::reproduce_detail {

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

}  // namespace rct::reproduce_detail
