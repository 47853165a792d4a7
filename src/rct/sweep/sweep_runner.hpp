// Runs one shard of a sweep into a sweep directory, resuming what is already there.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <vector>

#include "rct/sweep/sweep_plan.hpp"

namespace rct {

struct ShardSpec {
  int k = 1, n = 1;  ///< shard k of n, 1 <= k <= n
};

struct SweepProgress {
  long done, total;  ///< runs of this shard finished (now or before) / in the shard
  long diverged;     ///< finished runs that diverged (rows with status=diverged)
  long ran;          ///< finished by this process
  double elapsed_s;
};

struct SweepSummary {
  long total = 0, skipped = 0, ran = 0, diverged = 0;
  bool interrupted = false;
};

/// The runs of `shard` in plan order: the ones whose id shard_of assigns to shard.k. Throws
/// std::invalid_argument unless 1 <= k <= n.
std::vector<const SweepRun*> runs_of_shard(const SweepPlan& plan, ShardSpec shard);

/// Runs the runs of `shard` not yet in `dir`, `jobs` at a time, appending one row per finished
/// run to DIR/shard-K-of-N.csv (and DIR/traces/<id>.csv for tuned runs). When *stop becomes true
/// no new run starts; the runs in flight finish and are written.
SweepSummary run_sweep(const SweepPlan& plan, const std::filesystem::path& dir, ShardSpec shard,
                       int jobs, const std::atomic<bool>* stop,
                       const std::function<void(const SweepProgress&)>& progress);

}  // namespace rct
