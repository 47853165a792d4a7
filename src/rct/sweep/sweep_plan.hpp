// Sweep files: base parameters plus axes whose Cartesian product is the run set (see
// experiments/sweep-smoke.toml). Every run is identified by a hash of its resolved parameters.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "rct/config/run_config.hpp"
#include "rct/experiment/config_file.hpp"
#include "rct/experiment/run_id.hpp"
#include "rct/tune/gain_tuner.hpp"

namespace rct {

/// One run of a sweep.
struct SweepRun {
  std::string id;  ///< 16 hex digits: FNV-1a of the resolved parameters (and the tuner if tuned)
  RunConfig config;
  bool tuned = false;  ///< eta tuned (learning.eta = "tuned"); config.eta is then irrelevant
};

struct SweepPlan {
  std::string source;
  std::string hash;  ///< of the sorted run ids: equal for two files that describe the same runs
  TunerParams tuner;
  std::vector<SweepRun> runs;  ///< sorted by id, distinct
};

/// Reads, expands and validates a sweep file; `overrides` (--set) apply after [base] and before
/// the axes. With `quick`, the file's [quick] table applies too: its base keys after [base], its
/// tuner keys over [tuner], its axes in place of the axes of the same name, its [[quick.zip]]
/// groups in place of every [[zip]] group (a short variant of the same study, for CI). Nothing
/// runs until this returns. Throws ConfigError with file, line and key.
SweepPlan load_sweep(const std::filesystem::path& file, const std::vector<Assignment>& overrides,
                     bool quick = false);

/// The same from text (for tests); `name` stands for the file in messages.
SweepPlan parse_sweep(const std::string& text, const std::string& name,
                      const std::vector<Assignment>& overrides, bool quick = false);

/// The sweep file's tables and keys as declared (`rct formats sweep`).
std::vector<TomlFormatDoc> sweep_file_docs();

/// Shard (1..n) that runs `id`: the id's hash modulo n, so every id lands in exactly one shard
/// whatever the grid's order.
int shard_of(const std::string& id, int n);

}  // namespace rct
