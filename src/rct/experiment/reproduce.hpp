// `rct reproduce`: the paper's Tables 1–3 from an experiment file, with eta tuned per
// configuration, beside the paper's values, and the paper's claims judged on them.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rct/experiment/config_file.hpp"
#include "rct/experiment/tuning.hpp"
#include "rct/paper/paper_values.hpp"

namespace rct {

/// One row of a table.
struct TableConfig {
  int table = 0;
  std::string gains, scheme, signal;
  bool network = false;  ///< the scheme has a network (else signal and eta do not apply)
  /// The run depends on a seed: the scheme's start is random (Scheme::random_start) or the
  /// measurements are noisy. Reruns at the claim seeds offset network.seed, lewis.seed and
  /// sensing.seed.
  bool seeded = false;
  std::optional<LearningGain> learning_gain;  ///< the scheme's (none: nothing learns)
  bool tuned = false;  ///< the learning gain tuned (eta = "tuned"); else eta = fixed_eta, if any
  double fixed_eta = 0.0;
  bool timeseries = false;  ///< write timeseries/<timeseries_name()>.csv for the figures
  RunConfig config;         ///< fully resolved (base + overrides + the row's own keys)
  std::optional<PaperValues> paper;
  std::vector<Assignment> own;      ///< the row's own `set` keys, as written
  std::vector<std::string> fitted;  ///< measures of this row a calibration fitted (Ep, Ev, Ec)

  /// "table1_A_v", "table2_uncompensated": the time-series file of this row, without ".csv".
  std::string timeseries_name() const;
};

struct ExperimentPlan {
  std::vector<TableConfig> configs;
  TunerParams tuner;
  std::string source;                  ///< the experiment file
  std::filesystem::path paper_values;  ///< the paper's values it names (empty: none)
  std::vector<Assignment> base;        ///< its [base] keys, as written
  std::string title;                   ///< tables.md's heading (`title`; default the paper's)
  std::map<int, std::string> titles;   ///< a heading per table ([titles]; default the paper's)
  /// Runs "at the paper's eta" use this multiple of it (`paper_eta_scale`): the paper does not
  /// state its eta's units, so a calibration may fit one common factor. 1: the paper's own.
  double paper_eta_scale = 1.0;
  /// Every row with a random start (TableConfig::seeded) is also run at this many seeds
  /// (`claim_seeds`: the rows' own seeds and the next ones), its gain retuned at each (and a
  /// network row at the paper's (scaled) eta): the claims and the converged levels are judged
  /// over them. 1: one seed.
  int claim_seeds = 1;
  /// The converged-level comparison (`[converged]`, converged.csv): each row's E_p and E_v as the
  /// median over its last `converged_cycles` cycles (0: no comparison), the spread over those
  /// cycles and the seeds, and a verdict against the row of scheme `converged_reference` in the
  /// same table. Rows that run fewer than 2 converged_cycles cycles are left out.
  int converged_cycles = 0;
  std::string converged_reference;
};

/// The experiment file's key of ExperimentPlan::paper_eta_scale; a calibration may free it.
inline constexpr const char* kPaperEtaScaleKey = "paper_eta_scale";

/// The eta a row runs at "at the paper's eta": the paper's times the plan's paper_eta_scale.
inline double scaled_paper_eta(const ExperimentPlan& plan, double paper_eta) {
  return plan.paper_eta_scale * paper_eta;
}

/// The plan as an experiment file that load_plan reads back to the same configurations, with
/// `extra` keys appended to [base] (a calibration's fitted values; no row may set them itself) and
/// paper_values written relative to the file's directory `dir`. `header` is a comment block.
std::string experiment_toml(const ExperimentPlan& plan, const std::vector<Assignment>& extra,
                            const std::filesystem::path& dir, const std::string& header);

/// Equal for two configurations that give the same run (run_identity; a tuned row's gain does not
/// count): such rows run once.
std::string config_identity(const TableConfig& c);

/// Reads and validates an experiment file (see experiments/paper.toml); `overrides` (--set)
/// apply to every configuration after [base]. `base_additions` join [base] itself (replacing a key
/// it sets, else in key order), as if the file had them: a calibration's [fixed] values, which
/// best.toml then writes there. Throws ConfigError with file, line and key.
ExperimentPlan load_plan(const std::filesystem::path& file,
                         const std::vector<Assignment>& overrides,
                         const std::vector<Assignment>& base_additions = {});

/// The experiment file's tables and keys as declared (`rct formats experiment`).
std::vector<TomlFormatDoc> experiment_file_docs();

/// The outcome of one configuration.
struct ConfigOutcome {
  double gain_used = std::nan("");  ///< the learning gain's value (tuned or fixed); NaN: none
  RunResult run;                    ///< at eta
  /// The tuner's result for a tuned row (its budget, and the tuned gain against its stability
  /// edge: tuned_gains.csv), none for a row at a fixed gain.
  std::optional<TuneResult> tune;
  std::optional<RunResult> paper_eta_run;  ///< at the paper's own eta (scaled) and alpha
  std::string timeseries_csv;              ///< the run at eta, every kTimeseriesStride samples
  /// E_p at each of the plan's claim seeds (index 0: the row's own seed, as `run`), at eta and at
  /// the paper's eta (NaN: diverged). A row without a network: one entry of seed_ep; a row
  /// without a paper eta: no seed_ep_paper.
  std::vector<double> seed_ep, seed_ep_paper;
  /// E_p and E_v of every cycle at each claim seed (index 0: `run`); NaN after a divergence.
  std::vector<std::vector<double>> seed_cycle_ep, seed_cycle_ev;
};

/// Samples between two rows of a reproduction's time series (10 ms at T = 1 ms: enough for the
/// figures, a tenth of the size).
inline constexpr int kTimeseriesStride = 10;

struct Progress {
  int done, total;
  long evaluations;
  double elapsed_s;
};

/// Runs every configuration, `jobs` at a time (configurations that are identical run once).
/// Results are in plan order whatever `jobs` is.
std::vector<ConfigOutcome> run_plan(const ExperimentPlan& plan, int jobs,
                                    const std::function<void(const Progress&)>& progress);

/// Writes table<N>.csv, paper_eta.csv, tables.md, claims.md, run.json and timeseries/*.csv into
/// `out` (plots/reproduce_figures.py draws the figures from them).
void write_reproduction(const std::filesystem::path& out, const ExperimentPlan& plan,
                        const std::vector<ConfigOutcome>& outcomes, double wall_s);

}  // namespace rct
