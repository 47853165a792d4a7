// Tuning a configuration (experiment/tuning.hpp): each scheme's own gain in its own interval, and
// the stability guard in the loop on pid's integral gain.
#include "rct/experiment/tuning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "rct/schemes/pid.hpp"
#include "rct/tune/gain_tuner.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

// The guard in the loop: pid's integral gain at low gains. The linear error dynamics
// s^3 + K_D s^2 + K_P s + K_I are stable only for K_I < K_D K_P (Routh-Hurwitz; 250 here); the
// integral clamp bounds the growth (here, with RK4, 276 runs 100 cycles and 348 runs 30).
// Unguarded, the tuner picks a K_I above 250, whose E_v is worse than uncompensated's; guarded (30
// cycles, a margin of 0.1 decade, E_v no worse than uncompensated), the tuned K_I is below it, and
// it and 10^0.1 K_I are both stable over 30 cycles.
TEST(TuneConfig, TheGuardKeepsPidsIntegralGainStableOverThirtyCycles) {
  RunConfig cfg;
  cfg.scheme = "pid";
  cfg.gains = gain_set("low");
  cfg.integrator.method = "rk4";  // fast and accurate enough here
  cfg.integrator.substeps = 2;
  TunerParams p;
  p.global_evals = 9;
  p.local_evals = 5;
  const TuneResult plain = tune_config(cfg, p);
  ASSERT_TRUE(plain.found);
  EXPECT_GT(plain.best.value, 250.0);  // the knife edge the guard exists for
  p.guard_cycles = 30;
  p.guard_margin = 0.1;
  p.guard_ev_factor = 1.0;
  const TuneResult r = tune_config(cfg, p);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.best.guard, "ok");
  EXPECT_LT(r.best.value, plain.best.value);
  EXPECT_GT(r.guard_simulations, 0);
  // Here the E_v bound is what binds (above the tuned K_I, E_v exceeds uncompensated's): the real
  // guard's verdicts are in the trace and its limit is reported.
  bool saw_ev = false;
  for (const TuneEvaluation& e : r.trace) saw_ev = saw_ev || e.guard == "Ev";
  EXPECT_TRUE(saw_ev);
  ASSERT_TRUE(std::isfinite(r.ev_limit_value));
  EXPECT_GT(r.ev_limit_value, r.best.value);
  for (const double ki : {r.best.value, r.best.value * std::pow(10.0, 0.1)}) {
    RunConfig c = cfg;
    c.block<PidParams>().ki = JointVec::Constant(kJoints, ki);
    c.cycles = 30;
    EXPECT_FALSE(run_closed_loop(c).diverged) << "ki = " << ki;
  }
  RunConfig u = cfg;
  u.scheme = "uncompensated";
  RunConfig b = cfg;
  b.block<PidParams>().ki = JointVec::Constant(kJoints, r.best.value);
  EXPECT_LE(measure(b, run_closed_loop(b), "Ev"), measure(u, run_closed_loop(u), "Ev"));
}

// "Tune eta" generalised: each scheme's gain, its interval, [tuner.bounds] over it, and a tuned
// value written back to the key (every joint of a three-vector key).
TEST(LearningGain, EachSchemeTunesItsOwnGainInItsOwnInterval) {
  TunerParams p;
  const auto eta = scheme_learning_gain("B"), ki = scheme_learning_gain("pid");
  ASSERT_TRUE(eta && ki);
  EXPECT_EQ(eta->key, "learning.eta");
  EXPECT_EQ(ki->key, "pid.ki");
  EXPECT_FALSE(scheme_learning_gain("uncompensated"));
  EXPECT_EQ(search_interval(p, *eta).lo, p.log10_lo);
  EXPECT_EQ(search_interval(p, *ki).hi, 4.5);
  p.bounds["pid.ki"] = {1.0, 2.0};
  EXPECT_EQ(search_interval(p, *ki).lo, 1.0);
  EXPECT_EQ(search_interval(p, *ki).hi, 2.0);
  EXPECT_EQ(search_interval(p, *eta).hi, p.log10_hi);  // bounds of another key leave eta's

  RunConfig cfg;
  cfg.scheme = "pid";
  cfg.cycles = cfg.measure_cycle = 1;
  p.global_evals = 5;
  p.local_evals = 3;
  const TuneResult t = tune_config(cfg, p);
  ASSERT_TRUE(t.found);
  for (const TuneEvaluation& e : t.trace) {
    EXPECT_GE(std::log10(e.value), 1.0 - 1e-12);
    EXPECT_LE(std::log10(e.value), 2.0 + 1e-12);
  }
  apply_tuned(cfg, t, p);
  // One number, kept as one: pid.ki fills the arm's joints when the scheme is made.
  EXPECT_EQ(cfg.block<PidParams>().ki, JointVec::Constant(1, t.best.value));
  EXPECT_EQ(gain_value(cfg, *ki), t.best.value);
  RunConfig none;
  EXPECT_THROW(tune_config(none, p), std::invalid_argument);  // uncompensated: nothing to tune
}

}  // namespace
}  // namespace rct
