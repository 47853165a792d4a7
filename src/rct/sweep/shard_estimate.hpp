// How long each shard of a sweep will take (`rct sweep --dry-run`), so that shards can be sized
// to a cluster's time limit: every run's expected simulated samples (expected_cost: the tuner's
// evaluations and guard runs included) times the cost of a sample, measured on one cycle of one
// run of each kind in the plan.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "rct/sweep/sweep_plan.hpp"

namespace rct {

/// What sets the cost of a sample: the scheme, the integrator and its settings, the network's
/// size, the sample time. Runs of one kind share a measured cost.
std::string cost_kind(const RunConfig& cfg);

/// Wall seconds per simulated sample of cfg, from one cycle of it run here.
double measured_seconds_per_sample(const RunConfig& cfg);

struct ShardEstimate {
  int k = 0;
  long runs = 0;
  double core_s = 0;  ///< the runs' seconds one after another
  double wall_s = 0;  ///< with `jobs` at a time, longest first (as run_sweep orders them)
};

struct SweepEstimate {
  std::map<std::string, double> seconds_per_sample;  ///< by cost_kind
  std::vector<ShardEstimate> shards;                 ///< 1..n
};

/// Each of the n shards' expected time at `jobs` runs at a time; `seconds_per_sample` is asked
/// once per kind of run (measured_seconds_per_sample, or a fixed cost in tests).
SweepEstimate estimate_sweep(const SweepPlan& plan, int n, int jobs,
                             const std::function<double(const RunConfig&)>& seconds_per_sample);

}  // namespace rct
