// The sequence every batch runs for one row: its learning gain tuned (or taken as configured), the
// run, and a second run at the paper's own learning gain. rct reproduce, rct sweep and
// rct calibrate each call it; only what they write differs.
#pragma once

#include <optional>

#include "rct/config/assembly.hpp"
#include "rct/experiment/tuning.hpp"

namespace rct {

/// A network row's learning gain as the paper states it.
struct PaperGain {
  double eta = 0.0;             ///< the paper's eta, already scaled (scaled_paper_eta)
  std::optional<double> alpha;  ///< the paper's momentum, where its table gives one
};

/// cfg with the paper's learning gain (and momentum, where given).
RunConfig at_paper_gain(RunConfig cfg, const PaperGain& g);

/// One row of a batch.
struct RowJob {
  RunConfig config;                ///< the configuration, at its seed
  bool tuned = false;              ///< tune the scheme's learning gain first
  std::optional<PaperGain> paper;  ///< also run at_paper_gain(config, *paper)
};

struct RowRun {
  RunConfig config;                ///< as run: the tuned gain applied
  std::optional<TuneResult> tune;  ///< when the job was tuned
  RunResult run;                   ///< at `config`
  std::optional<RunConfig> paper_config;
  std::optional<RunResult> paper_run;  ///< at paper_config, when the job asked for it
  /// Closed-loop runs it took: the tuner's evaluations and its guard's runs, then its own.
  long simulations = 0;
};

/// Runs the job; `observer` sees the samples of the main run (not the tuner's or the paper's).
RowRun run_row(const RowJob& job, const TunerParams& tuner, SampleObserver* observer = nullptr);

}  // namespace rct
