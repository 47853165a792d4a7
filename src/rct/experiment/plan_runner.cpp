// `rct reproduce`'s plan run: each distinct configuration once, at each of its claim seeds, tuned
// and rerun at the paper's eta, on the job pool.
#include <atomic>
#include <chrono>
#include <map>
#include <mutex>

#include "rct/batch/job_pool.hpp"
#include "rct/config/run_identity.hpp"
#include "rct/experiment/reproduce.hpp"
#include "rct/experiment/row_run.hpp"
#include "rct/experiment/run_output.hpp"

namespace rct {

std::string config_identity(const TableConfig& c) {
  return (c.tuned ? "tuned\n" : "fixed\n") +
         run_identity(c.config, c.tuned ? c.learning_gain->key : "");
}

namespace {

// One configuration at seed offset `seed` (0: the row's own seeds, with its time series).
ConfigOutcome run_one(const TableConfig& tc, bool timeseries, const ExperimentPlan& plan, int seed,
                      std::atomic<long>& evals) {
  RowJob job{at_seed(tc.config, seed), tc.tuned, std::nullopt};
  if (tc.network && tc.paper && tc.paper->eta)
    job.paper = PaperGain{scaled_paper_eta(plan, *tc.paper->eta), tc.paper->alpha};
  std::optional<TimeseriesCsv> series;
  if (timeseries)
    series.emplace(job.config.joints(), timeseries_network_outputs(job.config), kTimeseriesStride);
  RowRun row = run_row(job, plan.tuner, series ? &*series : nullptr);
  evals += row.simulations;
  ConfigOutcome o;
  o.tune = std::move(row.tune);
  if (tc.learning_gain) o.gain_used = gain_value(row.config, *tc.learning_gain);
  if (series) o.timeseries_csv = series->text();
  o.run = std::move(row.run);
  o.seed_ep = {measure(row.config, o.run, "Ep")};
  o.seed_cycle_ep.resize(1);
  o.seed_cycle_ev.resize(1);
  cycle_measures(row.config, o.run, o.seed_cycle_ep[0], o.seed_cycle_ev[0]);
  if (row.paper_run) {
    o.seed_ep_paper = {measure(*row.paper_config, *row.paper_run, "Ep")};
    o.paper_eta_run = std::move(row.paper_run);
  }
  return o;
}

}  // namespace

std::vector<ConfigOutcome> run_plan(const ExperimentPlan& plan, int jobs,
                                    const std::function<void(const Progress&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::size_t> unique_index(plan.configs.size());
  std::vector<std::size_t> unique;  // plan index of each distinct configuration
  std::vector<char> want_series;    // any configuration of the group asks for its time series
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const auto [it, inserted] = seen.emplace(config_identity(plan.configs[i]), unique.size());
    if (inserted) {
      unique.push_back(i);
      want_series.push_back(0);
    }
    unique_index[i] = it->second;
    want_series[it->second] |= char(plan.configs[i].timeseries);
  }
  // Work: every distinct configuration at each of its claim seeds (a row whose run draws from no
  // seed has one), the longest (tuned) first: the wall time is bound by the last.
  std::vector<std::pair<std::size_t, int>> work;  // (distinct configuration, seed offset)
  std::vector<double> cost;
  for (std::size_t k = 0; k < unique.size(); ++k) {
    const TableConfig& c = plan.configs[unique[k]];
    const double each =
        expected_cost(c.config, c.tuned, plan.tuner) + (c.network && c.paper ? 1.0 : 0.0);
    for (int seed = 0; seed < (c.seeded ? plan.claim_seeds : 1); ++seed) {
      work.emplace_back(k, seed);
      cost.push_back(each);
    }
  }
  std::vector<ConfigOutcome> ran(work.size());
  std::atomic<long> evals{0};
  int done = 0;
  std::mutex report;
  run_jobs(longest_first(cost), jobs, [&](std::size_t w) {  // results stay in work order: slot w
    const auto [k, seed] = work[w];
    ran[w] = run_one(plan.configs[unique[k]], seed == 0 && want_series[k] != 0, plan, seed, evals);
    const std::lock_guard lock(report);
    ++done;
    if (progress)
      progress({done, int(work.size()), evals.load(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  });
  // Seed 0 is the configuration's outcome; the other seeds add their E_p to it.
  std::vector<ConfigOutcome> results(unique.size());
  for (std::size_t w = 0; w < work.size(); ++w) {
    const auto [k, seed] = work[w];
    if (seed == 0) {
      results[k] = std::move(ran[w]);
    } else {
      results[k].seed_ep.push_back(ran[w].seed_ep.front());
      results[k].seed_cycle_ep.push_back(ran[w].seed_cycle_ep.front());
      results[k].seed_cycle_ev.push_back(ran[w].seed_cycle_ev.front());
      if (!ran[w].seed_ep_paper.empty())
        results[k].seed_ep_paper.push_back(ran[w].seed_ep_paper.front());
    }
  }
  std::vector<ConfigOutcome> out;
  for (std::size_t i = 0; i < plan.configs.size(); ++i) out.push_back(results[unique_index[i]]);
  return out;
}

}  // namespace rct
