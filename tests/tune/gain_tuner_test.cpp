// The gain tuner (tune/gain_tuner.hpp) on synthetic objectives: the known minimum beside a
// diverging side, its algorithms by name, the edge-aware grid, bad settings refused, and the
// stability guard on a gain that diverges only after the tuning run's cycles.
#include "rct/tune/gain_tuner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rct/experiment/tuning.hpp"

namespace rct {
namespace {

// A rippled valley in log10(eta) with its global minimum at 1e-3 and a diverging side above
// 10^-2.3 (the shape measured on the real loop: the optimum sits just below the divergence edge).
TuneEvaluation synthetic(double eta) {
  const double x = std::log10(eta);
  TuneEvaluation e;
  e.value = eta;
  if (x > -2.3) {
    e.diverged = true;
    e.diverged_at_s = 8.0 * std::exp(-(x + 2.3) * 4);  // diverges sooner the larger eta
    e.objective = std::nan("");
    return e;
  }
  e.objective = std::pow(10.0, 0.5 * (x + 3) * (x + 3) + 0.15 * std::sin(9 * x)) * 1e-6;
  return e;
}

TEST(EtaTuner, FindsTheKnownMinimumBesideADivergingSide) {
  int calls = 0;
  const TuneResult r = tune_gain(
      [&calls](double eta) {
        ++calls;
        return synthetic(eta);
      },
      TunerParams{}, Log10Interval{-6, -1}, 8.0);
  ASSERT_TRUE(r.found);
  // The true minimum of the rippled function on a fine grid.
  double best_x = 0, best = 1e300;
  for (int i = 0; i <= 500000; ++i) {
    const double x = -6 + 5.0 * i / 500000;
    const TuneEvaluation e = synthetic(std::pow(10.0, x));
    if (!e.diverged && e.objective < best) best = e.objective, best_x = x;
  }
  EXPECT_NEAR(std::log10(r.best.value), best_x, 0.02);
  EXPECT_LT(r.best.objective, best * 1.05);
  EXPECT_EQ(r.evaluations, calls);  // cached: no point is simulated twice
  EXPECT_LE(calls, TunerParams{}.global_evals + TunerParams{}.local_evals);
  bool saw_divergence = false;
  for (const TuneEvaluation& e : r.trace) {
    EXPECT_TRUE(std::isfinite(e.score));  // NLopt never sees NaN or inf
    saw_divergence = saw_divergence || e.diverged;
  }
  EXPECT_TRUE(saw_divergence);
}

TEST(EtaTuner, OtherAlgorithmsAreSelectableByName) {
  TunerParams p;
  p.global_algorithm = "GN_DIRECT";
  p.local_algorithm = "LN_COBYLA";
  p.global_evals = 24;
  const TuneResult r = tune_gain(synthetic, p, Log10Interval{-6, -1}, 8.0);
  ASSERT_TRUE(r.found);
  // The basin of the minimum (x = -3, ripple aside), not the diverging side.
  EXPECT_NEAR(std::log10(r.best.value), -3.0, 0.3);
  EXPECT_LE(r.evaluations, 24 + 10);
}

// The edge-aware search: the grid walks up from the smallest gain and stops two diverging points
// past its best; golden section then closes on the minimum inside one spacing either side.
TEST(EtaTuner, GridThenGoldenSectionClosesOnASmoothMinimumAndStopsAtTheEdge) {
  const auto smooth =
      [](double eta) {  // a valley with its minimum at 10^-3.4, diverging above -2.3
        TuneEvaluation e = synthetic(eta);
        const double x = std::log10(eta);
        if (!e.diverged) e.objective = std::pow(10.0, (x + 3.4) * (x + 3.4)) * 1e-6;
        return e;
      };
  TunerParams p;
  p.global_algorithm = "GRID";
  p.local_algorithm = "GOLDEN";
  p.global_evals = 11;  // every half decade: -6, -5.5, ..., -1
  p.local_evals = 12;
  const TuneResult r = tune_gain(smooth, p, Log10Interval{-6, -1}, 8.0);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(std::log10(r.best.value), -3.4, 0.01);
  // Grid points -6 ... -2.5 finite, -2 and -1.5 diverging: the grid stops there (10 of 11).
  int diverged = 0;
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_NEAR(std::log10(r.trace[i].value), -6 + 0.5 * double(i), 1e-12) << i;
    diverged += r.trace[i].diverged;
  }
  EXPECT_EQ(diverged, 2);
  EXPECT_EQ(r.evaluations, 10 + 12);
  EXPECT_NEAR(std::log10(r.edge_value), -2.0, 1e-12);  // the smallest diverging gain seen
  // Golden section stayed inside the bracket [-4, -3] around the grid's best (-3.5).
  for (std::size_t i = 10; i < r.trace.size(); ++i) {
    EXPECT_GE(std::log10(r.trace[i].value), -4.0 - 1e-12);
    EXPECT_LE(std::log10(r.trace[i].value), -3.0 + 1e-12);
  }
}

// The linear axis: a gain known within a decade (an integral gain between 100 and 400) whose
// minimum, at 310, has on the log axis no more candidates near it than anywhere else. The grid's
// points are evenly spaced in the gain itself, golden section closes within its bracket, and the
// default NLopt passes find the minimum too.
TEST(EtaTuner, OnTheLinearAxisCandidatesAreEvenlySpacedInTheGain) {
  const auto bowl = [](double ki) {
    TuneEvaluation e;
    e.value = ki;
    e.objective = 1e-3 * (1.0 + (ki - 310.0) * (ki - 310.0) / 1e4);
    return e;
  };
  const Log10Interval in{2.0, std::log10(400.0)};
  TunerParams p;
  p.scale = "linear";
  p.global_algorithm = "GRID";
  p.local_algorithm = "GOLDEN";
  p.global_evals = 7;  // 100, 150, ..., 400
  p.local_evals = 20;
  const TuneResult r = tune_gain(bowl, p, in, 8.0);
  ASSERT_TRUE(r.found);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(r.trace[i].value, 100.0 + 50.0 * i, 1e-9) << i;
  EXPECT_NEAR(r.best.value, 310.0, 0.05);
  for (std::size_t i = 7; i < r.trace.size(); ++i) {  // inside [250, 350], one spacing either side
    EXPECT_GE(r.trace[i].value, 250.0 - 1e-9);
    EXPECT_LE(r.trace[i].value, 350.0 + 1e-9);
  }
  EXPECT_FALSE(r.on_bound);
  p = {};
  p.scale = "linear";
  const TuneResult nlopt = tune_gain(bowl, p, in, 8.0);
  ASSERT_TRUE(nlopt.found);
  EXPECT_NEAR(nlopt.best.value, 310.0, 1.0);
  for (const TuneEvaluation& e : nlopt.trace) {
    EXPECT_GE(e.value, 100.0 - 1e-9);
    EXPECT_LE(e.value, 400.0 + 1e-9);
  }
  // The same search on the log axis spaces its grid in decades: 100, 126, 159, ...
  p.scale = "log";
  p.global_algorithm = "GRID";
  p.local_algorithm = "GOLDEN";
  p.global_evals = 7;
  p.local_evals = 0;
  const TuneResult logged = tune_gain(bowl, p, in, 8.0);
  EXPECT_NEAR(logged.trace[1].value, std::pow(10.0, 2.0 + std::log10(4.0) / 6), 1e-9);
  // A best at a bound is flagged on the linear axis too (the same fraction of the interval).
  const auto rising = [](double ki) {
    TuneEvaluation e;
    e.value = ki;
    e.objective = ki;
    return e;
  };
  p = {};
  p.scale = "linear";
  EXPECT_TRUE(tune_gain(rising, p, in, 8.0).on_bound);
  p.scale = "cubic";
  EXPECT_THROW(
      {
        try {
          validate(p);
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "tuner scale 'cubic': expected log or linear");
          throw;
        }
      },
      std::invalid_argument);
}

TEST(EtaTuner, RejectsUnknownOrGradientAlgorithmsAndEmptyBudgets) {
  const auto message = [](TunerParams p) {
    try {
      validate(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  TunerParams p;
  p.global_algorithm = "GN_NOPE";
  EXPECT_NE(message(p).find("global algorithm 'GN_NOPE'"), std::string::npos) << message(p);
  p = {};
  p.local_algorithm = "LD_MMA";  // needs gradients, which a simulation does not give
  EXPECT_NE(message(p).find("local algorithm 'LD_MMA'"), std::string::npos) << message(p);
  p = {};
  p.global_algorithm = "LN_BOBYQA";  // a local algorithm in the global slot
  EXPECT_NE(message(p).find("GN_"), std::string::npos) << message(p);
  p = {};
  p.global_evals = p.local_evals = 0;
  EXPECT_NE(message(p).find("at least 1"), std::string::npos) << message(p);
  EXPECT_EQ(message(TunerParams{}), "accepted");
  p = {};
  p.global_algorithm = "GRID";
  p.local_algorithm = "GOLDEN";
  EXPECT_EQ(message(p), "accepted");
  p.global_algorithm = "GOLDEN";  // the local pass in the global slot
  EXPECT_NE(message(p).find("global algorithm 'GOLDEN': expected an NLopt GN_* name"),
            std::string::npos)
      << message(p);
  p = {};
  p.local_algorithm = "GOLDEN";
  p.global_evals = 0;  // nothing to bracket
  EXPECT_NE(message(p).find("GOLDEN: needs a global pass"), std::string::npos) << message(p);
}

// Nothing found is a result the caller can see and trust: not found, every evaluation in the trace
// (each inside the interval, each diverged), the budget spent searching rather than stopping at
// the first divergence, and no edge claimed below a best that does not exist.
TEST(EtaTuner, ReportsWhenEveryEtaDiverges) {
  int calls = 0;
  const TunerParams p;
  const TuneResult r = tune_gain(
      [&calls](double eta) {
        ++calls;
        TuneEvaluation e;
        e.value = eta;
        e.diverged = true;
        e.objective = std::nan("");
        return e;
      },
      p, Log10Interval{-6, -1}, 8.0);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.evaluations, calls);
  EXPECT_EQ(std::size_t(r.evaluations), r.trace.size());
  EXPECT_GE(r.evaluations, 5) << "the search gave up at once";
  EXPECT_LE(r.evaluations, p.global_evals + p.local_evals);
  for (const TuneEvaluation& e : r.trace) {
    EXPECT_TRUE(e.diverged);
    EXPECT_GE(std::log10(e.value), -6.0 - 1e-12);
    EXPECT_LE(std::log10(e.value), -1.0 + 1e-12);
  }
  EXPECT_FALSE(r.on_bound);
  EXPECT_EQ(r.rejected, 0);
}

// The stability guard on a synthetic case: the two-cycle objective is best at eta = 1e-3, but
// every eta above 1e-4 diverges after cycle 2 (only the guard's long run sees it). Unguarded, the
// tuner picks the knife edge; guarded, the best stable eta below it, with the edge reported.
TuneEvaluation smooth_valley(double eta) {
  const double x = std::log10(eta);
  TuneEvaluation e;
  e.value = eta;
  e.objective = std::pow(10.0, (x + 3) * (x + 3)) * 1e-6;
  e.ev = 1.0;
  return e;
}

TEST(StabilityGuard, RejectsAGainThatDivergesOnlyAfterCycleTwo) {
  const TuneResult plain = tune_gain(smooth_valley, TunerParams{}, Log10Interval{-6, -1}, 8.0);
  ASSERT_TRUE(plain.found);
  EXPECT_NEAR(std::log10(plain.best.value), -3.0, 0.05);
  EXPECT_TRUE(std::isnan(plain.edge_value));  // nothing diverges within two cycles

  TunerParams p;
  p.guard_cycles = 30;
  int asked = 0;
  const GainGuard guard = [&asked](TuneEvaluation& e) {
    ++asked;
    e.guard = e.value > 1e-4 ? "unstable" : "ok";
    if (e.guard == "unstable") {
      e.guard_diverged_at_s = 40.0;
      e.guard_unstable_value = e.value;
    }
  };
  const TuneResult r = tune_gain(smooth_valley, p, Log10Interval{-6, -1}, 8.0, guard);
  ASSERT_TRUE(r.found);
  EXPECT_LE(r.best.value, 1e-4);
  EXPECT_GT(std::log10(r.best.value), -4.3);  // the best stable value, near the edge
  EXPECT_EQ(r.best.guard, "ok");
  EXPECT_GE(r.rejected, 1);
  ASSERT_TRUE(std::isfinite(r.edge_value));
  EXPECT_GT(r.edge_value, 1e-4);
  EXPECT_EQ(r.edge_reason, "unstable");
  EXPECT_EQ(plain.edge_reason, "");
  EXPECT_TRUE(std::isnan(r.ev_limit_value));

  // The same cut made by the E_v bound instead: an E_v limit, and no stability edge.
  const GainGuard ev_guard = [](TuneEvaluation& e) { e.guard = e.value > 1e-4 ? "Ev" : "ok"; };
  TunerParams q;
  q.guard_ev_factor = 1.0;
  const TuneResult v = tune_gain(smooth_valley, q, Log10Interval{-6, -1}, 8.0, ev_guard);
  ASSERT_TRUE(v.found);
  EXPECT_LE(v.best.value, 1e-4);
  EXPECT_TRUE(std::isnan(v.edge_value));
  ASSERT_TRUE(std::isfinite(v.ev_limit_value));
  EXPECT_GT(v.ev_limit_value, 1e-4);
  EXPECT_FALSE(r.on_bound);
  int rejected = 0;
  for (const TuneEvaluation& e : r.trace) {
    rejected += e.rejected();
    if (e.rejected()) {
      EXPECT_GT(e.score, 20.0);  // scored as diverged
    }
    EXPECT_TRUE(std::isfinite(e.score));
  }
  EXPECT_EQ(rejected, r.rejected);
  EXPECT_LT(asked, r.evaluations);  // asked only of candidates better than the best so far
  EXPECT_NE(trace_csv(r).find(",guard,guard_diverged_at_s\n"), std::string::npos);
  EXPECT_NE(trace_csv(r).find(",unstable,40\n"), std::string::npos);
  EXPECT_EQ(trace_csv(plain).find("guard"), std::string::npos);  // unguarded layout unchanged
}

// A best on the search's bound is flagged.
TEST(StabilityGuard, FlagsABestOnABound) {
  const TuneResult r = tune_gain(
      [](double eta) {
        TuneEvaluation e;
        e.value = eta;
        e.objective = 1.0 / eta;  // better the larger: the optimum is the upper bound
        return e;
      },
      TunerParams{}, Log10Interval{-6, -1}, 8.0);
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.on_bound);
}

}  // namespace
}  // namespace rct
