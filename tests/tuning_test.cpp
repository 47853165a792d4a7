// The eta tuner on synthetic objectives, and experiment-file validation.
#include "rct/experiment/tuning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rct/experiment/reproduce.hpp"
#include "rct/experiment/row_run.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/schemes/pid.hpp"
#include "rct/tune/gain_tuner.hpp"
#include "test_util.hpp"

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

TEST(EtaTuner, ReportsWhenEveryEtaDiverges) {
  const TuneResult r = tune_gain(
      [](double eta) {
        TuneEvaluation e;
        e.value = eta;
        e.diverged = true;
        e.objective = std::nan("");
        return e;
      },
      TunerParams{}, Log10Interval{-6, -1}, 8.0);
  EXPECT_FALSE(r.found);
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

// The guard in the loop: pid's integral gain at low gains. The linear error dynamics
// s^3 + K_D s^2 + K_P s + K_I are stable only for K_I < K_D K_P (Routh-Hurwitz; 250 here); the
// integral clamp bounds the growth (here, with RK4, 276 runs 100 cycles and 348 runs 30).
// Unguarded, the tuner picks a K_I above 250, whose E_v is worse than uncompensated's; guarded (30
// cycles, a margin of 0.1 decade, E_v no worse than uncompensated), the tuned K_I is below it, and
// it and 10^0.1 K_I are both stable over 30 cycles.
TEST(StabilityGuard, KeepsPidsIntegralGainStableOverThirtyCycles) {
  RunConfig cfg;
  cfg.scheme = "pid";
  cfg.gains = gain_set("low");
  cfg.integrator.method = IntegratorParams::Method::kRk4;  // fast and accurate enough here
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
    c.block<PidParams>().ki = JointVec::Constant(ki);
    c.cycles = 30;
    EXPECT_FALSE(run_closed_loop(c).diverged) << "ki = " << ki;
  }
  RunConfig u = cfg;
  u.scheme = "uncompensated";
  RunConfig b = cfg;
  b.block<PidParams>().ki = JointVec::Constant(r.best.value);
  EXPECT_LE(measure(b, run_closed_loop(b), "Ev"), measure(u, run_closed_loop(u), "Ev"));
}

// The batch row job against its parts called by hand: the tuned gain applied before the run, the
// paper's rerun at the paper's eta and alpha from the untuned configuration, every simulation
// counted, and the observer seeing only the main run.
TEST(RowRun, TunesRunsAndRerunsAtThePapersGainAsItsPartsDo) {
  RunConfig cfg;
  cfg.scheme = "B";
  cfg.gains = gain_set("high");
  cfg.integrator.method = IntegratorParams::Method::kRk4;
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

// Malformed experiment files, each with the message it must give (file, line, key).
struct BadPlan {
  const char* name;
  const char* text;
  const char* message;
};

class ExperimentValidation : public ::testing::TestWithParam<BadPlan> {};

TEST_P(ExperimentValidation, RejectsWithFileLineAndKey) {
  const test::ScratchDir dir("plan_test");
  const auto file = dir / (std::string(GetParam().name) + ".toml");
  std::ofstream(file) << GetParam().text;
  try {
    load_plan(file, {});
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, ExperimentValidation,
    ::testing::Values(
        BadPlan{"unknown_top", "bogus = 1\n", ".toml:1: unknown key 'bogus'"},
        BadPlan{"zero_eta_scale", "paper_eta_scale = 0\n",
                ".toml:1: paper_eta_scale: expected a positive number"},
        BadPlan{"text_eta_scale", "paper_eta_scale = \"half\"\n",
                ".toml:1: paper_eta_scale: expected a positive number"},
        BadPlan{"zero_claim_seeds", "\nclaim_seeds = 0\n",
                ".toml:2: claim_seeds: expected a whole number in 1..1000"},
        BadPlan{"fractional_claim_seeds", "claim_seeds = 2.5\n",
                ".toml:1: claim_seeds: expected a whole number in 1..1000"},
        BadPlan{"no_configs", "[base]\n", "expected [[config]] entries"},
        BadPlan{"converged_not_table", "converged = 5\n", ".toml:1: converged: expected a table"},
        BadPlan{"converged_zero", "[converged]\ncycles = 0\n",
                ".toml:2: converged.cycles: expected a whole number of cycles >= 1"},
        BadPlan{"converged_fraction", "[converged]\ncycles = 2.5\n",
                ".toml:2: converged.cycles: expected a whole number of cycles >= 1"},
        BadPlan{"converged_no_cycles", "[converged]\nreference = \"A\"\n",
                ".toml:1: converged: needs cycles and reference"},
        BadPlan{"converged_no_reference", "[converged]\ncycles = 5\n",
                ".toml:1: converged: needs cycles and reference"},
        BadPlan{"converged_bad_reference", "[converged]\ncycles = 5\nreference = \"Z\"\n",
                ".toml:3: converged.reference: expected a scheme name; valid:"},
        BadPlan{"converged_unknown_key", "[converged]\ncycles = 5\nlast = 3\n",
                ".toml:3: converged.last: unknown key (cycles, reference)"},
        BadPlan{"converged_reference_absent",
                "[converged]\ncycles = 5\nreference = \"C\"\n[[config]]\ntable = 1\n"
                "gains = \"high\"\nscheme = \"A\"\n",
                "converged.reference: no [[config]] has scheme 'C'"},
        BadPlan{"negative_guard_cycles", "[tuner]\nguard_cycles = -1\n",
                ".toml:2: tuner.guard_cycles: expected a count >= 0"},
        BadPlan{"huge_guard_cycles", "[tuner]\nguard_cycles = 1e10\n",
                ".toml:2: tuner.guard_cycles: expected a count >= 0"},
        BadPlan{"infinite_guard_margin", "[tuner]\nguard_margin = inf\n",
                ".toml:2: tuner.guard_margin: expected decades >= 0"},
        BadPlan{"text_guard_margin", "[tuner]\nguard_margin = \"wide\"\n",
                ".toml:2: tuner.guard_margin: expected a number"},
        BadPlan{"fractional_guard_cycles", "[tuner]\nguard_cycles = 2.5\n",
                ".toml:2: tuner.guard_cycles: expected a count >= 0"},
        BadPlan{"negative_guard_margin", "[tuner]\nguard_margin = -0.1\n",
                ".toml:2: tuner.guard_margin: expected decades >= 0"},
        BadPlan{"negative_guard_ev_factor", "[tuner]\nguard_ev_factor = -1\n",
                ".toml:2: tuner.guard_ev_factor: expected a number >= 0"},
        BadPlan{"text_guard_ev_factor", "[tuner]\nguard_ev_factor = \"one\"\n",
                ".toml:2: tuner.guard_ev_factor: expected a number"},
        BadPlan{"unknown_param",
                "[base]\n\"sim.bogus\" = 1\n[[config]]\ntable=1\ngains=\"high\"\nscheme=\"A\"\n",
                ".toml:2: unknown parameter 'sim.bogus'"},
        BadPlan{
            "wrong_type",
            "[base]\n\"sim.cycles\" = \"two\"\n[[config]]\ntable=1\ngains=\"high\"\nscheme=\"A\"\n",
            ".toml:2: sim.cycles: 'two' is not a whole number"},
        BadPlan{"bad_scheme", "[[config]]\ntable = 1\ngains = \"high\"\nscheme = \"D\"\n",
                ".toml:4: config.scheme: unknown scheme 'D'"},
        BadPlan{"bad_gains", "[[config]]\ntable = 1\ngains = \"medium\"\nscheme = \"A\"\n",
                "gain set 'medium' is not one of: high, low"},
        BadPlan{"bad_eta", "[[config]]\ntable = 1\ngains = \"high\"\nscheme = \"A\"\neta = -1\n",
                ".toml:5: config.eta: expected \"tuned\" or a number >= 0"},
        BadPlan{"unknown_row_key",
                "[[config]]\ntable = 1\ngains = \"high\"\nscheme = \"A\"\nspeed = 3\n",
                ".toml:5: config.speed: unknown key"},
        BadPlan{"bad_bounds",
                "[tuner]\nlog10_lo = -1\nlog10_hi = "
                "-3\n[[config]]\ntable=1\ngains=\"high\"\nscheme=\"A\"\n",
                "log10_lo must be below log10_hi"},
        BadPlan{"negative_gain",
                "[base]\n\"gains.kp\" = -3\n[[config]]\ntable=1\ngains=\"high\"\nscheme=\"A\"\nset "
                "= {\"gains.kp\" = -3}\n",
                "gains.kp: must be positive"},
        BadPlan{
            "bad_algorithm",
            "[tuner]\nlocal_algorithm = \"LN_NOPE\"\n[[config]]\ntable=1\ngains=\"high\"\nscheme="
            "\"A\"\n",
            ".toml:1: tuner local algorithm 'LN_NOPE'"},
        BadPlan{"bad_timeseries",
                "[[config]]\ntable = 1\ngains = \"high\"\nscheme = \"A\"\ntimeseries = 1\n",
                ".toml:5: config.timeseries: expected true or false"},
        BadPlan{"bounds_unknown_key",
                "[tuner.bounds]\n\"pid.nope\" = [0, 1]\n[[config]]\ntable=1\ngains=\"high\"\n"
                "scheme=\"pid\"\n",
                ".toml:2: tuner.bounds.pid.nope: not a parameter key"},
        BadPlan{"bounds_not_a_pair",
                "[tuner.bounds]\n\"pid.ki\" = 3\n[[config]]\ntable=1\ngains=\"high\"\n"
                "scheme=\"pid\"\n",
                ".toml:2: tuner.bounds.pid.ki: expected [log10 lower, log10 upper]"},
        BadPlan{"bounds_reversed",
                "[tuner.bounds]\n\"pid.ki\" = [3, 1]\n[[config]]\ntable=1\ngains=\"high\"\n"
                "scheme=\"pid\"\n",
                "tuner bounds of 'pid.ki'"},
        BadPlan{"bad_title", "title = 3\n[[config]]\ntable=1\ngains=\"high\"\nscheme=\"A\"\n",
                ".toml:1: title: expected a string"},
        BadPlan{"bad_titles_key",
                "[titles]\nfirst = \"x\"\n[[config]]\ntable=1\ngains=\"high\"\nscheme=\"A\"\n",
                ".toml:2: titles.first: expected a table number >= 1 as the key"},
        BadPlan{"syntax", "[[config]\n", ".toml:1: "}),
    [](const ::testing::TestParamInfo<BadPlan>& i) { return std::string(i.param.name); });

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
  EXPECT_EQ(cfg.block<PidParams>().ki, JointVec::Constant(t.best.value));
  EXPECT_EQ(gain_value(cfg, *ki), t.best.value);
  RunConfig none;
  EXPECT_THROW(tune_config(none, p), std::invalid_argument);  // uncompensated: nothing to tune
}

TEST(ExperimentPlan, PaperFileDeclaresTheThreeTablesWithThePapersValues) {
  const ExperimentPlan plan =
      load_plan(std::filesystem::path(RCT_SOURCE_DIR) / "experiments" / "paper.toml", {});
  ASSERT_EQ(plan.configs.size(), 16u);
  int with_paper = 0;
  for (const TableConfig& c : plan.configs) {
    with_paper += c.paper.has_value();
    EXPECT_EQ(c.config.alpha, 0.9);
    EXPECT_EQ(c.tuned, c.scheme != "uncompensated");
  }
  EXPECT_EQ(with_paper, 16);
  EXPECT_DOUBLE_EQ(plan.configs[0].paper->ep, 0.00043);   // Table 1, Scheme A
  EXPECT_DOUBLE_EQ(plan.configs[9].paper->ep, 252.2535);  // Table 2, uncompensated
}

}  // namespace
}  // namespace rct

namespace rct {
namespace {

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

// Golden output (the SUNDIALS examples' habit): a shortened reproduction against the CSV it
// produced when it was checked in. Text cells must match exactly; numbers to 1e-6 relative, which
// admits last-bit differences of another libm amplified by online learning, but not a change of
// model, controller, learning rule, tuner or measures.
TEST(Reproduce, ShortenedRunMatchesItsGoldenCsv) {
  const std::filesystem::path data(RCT_TEST_DATA_DIR);
  const ExperimentPlan plan = load_plan(data / "short_reproduce.toml", {});
  const test::ScratchDir out("golden_test");
  write_reproduction(out, plan, run_plan(plan, 2, nullptr), 0.0);
  // The uncompensated row asks for its time series: one cycle (4000 samples and the final one)
  // every kTimeseriesStride samples, and a header.
  const auto series = read_csv(out / "timeseries" / "table1_uncompensated.csv");
  ASSERT_EQ(series.size(), 1u + 4001 / kTimeseriesStride + 1);
  EXPECT_EQ(series[0][0], "t");
  EXPECT_EQ(std::stod(series[2][0]), kTimeseriesStride * 1e-3);
  EXPECT_FALSE(std::filesystem::exists(out / "timeseries" / "table1_B_v.csv"));
  // tuned_gains.csv: the one tuned row (B), its gain equal to table1.csv's, the edge above it.
  const auto gains = read_csv(out / "tuned_gains.csv");
  ASSERT_EQ(gains.size(), 2u);
  EXPECT_EQ(gains[0][0], "table");
  EXPECT_EQ(gains[1][2], "B");
  EXPECT_EQ(gains[1][4], "learning.eta");
  const double gain = std::stod(gains[1][5]), edge = std::stod(gains[1][6]);
  ASSERT_TRUE(std::isfinite(edge));  // the search's grid reaches the diverging side (3.2e-3)
  EXPECT_GT(edge, gain);
  EXPECT_EQ(gains[1][7], "diverged");  // no guard here: only divergence within the run
  EXPECT_NEAR(std::stod(gains[1][8]), std::log10(edge / gain), 1e-12);
  const auto got = read_csv(out / "table1.csv");
  const auto want = read_csv(data / "short_reproduce_golden.csv");
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t r = 0; r < want.size(); ++r) {
    ASSERT_EQ(got[r].size(), want[r].size()) << "row " << r;
    for (std::size_t c = 0; c < want[r].size(); ++c) {
      const std::string& w = want[r][c];
      char* end = nullptr;
      const double wv = std::strtod(w.c_str(), &end);
      if (r > 0 && !w.empty() && end == w.c_str() + w.size() && std::isfinite(wv)) {
        const double gv = std::stod(got[r][c]);
        EXPECT_NEAR(gv, wv, 1e-6 * std::abs(wv)) << want[0][c] << ", row " << r;
      } else {
        EXPECT_EQ(got[r][c], w) << want[0][c] << ", row " << r;
      }
    }
  }
}

TEST(Reproduce, JobCountDoesNotChangeResults) {
  const ExperimentPlan plan =
      load_plan(std::filesystem::path(RCT_TEST_DATA_DIR) / "short_reproduce.toml", {});
  const auto a = run_plan(plan, 1, nullptr), b = run_plan(plan, 2, nullptr);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].run.metrics.position.sum_squared(), b[i].run.metrics.position.sum_squared());
    EXPECT_TRUE(a[i].gain_used == b[i].gain_used ||
                (std::isnan(a[i].gain_used) && std::isnan(b[i].gain_used)));
  }
}

// A calibrated plan's tables say per row which measures were fitted, and the closeness section
// gives the median |log10(ours / paper)| of each row group (one row each here: its own ratio).
TEST(Reproduce, TablesMarkFittedRowsAndSayHowCloseTheyAre) {
  ExperimentPlan plan =
      load_plan(std::filesystem::path(RCT_TEST_DATA_DIR) / "short_reproduce.toml", {});
  plan.configs[1].fitted = {"Ep", "Ec"};
  const auto outcomes = run_plan(plan, 2, nullptr);
  const test::ScratchDir out("fitted_marks_test");
  write_reproduction(out, plan, outcomes, 0.0);
  const std::string md = read_text_file(out / "tables.md").value_or("");
  EXPECT_NE(md.find("| fitted: Ep, Ec |"), std::string::npos) << md;
  EXPECT_NE(md.find("| predicted |"), std::string::npos);
  const double unc_ep = measure(plan.configs[1].config, outcomes[1].run, "Ep");
  const double unc_ec = measure(plan.configs[1].config, outcomes[1].run, "Ec");
  const double unc_ev = measure(plan.configs[1].config, outcomes[1].run, "Ev");
  // Paper: E_p 0.9412, E_v 1.6467, E_c 0.2495 (Table 1, uncompensated); no network: the same at
  // tuned and at the paper's eta.
  const auto d = [](double ours, double paper) {
    const std::string t = short_number(std::abs(std::log10(ours / paper)), 2);
    return t + " | " + t + " | ";
  };
  std::string want =
      "| uncompensated | fitted | 1 | " + d(unc_ep, 0.9412) + d(unc_ev, 1.6467) + d(unc_ec, 0.2495);
  want.pop_back();
  EXPECT_NE(md.find(want), std::string::npos) << want << "\n" << md;
  EXPECT_NE(md.find("| A, B (Tables 1–2) | held out | 1 |"), std::string::npos);
  // The pooled line of the held-out network rows: B's three measures, none diverged.
  const struct {
    double ep, ev, ec;
  } b{measure(plan.configs[0].config, outcomes[0].run, "Ep"),
      measure(plan.configs[0].config, outcomes[0].run, "Ev"),
      measure(plan.configs[0].config, outcomes[0].run, "Ec")};
  std::vector<double> pooled = {std::abs(std::log10(b.ep / 0.00028)),
                                std::abs(std::log10(b.ev / 1.10915)),
                                std::abs(std::log10(b.ec / 0.000055))};
  std::sort(pooled.begin(), pooled.end());
  ASSERT_FALSE(outcomes[0].run.diverged);
  EXPECT_NE(md.find("| held out | 1 | " + short_number(pooled[1], 2) + " | 0 | 1 | "),
            std::string::npos)
      << md;

  // Without marks: one line per group, no cell column.
  plan.configs[1].fitted.clear();
  write_reproduction(out, plan, outcomes, 0.0);
  const std::string plain = read_text_file(out / "tables.md").value_or("");
  EXPECT_EQ(plain.find("predicted"), std::string::npos);
  EXPECT_NE(plain.find("| uncompensated | all | 1 |"), std::string::npos);
  std::filesystem::remove_all(out);
}

// Runs "at the paper's eta" use paper_eta_scale times it: B's paper eta is 2e-4 (Table 1).
TEST(Reproduce, PaperEtaScaleMultipliesThePaperEta) {
  ExperimentPlan plan =
      load_plan(std::filesystem::path(RCT_TEST_DATA_DIR) / "short_reproduce.toml", {});
  plan.paper_eta_scale = 0.25;
  const auto outcomes = run_plan(plan, 2, nullptr);
  ASSERT_TRUE(outcomes[0].paper_eta_run.has_value());
  RunConfig cfg = plan.configs[0].config;
  cfg.eta = 0.25 * 2e-4;
  cfg.alpha = 0.9;
  const RunResult direct = run_closed_loop(cfg);
  EXPECT_EQ(outcomes[0].paper_eta_run->metrics.position.sum_squared(),
            direct.metrics.position.sum_squared());
  cfg.eta = 2e-4;  // and not the paper's own
  EXPECT_NE(outcomes[0].paper_eta_run->metrics.position.sum_squared(),
            run_closed_loop(cfg).metrics.position.sum_squared());
  const test::ScratchDir out("eta_scale_test");
  write_reproduction(out, plan, outcomes, 0.0);
  const auto paper_eta = read_csv(out / "paper_eta.csv");
  ASSERT_GE(paper_eta.size(), 2u);
  EXPECT_EQ(paper_eta[1][6], format_double(0.25 * 2e-4));  // the eta run
  EXPECT_EQ(paper_eta[1][12], format_double(2e-4));        // the paper's
  EXPECT_NE(read_text_file(out / "claims.md").value_or("").find("0.25 × the paper's η"),
            std::string::npos);
  std::filesystem::remove_all(out);
}

// claim_seeds = 3: every network row also runs at network seeds +1 and +2 (tuned again), each the
// same as a plan whose rows start at that seed; a row without a network runs once. The claims are
// tallied over the seeds, whatever the job count.
TEST(Reproduce, ClaimSeedsRerunNetworkRowsAtTheNextSeeds) {
  const auto file = std::filesystem::path(RCT_TEST_DATA_DIR) / "short_reproduce.toml";
  ExperimentPlan plan = load_plan(file, {});
  plan.claim_seeds = 3;
  const auto a = run_plan(plan, 1, nullptr), b = run_plan(plan, 2, nullptr);
  ASSERT_EQ(a[0].seed_ep.size(), 3u);
  ASSERT_EQ(a[0].seed_ep_paper.size(), 3u);
  EXPECT_EQ(a[1].seed_ep.size(), 1u);
  // Seed 0 is the plain reproduction's outcome, time series and tuned eta included.
  const auto one = run_plan(load_plan(file, {}), 2, nullptr);
  EXPECT_EQ(a[0].run.metrics.position.sum_squared(), one[0].run.metrics.position.sum_squared());
  EXPECT_EQ(a[0].gain_used, one[0].gain_used);
  EXPECT_EQ(a[1].timeseries_csv, one[1].timeseries_csv);
  EXPECT_FALSE(a[1].timeseries_csv.empty());
  EXPECT_EQ(a[0].seed_ep[0], measure(plan.configs[0].config, one[0].run, "Ep"));
  const ExperimentPlan third = load_plan(file, {{"network.seed", "3", "test"}});
  const auto c = run_plan(third, 2, nullptr);
  EXPECT_EQ(a[0].seed_ep[2], measure(third.configs[0].config, c[0].run, "Ep"));
  EXPECT_EQ(a[0].seed_ep_paper[2], measure(third.configs[0].config, *c[0].paper_eta_run, "Ep"));
  EXPECT_NE(a[0].seed_ep[1], a[0].seed_ep[2]);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(a[0].seed_ep[k], b[0].seed_ep[k]);
    EXPECT_EQ(a[0].seed_ep_paper[k], b[0].seed_ep_paper[k]);
  }
  const test::ScratchDir out("claim_seeds_test");
  write_reproduction(out, plan, a, 0.0);
  const std::string md = read_text_file(out / "claims.md").value_or("");
  EXPECT_NE(md.find("## Over 3 network seeds"), std::string::npos) << md;
  const auto csv = read_csv(out / "claim_seeds.csv");
  ASSERT_EQ(csv.size(), 4u);  // header and B/v at seeds 1, 2, 3
  EXPECT_EQ(csv[3][4], "3");
  EXPECT_EQ(csv[3][5], format_double(a[0].seed_ep[2]));
  std::filesystem::remove_all(out);
}

// The tallies count the seeds at which a claim holds, at tuned and at the paper's eta: claim 2
// (max/min of A and B ≤ 3 at both gains) on E_p values set by hand over the paper's rows.
TEST(Reproduce, ClaimTalliesCountTheSeedsAtWhichAClaimHolds) {
  ExperimentPlan plan =
      load_plan(std::filesystem::path(RCT_SOURCE_DIR) / "experiments" / "paper.toml", {});
  plan.claim_seeds = 3;
  std::vector<ConfigOutcome> out(plan.configs.size());
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    ConfigOutcome& o = out[i];
    if (!c.network) {
      o.seed_ep = {1.0};
      continue;
    }
    o.gain_used = 1e-3;
    o.seed_ep = {1e-3, 1e-3, 1e-3};
    o.seed_ep_paper = {1e-3, 1e-3, 1e-3};
    o.paper_eta_run = RunResult{};
    if (c.scheme == "A" && c.gains == "low") {
      o.seed_ep = {2e-3, 4e-3, 2e-3};        // ratio 2, 4, 2: holds at seeds 1 and 3
      o.seed_ep_paper = {4e-3, 2e-3, 4e-3};  // holds at seed 2 only
    }
  }
  const test::ScratchDir dir("claim_tally_test");
  write_reproduction(dir, plan, out, 0.0);
  const std::string md = read_text_file(dir / "claims.md").value_or("");
  EXPECT_NE(md.find("| 2. Schemes A and B are excellent and comparable (B the best choice for its "
                    "size). | PASS 2/3 | PASS 1/3 |"),
            std::string::npos)
      << md;
  // Claim 6 needs v < vPD < vP: equal values fail it at every seed.
  EXPECT_NE(md.find("at both gains. | PASS 0/3 | PASS 0/3 |"), std::string::npos) << md;
  // The first seed's detailed verdict agrees with its tally entry.
  EXPECT_NE(md.find("## 2. PASS — Schemes A and B"), std::string::npos) << md;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rct
