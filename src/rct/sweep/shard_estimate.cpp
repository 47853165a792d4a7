#include "rct/sweep/shard_estimate.hpp"

#include <algorithm>
#include <chrono>
#include <functional>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/experiment/tuning.hpp"
#include "rct/sweep/sweep_runner.hpp"

namespace rct {

std::string cost_kind(const RunConfig& cfg) {
  std::string s;
  for (const char* key : {"scheme", "integrator.method", "integrator.substeps", "integrator.rtol",
                          "network.hidden", "sim.sample_time_s"})
    s += std::string(s.empty() ? "" : " ") + key + "=" + get_parameter(cfg, key);
  return s;
}

double measured_seconds_per_sample(const RunConfig& cfg) {
  RunConfig one = cfg;
  one.cycles = 1;
  one.measure_cycle = 1;
  const auto start = std::chrono::steady_clock::now();
  const RunResult r = run_closed_loop(one);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r.samples > 0 ? s / double(r.samples) : 0.0;
}

SweepEstimate estimate_sweep(const SweepPlan& plan, int n, int jobs,
                             const std::function<double(const RunConfig&)>& seconds_per_sample) {
  SweepEstimate e;
  for (const SweepRun& r : plan.runs) {
    const std::string kind = cost_kind(r.config);
    if (!e.seconds_per_sample.count(kind))
      e.seconds_per_sample[kind] = seconds_per_sample(r.config);
  }
  for (int k = 1; k <= n; ++k) {
    ShardEstimate s;
    s.k = k;
    std::vector<double> cost;
    for (const SweepRun* r : runs_of_shard(plan, {k, n}))
      cost.push_back(expected_cost(r->config, r->tuned, plan.tuner) *
                     e.seconds_per_sample.at(cost_kind(r->config)));
    s.runs = long(cost.size());
    // Longest first onto the least loaded of `jobs` workers: run_sweep's order on its pool.
    std::sort(cost.begin(), cost.end(), std::greater<>());
    std::vector<double> load(std::size_t(std::max(1, jobs)), 0.0);
    for (const double c : cost) {
      *std::min_element(load.begin(), load.end()) += c;
      s.core_s += c;
    }
    s.wall_s = *std::max_element(load.begin(), load.end());
    e.shards.push_back(s);
  }
  return e;
}

}  // namespace rct
