// The row job every batch runs (experiment/row_run.hpp) against its parts called by hand.
#include "rct/experiment/row_run.hpp"

#include <gtest/gtest.h>

#include "rct/config/assembly.hpp"
#include "rct/experiment/tuning.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

// The batch row job against its parts called by hand: the tuned gain applied before the run, the
// paper's rerun at the paper's eta and alpha from the untuned configuration, every simulation
// counted, and the observer seeing only the main run.
TEST(RowRun, TunesRunsAndRerunsAtThePapersGainAsItsPartsDo) {
  RunConfig cfg;
  cfg.scheme = "B";
  cfg.gains = gain_set("high");
  cfg.integrator.method = "rk4";
  cfg.integrator.substeps = 2;
  cfg.cycles = 2;
  TunerParams p;
  p.global_evals = 5;
  p.local_evals = 3;
  p.guard_cycles = 3;  // the guard's runs count among the simulations too
  struct Count : SampleObserver {
    long samples = 0;
    void on_sample(const SampleRecord&) override { ++samples; }
  } seen;
  const RowRun row = run_row({cfg, true, PaperGain{3e-4, 0.5}}, p, &seen);
  const TuneResult t = tune_config(cfg, p);
  RunConfig tuned = cfg;
  apply_tuned(tuned, t, p);
  ASSERT_TRUE(row.tune.has_value());
  EXPECT_EQ(row.tune->best.value, t.best.value);
  EXPECT_EQ(row.config.eta, tuned.eta);
  EXPECT_EQ(row.run.metrics.position.sum(), run_closed_loop(tuned).metrics.position.sum());
  RunConfig paper = cfg;
  paper.eta = 3e-4;
  paper.alpha = 0.5;
  ASSERT_TRUE(row.paper_run.has_value());
  EXPECT_EQ(row.paper_config->eta, 3e-4);
  EXPECT_EQ(row.paper_config->alpha, 0.5);
  EXPECT_EQ(row.paper_run->metrics.position.sum(), run_closed_loop(paper).metrics.position.sum());
  EXPECT_GT(t.guard_simulations, 0);
  EXPECT_EQ(row.simulations, t.evaluations + t.guard_simulations + 2);
  EXPECT_EQ(seen.samples, row.run.samples + 1);  // k = 0 .. N: one run's samples, no more
  // Untuned and without the paper's rerun: the configuration as given, once.
  const RowRun plain = run_row({cfg, false, std::nullopt}, p);
  EXPECT_FALSE(plain.tune || plain.paper_run);
  EXPECT_EQ(plain.simulations, 1);
  EXPECT_EQ(plain.run.metrics.position.sum(), run_closed_loop(cfg).metrics.position.sum());
}

}  // namespace
}  // namespace rct
