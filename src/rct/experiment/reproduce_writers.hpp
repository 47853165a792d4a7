// The writers of `rct reproduce`'s output files, one file of src per kind (reproduce_curves.cpp,
// reproduce_tables.cpp, reproduce_claims.cpp; run.json and the writing in reproduce.cpp), and the
// few helpers they share. Internal to the reproduction: its public face is reproduce.hpp.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "rct/experiment/reproduce.hpp"
#include "rct/experiment/run_output.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/metrics/measures.hpp"

namespace rct::reproduce_detail {

inline std::string fmt(double v) { return format_double(v); }

inline double ratio(double ours, double paper) { return paper != 0 ? ours / paper : std::nan(""); }

inline Measures measures_of(const RunConfig& cfg, const RunResult& r) {
  return {measure(cfg, r, "Ep"), measure(cfg, r, "Ev"), measure(cfg, r, "Ec"), r.diverged};
}

using Outcomes = std::vector<ConfigOutcome>;

// reproduce_curves.cpp
std::string cycles_csv(const ExperimentPlan& plan, const Outcomes& out);
std::string seed_cycles_csv(const ExperimentPlan& plan, const Outcomes& out);
std::string converged_csv(const ExperimentPlan& plan, const Outcomes& out);
std::string converged_md(const ExperimentPlan& plan, const Outcomes& out);

// reproduce_tables.cpp
/// The learning gain a row ran at: eta as a number, another scheme's gain with its symbol.
std::string gain_cell(const TableConfig& c, const ConfigOutcome& o);
/// Table `table`'s rows (0: every table's), at the tuned gain or (paper_eta) at the paper's eta.
std::string table_csv(const ExperimentPlan& plan, const Outcomes& out, int table, bool paper_eta);
bool has_paper_values(const ExperimentPlan& plan);
std::string tuned_gains_csv(const ExperimentPlan& plan, const Outcomes& out);
std::string tables_md(const ExperimentPlan& plan, const Outcomes& out);

// reproduce_claims.cpp
std::string claim_seeds_csv(const ExperimentPlan& plan, const Outcomes& out);
std::string claims_md(const ExperimentPlan& plan, const Outcomes& out);

// reproduce.cpp
std::string run_json(const ExperimentPlan& plan, const Outcomes& out, double wall_s);

}  // namespace rct::reproduce_detail
