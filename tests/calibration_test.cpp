// rct calibrate: recovers known settings from synthetic targets the harness produced itself,
// shows a flat profile for a parameter the targets cannot see, gives the same files whatever the
// job count, writes an experiment that reads back to the calibrated configurations, and rejects
// bad calibration files with file, line and key before anything runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "rct/calibrate/calibration_output.hpp"
#include "rct/experiment/tuning.hpp"
#include "rct/io/atomic_file.hpp"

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
  fs::path dir;
  explicit Files(const std::string& name) : dir(fs::temp_directory_path() / ("rct_cal_" + name)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Files() { fs::remove_all(dir); }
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
        BadCase{"quick_free",
                "[free]\n\"model.coulomb_scale\" = { lo = 1, hi = 2 }\n[quick]\nfree = [\"x\"]\n",
                "quick.free: 'x' is not a [free] key"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace rct
