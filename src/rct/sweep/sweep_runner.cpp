#include "rct/sweep/sweep_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "rct/batch/job_pool.hpp"
#include "rct/experiment/row_run.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/sweep/sweep_store.hpp"

namespace rct {

std::vector<const SweepRun*> runs_of_shard(const SweepPlan& plan, ShardSpec shard) {
  if (shard.n < 1 || shard.k < 1 || shard.k > shard.n)
    throw std::invalid_argument("shard " + std::to_string(shard.k) + "/" + std::to_string(shard.n) +
                                ": expected K/N with 1 <= K <= N");
  std::vector<const SweepRun*> mine;
  for (const SweepRun& r : plan.runs)
    if (shard_of(r.id, shard.n) == shard.k) mine.push_back(&r);
  return mine;
}

SweepSummary run_sweep(const SweepPlan& plan, const std::filesystem::path& dir, ShardSpec shard,
                       int jobs, const std::atomic<bool>* stop,
                       const std::function<void(const SweepProgress&)>& progress) {
  const std::vector<const SweepRun*> mine = runs_of_shard(plan, shard);
  std::filesystem::create_directories(dir);
  check_resumable(dir, plan);
  write_manifest(dir, plan);
  const auto done_rows = read_shard_rows(dir);
  std::vector<const SweepRun*> todo;
  SweepSummary s;
  for (const SweepRun* r : mine) {
    ++s.total;
    if (const auto it = done_rows.find(r->id); it != done_rows.end()) {
      ++s.skipped;
      if (it->second.find(",diverged,") != std::string::npos) ++s.diverged;
    } else {
      todo.push_back(r);
    }
  }
  // The longest runs (tuned ones, long runs) first: a shard's wall time is bound by its last run.
  // Rows are written as they finish and merged by id, so the order changes no result.
  std::vector<double> cost;
  for (const SweepRun* r : todo) cost.push_back(expected_cost(r->config, r->tuned, plan.tuner));
  ShardWriter out(shard_path(dir, shard.k, shard.n));
  const auto start = std::chrono::steady_clock::now();
  std::mutex m;
  const auto report = [&] {  // under m
    if (progress)
      progress({s.skipped + s.ran, s.total, s.diverged, s.ran,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  };
  {
    const std::lock_guard lock(m);
    report();
  }
  run_jobs(
      longest_first(cost), jobs,
      [&](std::size_t i) {
        const SweepRun* run = todo[i];
        // A tuned row whose every value diverged is its (diverging) run at the lower bound.
        const RowRun row = run_row({run->config, run->tuned, std::nullopt}, plan.tuner);
        if (row.tune)
          write_file_atomically(dir / "traces" / (run->id + ".csv"), trace_csv(*row.tune));
        out.append(sweep_csv_row(*run, row.config, row.run, row.tune ? row.tune->evaluations : 0));
        const std::lock_guard lock(m);
        ++s.ran;
        if (row.run.diverged) ++s.diverged;
        report();
      },
      stop);
  s.interrupted = s.skipped + s.ran < s.total;
  return s;
}

}  // namespace rct
