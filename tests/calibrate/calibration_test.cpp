// rct calibrate: recovers known settings from synthetic targets the harness produced itself (all
// six plant parameters at random interior truths; a network stage over seeds), names an
// unidentifiable pair by its true profiles and the Jacobian, shows a flat profile for a parameter
// the targets cannot see, gives the same files whatever the job count, writes an experiment that
// reads back to the calibrated configurations, and rejects bad calibration files with file, line
// and key before anything runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "rct/calibrate/calibration_output.hpp"
#include "rct/experiment/tuning.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

namespace fs = std::filesystem;

// Two uncompensated rows, integrated by RK4 (fast, and the same for targets and fit).
const char* kExperiment = R"(paper_values = "values.csv"
[base]
"integrator.method" = "rk4"
"integrator.substeps" = 2
[[config]]
table = 1
gains = "high"
scheme = "uncompensated"
[[config]]
table = 2
gains = "low"
scheme = "uncompensated"
[[config]]
table = 1
gains = "high"
scheme = "B"
signal = "v"
eta = 2e-4
[[config]]
table = 3
gains = "high"
scheme = "uncompensated"
)";

struct Files {
  test::ScratchDir scratch;
  fs::path dir;
  explicit Files(const std::string& name) : scratch("cal_" + name), dir(scratch.path()) {}
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
};

// Values of the experiment's rows at the given settings, in the paper_tables.csv layout: targets
// that a correct calibration must reproduce exactly at those settings.
std::string synthetic_values(const fs::path& experiment, const std::vector<Assignment>& at) {
  const ExperimentPlan plan = load_plan(experiment, at);
  std::string s = "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m\n";
  for (const TableConfig& c : plan.configs) {
    const RunResult r = run_closed_loop(c.config);
    s += std::to_string(c.table) + "," + c.gains + ",,," + c.scheme + "," +
         (c.network ? c.signal : "") + "," + (c.network ? format_double(c.config.eta) : "") + ",," +
         format_double(measure(c.config, r, "Ep")) + "," +
         format_double(measure(c.config, r, "Ev")) + "," +
         format_double(measure(c.config, r, "Ec")) + "\n";
  }
  return s;
}

const char* kTargets = R"(
[[target]]
table = 1
gains = "high"
scheme = "uncompensated"
[[target]]
table = 2
gains = "low"
scheme = "uncompensated"
measures = ["Ep", "Ev"]
weight = 2
)";

// Writes the experiment, synthetic values at Coulomb scale 0.5 and T = 2 ms, and a calibration
// file with the given [free] and [search] text.
fs::path setup(const Files& f, const std::string& free_and_search) {
  const fs::path exp = f.write("experiment.toml", kExperiment);
  f.write("values.csv", "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m\n");
  const std::string truth = synthetic_values(
      exp, {{"model.coulomb_scale", "0.5", "test"}, {"sim.sample_time_s", "0.002", "test"}});
  f.write("values.csv", truth);
  return f.write("calibrate.toml",
                 std::string("experiment = \"experiment.toml\"\n") + kTargets + free_and_search);
}

TEST(Calibration, RecoversKnownSettingsFromSyntheticTargets) {
  const Files f("recover");
  const fs::path file = setup(f, R"(
[free]
"sim.sample_time_s" = { values = [1e-3, 2e-3, 4e-3, 5e-3] }
"model.coulomb_scale" = { lo = 0.1, hi = 3.0, scale = "log" }
[search]
global_evals = 20
local_evals = 20
profile_points = 5
)");
  const CalibrationSpec spec = load_calibration(file, false);
  ASSERT_EQ(spec.free.size(), 2u);
  ASSERT_EQ(spec.targets.size(), 2u);
  ASSERT_EQ(spec.held_out.size(), 1u);    // row B: not a target, has values
  ASSERT_EQ(spec.duplicates.size(), 1u);  // Table 3's row is Table 1's
  const CalibrationResult r = calibrate(spec, 2, nullptr);
  std::map<std::string, std::string> fitted;
  for (std::size_t i = 0; i < spec.free.size(); ++i) fitted[spec.free[i].key] = r.best.values[i];
  EXPECT_EQ(fitted["sim.sample_time_s"], "0.002");
  EXPECT_NEAR(std::stod(fitted["model.coulomb_scale"]), 0.5, 0.5 * 0.02);
  EXPECT_LT(r.best.objective, 0.01);
  EXPECT_GT(r.before.objective, 0.1);
  for (const double lr : r.best.log_ratios) EXPECT_LT(std::abs(lr), 0.02);
  // The held-out row moves to the truth with the fitted plant: it was produced at it.
  ASSERT_EQ(r.held_after.size(), 1u);
  EXPECT_FALSE(r.held_after[0].diverged);
  EXPECT_EQ(r.cell_names.size(), 5u);  // 3 + 2 measures
  // Both parameters change the objective: pinned down, neither on a bound.
  for (const Profile& p : r.profiles) {
    EXPECT_TRUE(p.identified) << spec.free[p.parameter].key;
    EXPECT_EQ(p.bound, "");
  }
}

TEST(Calibration, AParameterTheTargetsCannotSeeHasAFlatProfile) {
  const Files f("flat");
  // The uncompensated rows have no network: its output initialisation cannot matter to them.
  const fs::path file = setup(f, R"(
[free]
"model.coulomb_scale" = { lo = 0.1, hi = 3.0, scale = "log" }
"network.init_output" = { lo = 0.0, hi = 2.0 }
[search]
global_evals = 12
local_evals = 6
profile_points = 4
)");
  CalibrationSpec spec = load_calibration(file, false);
  const CalibrationResult r = calibrate(spec, 2, nullptr);
  ASSERT_EQ(r.profiles.size(), 2u);
  const Profile& coulomb = r.profiles[0];
  const Profile& init = r.profiles[1];
  ASSERT_EQ(spec.free[init.parameter].key, "network.init_output");
  EXPECT_EQ(init.rise, 0.0);  // the same runs, bit for bit
  EXPECT_FALSE(init.identified);
  EXPECT_EQ(init.band_lo, "0");  // flat: every value is within the band
  EXPECT_EQ(init.band_hi, "2");
  EXPECT_TRUE(coulomb.identified);
  EXPECT_GT(coulomb.rise, 0.1);
}

// The plant stage's six free parameters at once, at five random interior truths: the targets are
// a richer experiment than the paper's two uncompensated rows (three gain sets, three periods, a
// row whose nominal model has the friction), so the truth is identifiable and must be found:
// objective <= 1e-3, the sampling time exact and alone within the threshold, every parameter
// pinned down with its profile interval holding the truth, the Jacobian of full rank.
const char* kPlantExperiment = R"(paper_values = "values.csv"
[base]
"integrator.method" = "euler"
"integrator.substeps" = 1
"task.period_s" = 2.0
"sim.cycles" = 1
"sim.measure_cycle" = 1
[[config]]
table = 1
gains = "high"
scheme = "uncompensated"
[[config]]
table = 2
gains = "low"
scheme = "uncompensated"
[[config]]
table = 4
gains = "high"
scheme = "uncompensated"
set = { "gains.kp" = 100.0, "gains.kd" = 20.0 }
[[config]]
table = 5
gains = "high"
scheme = "uncompensated"
set = { "task.period_s" = 1.0 }
[[config]]
table = 6
gains = "high"
scheme = "uncompensated"
set = { "model_error.friction_modelled" = true }
[[config]]
table = 7
gains = "high"
scheme = "uncompensated"
set = { "task.period_s" = 8.0 }
)";

const char* kPlantFree = R"(
[free]
"sim.sample_time_s" = { values = [2e-3, 4e-3, 5e-3] }
"model.coulomb_scale" = { lo = 0.1, hi = 10.0, scale = "log" }
"model.viscous_scale" = { lo = 0.1, hi = 10.0, scale = "log" }
"model.friction_smoothing_rad_s" = { lo = 1e-3, hi = 0.1, scale = "log" }
"model_error.mass_scale" = { lo = 0.5, hi = 1.5 }
"model_error.inertia_scale" = { lo = 0.5, hi = 1.5 }
[search]
global_evals = 60
local_algorithm = "levenberg_marquardt"
local_evals = 300
local_starts = 2
profile_points = 5
profile_evals = 120
# The targets are exact, so the fit can be asked for a finer resolution than the 0.05 decades
# meant for the paper's values: 0.005 (1.2%). At 0.05 the nominal inertia scale and the friction
# smoothing are (rightly) reported unseen: across their whole ranges they move these cells by
# 0.01-0.03 decades.
identified_rise = 0.005
)";

TEST(Calibration, RecoversAllSixPlantParametersAtRandomInteriorTruths) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> interior(0.2, 0.8);
  for (int trial = 0; trial < 5; ++trial) {
    const Files f("six_" + std::to_string(trial));
    const fs::path exp = f.write("experiment.toml", kPlantExperiment);
    // Placeholder values, to read the free parameters' ranges; the truth's replace them.
    f.write("values.csv",
            "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m\n"
            "1,high,,,uncompensated,,,,1,1,1\n2,low,,,uncompensated,,,,1,1,1\n"
            "4,high,,,uncompensated,,,,1,1,1\n5,high,,,uncompensated,,,,1,1,1\n"
            "6,high,,,uncompensated,,,,1,1,1\n7,high,,,uncompensated,,,,1,1,1\n");
    std::string targets;
    for (const char* t : {"1/high", "2/low", "4/high", "5/high", "6/high", "7/high"}) {
      const std::string row(t);
      targets += "[[target]]\ntable = " + row.substr(0, 1) + "\ngains = \"" + row.substr(2) +
                 "\"\nscheme = \"uncompensated\"\n";
    }
    const fs::path file =
        f.write("calibrate.toml", "experiment = \"experiment.toml\"\n" + targets + kPlantFree);
    CalibrationSpec spec = load_calibration(file, false);
    ASSERT_EQ(spec.free.size(), 6u);
    // The truth: the sampling time drawn from its choices, the others inside their ranges.
    std::vector<Assignment> truth;
    std::map<std::string, double> value;
    for (const FreeParameter& p : spec.free) {
      std::string v;
      if (p.discrete) {
        v = p.values[std::size_t(rng() % p.values.size())];
      } else {
        const double x = p.to_axis(p.lo) + interior(rng) * (p.to_axis(p.hi) - p.to_axis(p.lo));
        v = format_double(p.from_axis(x));
      }
      value[p.key] = parse_finite(v);
      truth.push_back({p.key, v, "truth"});
    }
    f.write("values.csv", synthetic_values(exp, truth));
    spec = load_calibration(file, false);
    const CalibrationResult r = calibrate(spec, 2, nullptr);
    std::string said;
    for (const Assignment& a : truth) said += a.key + "=" + a.value + " ";
    EXPECT_LE(r.best.objective, 1e-3) << said;
    EXPECT_EQ(r.identifiability.rank, 5) << said;
    for (const Profile& p : r.profiles) {
      const FreeParameter& fp = spec.free[p.parameter];
      const double fitted = parse_finite(r.best.values[p.parameter]);
      EXPECT_TRUE(p.identified) << said << fp.key << " rise " << p.rise;
      if (fp.discrete) {
        EXPECT_EQ(fitted, value[fp.key]) << said;
        EXPECT_EQ(p.band_lo, p.band_hi) << said << "another sampling time is as good";
      } else {
        EXPECT_LE(parse_finite(p.band_lo), value[fp.key]) << said << fp.key;
        EXPECT_GE(parse_finite(p.band_hi), value[fp.key]) << said << fp.key;
        EXPECT_NEAR(fp.to_axis(fitted), fp.to_axis(value[fp.key]),
                    0.05 * (fp.to_axis(fp.hi) - fp.to_axis(fp.lo)))
            << said << fp.key;
      }
    }
  }
}

// One cell fitted by two parameters that both raise it: a ridge of exact fits. The Jacobian names
// the pair as trading off, and the true profiles (the other re-optimised at every point) stay
// flat, so neither is reported pinned down.
TEST(Calibration, AnUnidentifiablePairIsReportedByTheProfilesAndTheJacobian) {
  const Files f("pair");
  const fs::path exp = f.write("experiment.toml", kExperiment);
  f.write("values.csv", "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m\n");
  f.write("values.csv", synthetic_values(exp, {{"model.coulomb_scale", "1", "truth"},
                                               {"model.viscous_scale", "1", "truth"}}));
  const fs::path file = f.write("calibrate.toml", R"(experiment = "experiment.toml"
[[target]]
table = 1
gains = "high"
scheme = "uncompensated"
measures = ["Ep"]
[free]
"model.coulomb_scale" = { lo = 0.9, hi = 1.1, scale = "log" }
"model.viscous_scale" = { lo = 0.65, hi = 1.5, scale = "log" }
[search]
global_evals = 20
local_algorithm = "levenberg_marquardt"
local_evals = 60
profile_points = 5
profile_evals = 40
)");
  const CalibrationSpec spec = load_calibration(file, false);
  const CalibrationResult r = calibrate(spec, 2, nullptr);
  EXPECT_LT(r.best.objective, 1e-4);
  for (const Profile& p : r.profiles) {
    EXPECT_FALSE(p.identified) << spec.free[p.parameter].key << " rise " << p.rise;
    EXPECT_LT(p.rise, spec.search.identified_rise) << spec.free[p.parameter].key;
  }
  ASSERT_EQ(r.identifiability.singular_values.size(), 2u);
  EXPECT_GT(r.identifiability.singular_values[0], 0.05);
  EXPECT_EQ(r.identifiability.rank, 1);
  ASSERT_EQ(r.identifiability.unseen.size(), 1u);
  const std::string& words = r.identifiability.unseen[0].text;
  EXPECT_NE(words.find(" trade off ("), std::string::npos) << words;
  EXPECT_NE(words.find("`model.coulomb_scale`"), std::string::npos) << words;
  EXPECT_NE(words.find("`model.viscous_scale`"), std::string::npos) << words;
  // The profiles follow the ridge: at a profile's ends the other parameter moved to compensate.
  for (const Profile& p : r.profiles) {
    const std::size_t other = 1 - p.parameter;
    bool moved = false;
    for (const CalibrationPoint& e : r.evaluations)
      moved = moved ||
              (e.phase == "profile" && e.values[p.parameter] == p.values.front() &&
               std::abs(parse_finite(e.values[other]) - parse_finite(r.best.values[other])) > 0.02);
    EXPECT_TRUE(moved) << spec.free[p.parameter].key;
  }
  // Fewer target cells than free parameters: residuals.md warns.
  write_calibration(f.dir / "out", spec, r, 0.0, std::nullopt);
  const std::string md = read_text_file(f.dir / "out" / "residuals.md").value_or("");
  EXPECT_NE(md.find("**Warning: 2 free parameters for 1 target cells**"), std::string::npos);
  EXPECT_NE(md.find("trade off"), std::string::npos);
}

// Scheme B at high gains over one short cycle by RK4 (fast, and the same for targets and fit); each
// test appends the row's eta and any further rows.
const char* kNetworkExperiment = R"(paper_values = "values.csv"
[base]
"integrator.method" = "rk4"
"integrator.substeps" = 1
"task.period_s" = 2.0
"sim.cycles" = 1
"sim.measure_cycle" = 1
[[config]]
table = 1
gains = "high"
scheme = "B"
signal = "v"
)";

// A row without a network whose measurements are noisy draws from a seed: with `seeds = 2` it runs
// at two, its noise seed moved with the others (as rct reproduce's claim seeds move it), so its
// cells spread; the row's median is the two seeds' runs by hand.
TEST(Calibration, ANoisyRowRunsAtEverySeedWithItsNoiseSeedMoved) {
  const Files f("noisy");
  const fs::path exp = f.write("experiment.toml", R"(paper_values = "values.csv"
[base]
"integrator.method" = "rk4"
"integrator.substeps" = 2
"sim.cycles" = 2
"sensing.q_noise_rad" = 1e-5
[[config]]
table = 1
gains = "high"
scheme = "uncompensated"
)");
  f.write("values.csv",
          "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m\n"
          "1,high,,,uncompensated,,,,0.01,0.1,0.001\n");
  const fs::path file = f.write("calibrate.toml", R"(experiment = "experiment.toml"
seeds = 2
[[target]]
table = 1
gains = "high"
scheme = "uncompensated"
measures = ["Ep"]
[free]
"model.coulomb_scale" = { values = [1.0] }
)");
  const CalibrationSpec spec = load_calibration(file, false);
  const CalibrationResult r = calibrate(spec, 1, nullptr);
  ASSERT_EQ(r.targets_after.size(), 1u);
  EXPECT_EQ(r.targets_after[0].seeds, 2);
  EXPECT_GT(r.targets_after[0].ep_iqr, 0.0);
  const RunConfig cfg = load_plan(exp, {}).configs[0].config;
  double lg = 0.0;
  for (int k = 0; k < 2; ++k) {
    const RunConfig c = at_seed(cfg, k);
    lg += std::log10(measure(c, run_closed_loop(c), "Ep")) / 2;
  }
  EXPECT_NEAR(std::log10(r.targets_after[0].ep), lg, 1e-12);
}

// A network stage: the sensing choice (discrete) and the Coulomb scale free, network rows over two
// seeds. The targets are the seeds' median (in log10, as the fit takes it) at a known truth, so
// the objective there is 0; the fit must find the velocity estimate and the scale, measure a
// non-zero seed noise, report each network cell's seed IQR, and not depend on the job count.
TEST(Calibration, ANetworkStageWithSeedsRecoversTheSensingChoice) {
  const Files f("seeds");
  const fs::path exp = f.write("experiment.toml", std::string(kNetworkExperiment) + R"(eta = 1e-4
[[config]]
table = 1
gains = "high"
scheme = "uncompensated"
)");
  const std::vector<Assignment> truth = {{"sensing.velocity", "difference", "truth"},
                                         {"model.coulomb_scale", "0.7", "truth"}};
  std::string values = "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m\n";
  f.write("values.csv", values);
  for (const TableConfig& c : load_plan(exp, truth).configs) {
    double lg[3] = {0, 0, 0};
    const int seeds = c.network ? 2 : 1;
    for (int k = 0; k < seeds; ++k) {
      RunConfig cfg = c.config;
      cfg.network.seed += unsigned(k);
      const RunResult r = run_closed_loop(cfg);
      ASSERT_FALSE(r.diverged);
      const char* m[3] = {"Ep", "Ev", "Ec"};
      for (int j = 0; j < 3; ++j) lg[j] += std::log10(measure(cfg, r, m[j])) / seeds;
    }
    values += std::to_string(c.table) + "," + c.gains + ",,," + c.scheme + "," +
              (c.network ? c.signal + "," + format_double(c.config.eta) : std::string(",")) + ",," +
              format_double(std::pow(10.0, lg[0])) + "," + format_double(std::pow(10.0, lg[1])) +
              "," + format_double(std::pow(10.0, lg[2])) + "\n";
  }
  f.write("values.csv", values);
  const fs::path file = f.write("calibrate.toml", R"(experiment = "experiment.toml"
seeds = 2
[[target]]
table = 1
gains = "high"
scheme = "B"
signal = "v"
[[target]]
table = 1
gains = "high"
scheme = "uncompensated"
[free]
"sensing.velocity" = { values = ["exact", "difference", "filtered"] }
"model.coulomb_scale" = { lo = 0.3, hi = 3.0, scale = "log" }
[search]
global_evals = 12
local_algorithm = "levenberg_marquardt"
local_evals = 40
local_starts = 2
profile_points = 4
profile_evals = 1
# Far below the seed noise: the threshold must become the noise.
identified_rise = 1e-4
)");
  const CalibrationSpec spec = load_calibration(file, false);
  EXPECT_EQ(spec.seeds, 2);
  // [quick] may run fewer seeds; only --quick applies it.
  const fs::path with_quick = f.write(
      "quick.toml", read_text_file(file).value_or("") + "[quick]\nseeds = 1\nglobal_evals = 3\n");
  EXPECT_EQ(load_calibration(with_quick, true).seeds, 1);
  EXPECT_EQ(load_calibration(with_quick, false).seeds, 2);
  const CalibrationResult r = calibrate(spec, 2, nullptr);
  ASSERT_EQ(spec.free[1].key, "sensing.velocity");  // [free] keys come sorted
  EXPECT_EQ(r.best.values[1], "difference");
  EXPECT_NEAR(parse_finite(r.best.values[0]), 0.7, 0.7 * 0.01);
  EXPECT_LT(r.best.objective, 1e-3);
  // Two seeds of a learning network differ: the per-seed objectives spread, the network cells too.
  ASSERT_EQ(r.best.seed_objectives.size(), 2u);
  EXPECT_GT(r.seed_noise, 0.0);
  EXPECT_GT(r.seed_noise, spec.search.identified_rise);
  EXPECT_EQ(r.threshold, r.seed_noise);
  // The Coulomb scale's true profile holds the truth inside its interval.
  EXPECT_LE(parse_finite(r.profiles[0].band_lo), 0.7);
  EXPECT_GE(parse_finite(r.profiles[0].band_hi), 0.7);
  ASSERT_EQ(r.targets_after.size(), 2u);
  EXPECT_EQ(r.targets_after[0].seeds, 2);
  EXPECT_GT(r.targets_after[0].ep_iqr, 0.0);
  EXPECT_EQ(r.targets_after[1].seeds, 1);  // no network: run once
  EXPECT_EQ(r.targets_after[1].ep_iqr, 0.0);
  EXPECT_TRUE(r.profiles[1].identified);  // the velocity estimate changes every cell
  // The files carry the seeds and do not depend on the job count (6 jobs over 3 combinations also
  // run a point's rows and seeds in parallel).
  const CalibrationResult r1 = calibrate(spec, 1, nullptr);
  const CalibrationResult r6 = calibrate(spec, 6, nullptr);
  write_calibration(f.dir / "six", spec, r6, 0.0, std::nullopt);
  write_calibration(f.dir / "two", spec, r, 0.0, std::nullopt);
  write_calibration(f.dir / "one", spec, r1, 0.0, std::nullopt);
  for (const char* name : {"fit.csv", "combinations.csv", "profile.csv", "identifiability.csv",
                           "cells.csv", "residuals.md", "best.toml"}) {
    EXPECT_EQ(read_text_file(f.dir / "one" / name), read_text_file(f.dir / "two" / name)) << name;
    EXPECT_EQ(read_text_file(f.dir / "one" / name), read_text_file(f.dir / "six" / name)) << name;
  }
  const std::string md = read_text_file(f.dir / "two" / "residuals.md").value_or("");
  EXPECT_NE(md.find("- Seeds: rows that draw from a seed run at 2 seeds"), std::string::npos);
  EXPECT_NE(md.find("seed IQR after (decades)"), std::string::npos);
  const std::string cells = read_text_file(f.dir / "two" / "cells.csv").value_or("");
  EXPECT_NE(cells.find(",seeds,seed_iqr_before,seed_iqr_after,"), std::string::npos);
}

// The paper's eta in a unit the run does not use: targets made at 0.3 x the values file's eta,
// recovered by freeing paper_eta_scale, which best.toml then carries as the experiment's own key.
TEST(Calibration, RecoversACommonScaleOfThePapersEta) {
  const Files f("eta_scale");
  const fs::path exp = f.write("experiment.toml", std::string(kNetworkExperiment) + R"(eta = "tuned"
)");
  f.write("values.csv", "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m\n");
  RunConfig cfg = load_plan(exp, {}).configs[0].config;
  cfg.eta = 0.3 * 2e-4;
  cfg.alpha = 0.9;
  const RunResult truth = run_closed_loop(cfg);
  ASSERT_FALSE(truth.diverged);
  f.write("values.csv",
          "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m\n"
          "1,high,50,625,B,v,2e-4,0.9," +
              format_double(measure(cfg, truth, "Ep")) + "," +
              format_double(measure(cfg, truth, "Ev")) + "," +
              format_double(measure(cfg, truth, "Ec")) + "\n");
  const fs::path file = f.write("calibrate.toml", R"(experiment = "experiment.toml"
[[target]]
table = 1
gains = "high"
scheme = "B"
signal = "v"
[free]
"paper_eta_scale" = { lo = 0.05, hi = 1.0, scale = "log" }
[search]
global_evals = 10
local_algorithm = "levenberg_marquardt"
local_evals = 40
local_starts = 1
profile_points = 5
profile_evals = 1
)");
  const CalibrationSpec spec = load_calibration(file, false);
  const CalibrationResult r = calibrate(spec, 2, nullptr);
  EXPECT_EQ(r.before.values[0], "1");  // the experiment's own scale: the paper's eta
  EXPECT_NEAR(parse_finite(r.best.values[0]), 0.3, 0.3 * 0.01);
  EXPECT_LT(r.best.objective, 1e-3);
  EXPECT_GT(r.before.objective, 0.1);
  EXPECT_TRUE(r.profiles[0].identified);
  EXPECT_LE(parse_finite(r.profiles[0].band_lo), 0.3);
  EXPECT_GE(parse_finite(r.profiles[0].band_hi), 0.3);
  write_calibration(f.dir / "out", spec, r, 0.0, std::nullopt);
  // The scale is the experiment's top-level key (load_plan would reject it in [base]).
  const std::string text = read_text_file(f.dir / "out" / "best.toml").value_or("");
  const std::size_t key = text.find("\npaper_eta_scale = " + r.best.values[0] + "\n");
  ASSERT_NE(key, std::string::npos) << text;
  EXPECT_LT(key, text.find("[base]"));
  const ExperimentPlan best = load_plan(f.dir / "out" / "best.toml", {});
  EXPECT_EQ(best.paper_eta_scale, parse_finite(r.best.values[0]));
  // One job gives the same files.
  write_calibration(f.dir / "one", spec, calibrate(spec, 1, nullptr), 0.0, std::nullopt);
  EXPECT_EQ(read_text_file(f.dir / "one" / "fit.csv"), read_text_file(f.dir / "out" / "fit.csv"));
  EXPECT_EQ(read_text_file(f.dir / "one" / "best.toml"), text);
  // The reproduction at the paper's (scaled) eta is the fitted run.
  const auto outcomes = run_plan(best, 1, nullptr);
  ASSERT_TRUE(outcomes[0].paper_eta_run.has_value());
  EXPECT_NEAR(
      std::log10(measure(cfg, *outcomes[0].paper_eta_run, "Ep") / measure(cfg, truth, "Ep")), 0.0,
      1e-3);
  // Targets whose eta is not the experiment's paper_values eta: the fitted factor would scale
  // another eta in best.toml's reproduction, so it is refused.
  f.write("other.csv",
          "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m\n"
          "1,high,50,625,B,v,3e-4,0.9,1e-6,1e-3,1e-7\n");
  const std::string calib = read_text_file(file).value_or("");
  const fs::path other = f.write("other.toml", "targets = \"other.csv\"\n" + calib);
  try {
    load_calibration(other, false);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("free.paper_eta_scale: target 1/high/B/v: its eta in "),
              std::string::npos)
        << e.what();
  }
}

std::string read(const fs::path& p) { return read_text_file(p).value_or("<missing>"); }

TEST(Calibration, FilesDoNotDependOnTheJobCountAndBestTomlReadsBack) {
  const Files f("jobs");
  const fs::path file = setup(f, R"(
[free]
"sim.sample_time_s" = { values = [2e-3, 4e-3] }
"model.viscous_scale" = { lo = 0.5, hi = 2.0, scale = "log" }
[search]
global_evals = 5
local_evals = 3
profile_points = 3
)");
  const CalibrationSpec spec = load_calibration(file, false);
  const CalibrationResult r1 = calibrate(spec, 1, nullptr);
  const CalibrationResult r2 = calibrate(spec, 2, nullptr);
  write_calibration(f.dir / "one", spec, r1, 0.0, std::nullopt);
  write_calibration(f.dir / "two", spec, r2, 0.0, f.dir / "sub" / "calibrated.toml");
  for (const char* name : {"fit.csv", "profile.csv", "cells.csv", "residuals.md", "best.toml"})
    EXPECT_EQ(read(f.dir / "one" / name), read(f.dir / "two" / name)) << name;
  // cells.csv: 3 + 2 fitted measures, the second target's E_c, and the held-out row's three.
  const std::string cells = read(f.dir / "one" / "cells.csv");
  EXPECT_EQ(std::count(cells.begin(), cells.end(), '\n'), 1 + 5 + 1 + 3);
  EXPECT_NE(cells.find("held-out,1,high,B,v,Ep,"), std::string::npos) << cells;
  EXPECT_NE(cells.find("held-out,2,low,uncompensated,,Ec,"), std::string::npos) << cells;

  // best.toml is an experiment: the calibrated configurations, the target rows marked fitted.
  for (const fs::path& p : {f.dir / "one" / "best.toml", f.dir / "sub" / "calibrated.toml"}) {
    const ExperimentPlan best = load_plan(p, {});
    ASSERT_EQ(best.configs.size(), spec.plan.configs.size());
    for (std::size_t i = 0; i < best.configs.size(); ++i) {
      RunConfig expected = spec.plan.configs[i].config;
      for (const Assignment& a : fitted_assignments(spec, r1))
        set_parameter(expected, a.key, a.value);
      for (const ParameterSpec& k : parameter_specs())
        EXPECT_EQ(get_parameter(best.configs[i].config, k.key), get_parameter(expected, k.key))
            << p << " row " << i << " " << k.key;
    }
    EXPECT_EQ(best.configs[0].fitted, (std::vector<std::string>{"Ep", "Ev", "Ec"}));
    EXPECT_EQ(best.configs[1].fitted, (std::vector<std::string>{"Ep", "Ev"}));
    EXPECT_TRUE(best.configs[2].fitted.empty());
    // Row 4 repeats row 1 exactly: counted as that target, marked like it, not held out.
    EXPECT_EQ(best.configs[3].fitted, (std::vector<std::string>{"Ep", "Ev", "Ec"}));
    EXPECT_TRUE(best.configs[2].paper.has_value());  // paper_values found from its new place
  }
}

// [fixed] holds a knob at a stated value instead of fitting it: every row runs with it (the truth
// T = 2 ms fixed, Coulomb alone recovers exactly; T = 4 ms fixed, it cannot), best.toml's [base]
// carries it and residuals.md names it.
TEST(Calibration, AFixedValueHoldsOnEveryRowAndInBestToml) {
  const Files f("fixed");
  const std::string free_and_search = R"(
[free]
"model.coulomb_scale" = { lo = 0.1, hi = 3.0, scale = "log" }
[search]
global_evals = 12
local_evals = 20
profile_points = 3
)";
  // adaptive.gamma (no row here adapts) sorts before the experiment's [base] keys.
  const fs::path file =
      setup(f, "[fixed]\n\"sim.sample_time_s\" = 2e-3\n\"adaptive.gamma\" = 2\n" + free_and_search);
  const CalibrationSpec spec = load_calibration(file, false);
  ASSERT_EQ(spec.fixed.size(), 2u);
  for (const TableConfig& c : spec.plan.configs) EXPECT_EQ(c.config.sample_time_s, 2e-3);
  const CalibrationResult r = calibrate(spec, 2, nullptr);
  EXPECT_NEAR(std::stod(r.best.values[0]), 0.5, 0.5 * 0.02);
  EXPECT_LT(r.best.objective, 0.01);
  write_calibration(f.dir / "out", spec, r, 0.0, std::nullopt);
  const ExperimentPlan best = load_plan(f.dir / "out" / "best.toml", {});
  for (const TableConfig& c : best.configs) EXPECT_EQ(c.config.sample_time_s, 2e-3);
  // The fixed key sits in [base] in key order, so the file reads back to itself.
  const std::string text = read(f.dir / "out" / "best.toml");
  const std::string header = text.substr(0, text.find("paper_values"));
  const std::vector<Assignment> fitted = fitted_assignments(spec, r);
  ExperimentPlan again = best;
  std::erase_if(again.base, [&](const Assignment& b) {
    return std::any_of(fitted.begin(), fitted.end(),
                       [&](const Assignment& x) { return x.key == b.key; });
  });
  EXPECT_EQ(experiment_toml(again, fitted, f.dir / "out", header), text);
  EXPECT_NE(read(f.dir / "out" / "residuals.md")
                .find("- Fixed, not fitted (the calibration file's [fixed]): "
                      "`adaptive.gamma` = 2, `sim.sample_time_s` = 0.002"),
            std::string::npos);

  // Held at the wrong value, the free knob cannot make up for it.
  const Files g("fixed_wrong");
  const CalibrationSpec wrong = load_calibration(
      setup(g, "[fixed]\n\"sim.sample_time_s\" = 4e-3\n" + free_and_search), false);
  EXPECT_GT(calibrate(wrong, 2, nullptr).best.objective, 0.02);
}

// A fixed value is part of each row's [base], as in best.toml: a row that draws from a seed only
// through it (measurement noise) runs at the calibration's seeds; a value the experiment's [base]
// already sets is replaced there, not written twice; a row setting the key itself is refused.
TEST(Calibration, AFixedValueIsPartOfTheRowsAsInBestToml) {
  const Files f("fixed_rows");
  f.write(
      "values.csv",
      "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m\n"
      "1,high,50,625,uncompensated,,,,0.94,1.6,0.25\n2,low,10,25,uncompensated,,,,252,108,69\n");
  f.write("experiment.toml", std::string(kExperiment) + R"([config.set]
"model.coulomb_scale" = 2
)");
  const std::string head = "experiment = \"experiment.toml\"\nseeds = 2\n" + std::string(kTargets);
  const fs::path file = f.write("c.toml", head + R"([fixed]
"sensing.q_noise_rad" = 1e-5
"integrator.substeps" = 4
[free]
"model.viscous_scale" = { lo = 0.5, hi = 2.0 }
)");
  const CalibrationSpec spec = load_calibration(file, false);
  EXPECT_TRUE(spec.plan.configs[0].seeded);
  EXPECT_EQ(spec.plan.configs[0].config.sensing.q_noise_rad, 1e-5);
  EXPECT_EQ(std::count_if(spec.plan.base.begin(), spec.plan.base.end(),
                          [](const Assignment& a) { return a.key == "integrator.substeps"; }),
            1);
  EXPECT_EQ(spec.plan.configs[0].config.integrator.substeps, 4);
  const fs::path own = f.write("own.toml", head + R"([fixed]
"model.coulomb_scale" = 1
[free]
"model.viscous_scale" = { lo = 0.5, hi = 2.0 }
)");
  try {
    load_calibration(own, false);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fixed.model.coulomb_scale: row "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("sets it itself; it cannot be fixed"), std::string::npos)
        << e.what();
  }
}

struct BadCase {
  const char* name;
  const char* text;     // replaces the [free] block (or the whole file when it has "experiment")
  const char* message;  // expected in the error
};

class BadCalibrationFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadCalibrationFile, IsAOneLineErrorNamingFileLineAndKey) {
  const Files f(std::string("bad_") + GetParam().name);
  f.write("experiment.toml", kExperiment);
  f.write("values.csv",
          "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m\n"
          "1,high,50,625,uncompensated,,,,0.94,1.6,0.25\n2,low,10,25,uncompensated,,,,252,108,69\n"
          "3,high,50,625,uncompensated,,,,1,1,1\n");
  const std::string text = GetParam().text;
  const std::string body =
      text.find("experiment") != std::string::npos
          ? text
          : std::string("experiment = \"experiment.toml\"\n") + kTargets + text;
  const fs::path file = f.write("c.toml", body);
  try {
    load_calibration(file, false);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(GetParam().message), std::string::npos) << what;
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadCalibrationFile,
    ::testing::Values(
        BadCase{"unknown_key", "[free]\n\"model.frobnication\" = { lo = 1, hi = 2 }\n",
                ":14: free.model.frobnication: unknown parameter"},
        BadCase{"eta_scale_values", "[free]\n\"paper_eta_scale\" = { values = [0.1, 1] }\n",
                ":14: free.paper_eta_scale: expected { lo = , hi = , scale = } (a continuous"},
        BadCase{"eta_scale_zero", "[free]\n\"paper_eta_scale\" = { lo = 0, hi = 1 }\n",
                ":14: free.paper_eta_scale: expected 0 < lo < hi"},
        BadCase{"quick_seeds",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n[quick]\nseeds = 0\n",
                ":16: quick.seeds: expected a whole number of network seeds"},
        BadCase{"eta_scale_no_network", "[free]\n\"paper_eta_scale\" = { lo = 0.1, hi = 1 }\n",
                ":14: free.paper_eta_scale: no target is a network row at the paper's eta"},
        BadCase{"eta_scale_tuned",
                "experiment = \"experiment.toml\"\neta = \"tuned\"\n[[target]]\ntable = 1\n"
                "gains = \"high\"\nscheme = \"uncompensated\"\n[free]\n"
                "\"paper_eta_scale\" = { lo = 0.1, hi = 1 }\n",
                ":8: free.paper_eta_scale: scales the paper's eta, but eta = \"tuned\""},
        BadCase{"inverted", "[free]\n\"model.coulomb_scale\" = { lo = 2, hi = 1 }\n",
                ":14: free.model.coulomb_scale: lo must be below hi"},
        BadCase{"log_nonpositive",
                "[free]\n\"model.coulomb_scale\" = { lo = 0, hi = 1, scale = \"log\" }\n",
                "free.model.coulomb_scale: a log scale needs lo > 0"},
        BadCase{"empty_choices", "[free]\n\"network.activation\" = { values = [] }\n",
                "free.network.activation.values: expected a non-empty list"},
        BadCase{"period", "[free]\n\"sim.sample_time_s\" = { values = [1e-3, 3e-3] }\n",
                "value 0.003: sim.sample_time_s: the period"},
        BadCase{"whole_numbers", "[free]\n\"network.hidden\" = { lo = 5, hi = 40 }\n",
                "takes whole numbers"},
        BadCase{"row_key", "[free]\n\"gains.kp\" = { lo = 5, hi = 40 }\n", "cannot be free"},
        BadCase{
            "missing_row",
            "experiment = \"experiment.toml\"\n[[target]]\ntable = 4\ngains = \"high\"\n"
            "scheme = \"uncompensated\"\n[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
            ":2: target 4/high/uncompensated/: no such row"},
        BadCase{"unknown_top",
                "experiment = \"experiment.toml\"\nbogus = 1\n[free]\n"
                "\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
                ":2: unknown key 'bogus'"},
        BadCase{"bad_algorithm",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n[search]\n"
                "global_algorithm = \"LN_BOBYQA\"\n",
                "search: global algorithm 'LN_BOBYQA'"},
        // The tuner's own one-dimensional passes are not the calibration's (it searches several
        // parameters with NLopt).
        BadCase{"tuner_grid",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n[search]\n"
                "global_algorithm = \"GRID\"\n",
                "search: global algorithm 'GRID': expected an NLopt GN_* name"},
        BadCase{"tuner_golden",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n[search]\n"
                "local_algorithm = \"GOLDEN\"\n",
                "search: local algorithm 'GOLDEN': expected an NLopt LN_* name"},
        BadCase{"seeds_zero",
                "experiment = \"experiment.toml\"\nseeds = 0\n[[target]]\ntable = 1\n"
                "gains = \"high\"\nscheme = \"uncompensated\"\n[free]\n"
                "\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
                ":2: seeds: expected a whole number of network seeds from 1 to 1000"},
        BadCase{"seeds_fraction",
                "experiment = \"experiment.toml\"\nseeds = 2.5\n[[target]]\ntable = 1\n"
                "gains = \"high\"\nscheme = \"uncompensated\"\n[free]\n"
                "\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
                ":2: seeds: expected a whole number"},
        BadCase{"local_starts",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n[search]\n"
                "local_starts = 0\n",
                ":16: search.local_starts: expected at least 1"},
        BadCase{"xtol",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n[search]\nxtol = 2\n",
                ":16: search.xtol: expected a fraction of the range in (0, 1)"},
        BadCase{"ftol",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n[search]\nftol = -1\n",
                ":16: search.ftol: must be positive"},
        BadCase{"profile_combinations",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n[quick]\n"
                "profile_combinations = 0\n",
                ":16: quick.profile_combinations: expected at least 1"},
        BadCase{"local_algorithm",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n[search]\n"
                "local_algorithm = \"levenberg\"\n",
                ":16: search: local algorithm 'levenberg'"},
        // The declaration's own refusals: an unknown key names the table's keys, a missing
        // required one says what it is for.
        BadCase{"target_unknown_key",
                "experiment = \"experiment.toml\"\n[[target]]\ntable = 1\ngains = \"high\"\n"
                "scheme = \"uncompensated\"\nspeed = 2\n[free]\n"
                "\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
                ":6: unknown key 'target.speed' (table, gains, scheme, signal, measures, weight)"},
        BadCase{"free_unknown_key",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2, step = 1 }\n",
                ":14: unknown key 'free.model.coulomb_scale.step' (lo, hi, scale, values)"},
        BadCase{
            "no_experiment",
            "# the experiment is not named\n[[target]]\ntable = 1\ngains = \"high\"\n"
            "scheme = \"uncompensated\"\n[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
            "c.toml: experiment: missing (the experiment file to calibrate)"},
        BadCase{
            "empty_gains",
            "experiment = \"experiment.toml\"\n[[target]]\ntable = 1\ngains = \"\"\n"
            "scheme = \"uncompensated\"\n[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
            ":4: target.gains: expected a gain set (high or low)"},
        BadCase{"fixed_unknown",
                "[fixed]\n\"model.frobnication\" = 1\n[free]\n"
                "\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
                ":14: fixed.model.frobnication: unknown parameter"},
        BadCase{"fixed_and_free",
                "[fixed]\n\"model.coulomb_scale\" = 1\n[free]\n"
                "\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
                ":14: fixed.model.coulomb_scale: also in [free]"},
        BadCase{
            "fixed_row_key",
            "[fixed]\n\"gains.kp\" = 5\n[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
            ":14: fixed.gains.kp: set by every row of the experiment itself; it cannot be fixed"},
        BadCase{"fixed_bad_value",
                "[fixed]\n\"sim.sample_time_s\" = 3e-3\n[free]\n"
                "\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
                ":14: fixed.sim.sample_time_s: value 0.003: sim.sample_time_s: the period"},
        BadCase{"fixed_not_table",
                "experiment = \"experiment.toml\"\nfixed = 3\n[[target]]\ntable = 1\n"
                "gains = \"high\"\nscheme = \"uncompensated\"\n[free]\n"
                "\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n",
                ":2: fixed: expected a table"},
        BadCase{"quick_free",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n[quick]\nfree = [\"x\"]\n",
                ":16: quick.free: 'x' is not a [free] key"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace rct
