// Experiment files (experiment/experiment_file.cpp): every shipped plan written back
// (experiment_toml: a calibration's best.toml) reads to the same rows; malformed files refused
// with file, line and key; the paper's file declares its tables; `extends` lays keys over another
// document.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "rct/experiment/reproduce.hpp"
#include "rct/io/atomic_file.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

TEST(ExperimentFile, EveryShippedPlanReadsBackFromItsOwnFile) {
  const test::ScratchDir dir("experiment_file_test");
  const std::filesystem::path experiments = std::filesystem::path(RCT_SOURCE_DIR) / "experiments";
  for (const char* name : {"paper.toml", "baselines.toml", "baselines-sensing.toml",
                           "paper-calibrated.toml", "paper-sensing.toml"}) {
    SCOPED_TRACE(name);
    const ExperimentPlan plan = load_plan(experiments / name, {});
    std::ofstream(dir / "back.toml") << experiment_toml(plan, {}, dir, "# back\n");
    const ExperimentPlan back = load_plan(dir / "back.toml", {});
    ASSERT_EQ(back.configs.size(), plan.configs.size());
    int tuned_baselines = 0;
    for (std::size_t i = 0; i < plan.configs.size(); ++i) {
      const TableConfig &a = plan.configs[i], &b = back.configs[i];
      EXPECT_EQ(config_identity(b), config_identity(a)) << "row " << i;
      EXPECT_EQ(b.tuned, a.tuned) << "row " << i << " (" << a.scheme << ")";
      EXPECT_EQ(b.fixed_eta, a.fixed_eta) << "row " << i;
      tuned_baselines += a.tuned && !a.network;
    }
    // baselines*.toml tune every baseline's own gain: the case a plan once lost on the way back.
    if (std::string(name).rfind("baselines", 0) == 0) {
      EXPECT_GT(tuned_baselines, 0);
    }
  }
}

// The writer against files the code before it wrote: every committed best.toml (a calibration's
// output, written by experiment_toml) is written again from its own plan, its header and its
// fitted keys, to the byte.
TEST(ExperimentFile, EveryCommittedBestTomlIsWrittenAgainToTheByte) {
  const std::filesystem::path root(RCT_SOURCE_DIR);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(root / "results" / "calibration")) {
    const std::filesystem::path file = e.path() / "best.toml";
    if (!std::filesystem::exists(file)) continue;
    SCOPED_TRACE(file.string());
    ++files;
    const std::string text = read_text_file(file).value();
    // The header is the leading comment block; the fitted keys are those after the mark.
    std::string header, line;
    std::istringstream in(text);
    std::set<std::string> fitted_keys;
    bool in_header = true, fitted = false;
    while (std::getline(in, line)) {
      if (in_header && line.rfind("#", 0) == 0) {
        header += line + "\n";
        continue;
      }
      in_header = false;
      if (line == "# fitted by rct calibrate")
        fitted = true;
      else if (line.empty() || line[0] == '[')
        fitted = false;
      else if (fitted)
        fitted_keys.insert(line.substr(1, line.find('"', 1) - 1));
    }
    ASSERT_FALSE(fitted_keys.empty());
    ExperimentPlan plan = load_plan(file, {});
    std::vector<Assignment> base, extra;
    for (const Assignment& a : plan.base) (fitted_keys.count(a.key) ? extra : base).push_back(a);
    // In the order the file lists them (the calibration's order, not the keys' sorted order).
    std::vector<Assignment> extra_in_order;
    for (std::size_t at = text.find("# fitted by rct calibrate\n"); at != std::string::npos;) {
      at = text.find('\n', at) + 1;
      if (at >= text.size() || text[at] != '"') break;
      const std::string key = text.substr(at + 1, text.find('"', at + 1) - at - 1);
      for (const Assignment& a : extra)
        if (a.key == key) extra_in_order.push_back(a);
    }
    ASSERT_EQ(extra_in_order.size(), extra.size());
    plan.base = base;
    EXPECT_EQ(experiment_toml(plan, extra_in_order, file.parent_path(), header), text);
  }
  EXPECT_GE(files, 5);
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
                ".toml:3: unknown key 'converged.last' (cycles, reference)"},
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
        BadPlan{"empty_gains", "[[config]]\ntable = 1\ngains = \"\"\nscheme = \"A\"\n",
                ".toml:3: config.gains: expected a gain set (high or low)"},
        BadPlan{"row_without_scheme", "[[config]]\ntable = 1\ngains = \"high\"\n",
                ".toml:1: config: needs table, gains and scheme"},
        BadPlan{"config_not_rows", "config = 3\n", ".toml:1: config: expected [[config]] entries"},
        BadPlan{"bad_eta", "[[config]]\ntable = 1\ngains = \"high\"\nscheme = \"A\"\neta = -1\n",
                ".toml:5: config.eta: expected \"tuned\" or a number >= 0"},
        BadPlan{
            "unknown_row_key",
            "[[config]]\ntable = 1\ngains = \"high\"\nscheme = \"A\"\nspeed = 3\n",
            ".toml:5: unknown key 'config.speed' (table, gains, scheme, signal, eta, timeseries, "
            "fitted, set)"},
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

// An experiment that extends another: its [base] keys lay over the other's one by one, its rows
// are the other's, its title its own; errors name the file the bad node came from; a cycle and a
// missing file are refused.
TEST(ExperimentExtends, LaysItsKeysOverTheOthersDocument) {
  const test::ScratchDir dir("extends_test");
  std::ofstream(dir / "parent.toml") << R"(title = "parent"
[base]
"sim.cycles" = 3
"sim.measure_cycle" = 3
"sensing.velocity" = "exact"
[tuner]
global_evals = 7
local_evals = 2
[[config]]
table = 1
gains = "high"
scheme = "uncompensated"
[[config]]
table = 2
gains = "low"
scheme = "uncompensated"
)";
  std::ofstream(dir / "child.toml") << R"(extends = "parent.toml"
title = "child"
[base]
"sensing.velocity" = "difference"
"sensing.encoder_counts" = 250
[tuner]
local_evals = 4
)";
  const ExperimentPlan p = load_plan(dir / "child.toml", {});
  EXPECT_EQ(p.title, "child");
  ASSERT_EQ(p.configs.size(), 2u);
  for (const TableConfig& c : p.configs) {
    EXPECT_EQ(c.config.cycles, 3);
    EXPECT_EQ(c.config.sensing.velocity, VelocityEstimate::kDifference);
    EXPECT_EQ(c.config.sensing.encoder_counts[0], 250.0);
  }
  EXPECT_EQ(p.tuner.global_evals, 7);
  EXPECT_EQ(p.tuner.local_evals, 4);
  const ExperimentPlan parent = load_plan(dir / "parent.toml", {});
  EXPECT_EQ(parent.configs[0].config.sensing.velocity, VelocityEstimate::kExact);

  const auto refused = [&](const std::string& text, const std::string& message) {
    std::ofstream(dir / "bad.toml") << text;
    try {
      load_plan(dir / "bad.toml", {});
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  refused("extends = 3\n", "bad.toml:1: extends: expected a file name");
  refused("extends = \"absent.toml\"\n", "cannot read experiment file");
  refused("extends = \"bad.toml\"\n", "extends: more than 8 files deep");
  std::ofstream(dir / "broken.toml") << "[[config]]\ntable = 1\ngains = \"high\"\nscheme = \"D\"\n";
  refused("extends = \"broken.toml\"\n", "broken.toml:4: config.scheme: unknown scheme 'D'");
  // A bad key of the extending file's own [base] names it, at its line.
  refused("extends = \"parent.toml\"\n[base]\n\"sim.cycles\" = \"two\"\n",
          "bad.toml:3: sim.cycles: 'two' is not a whole number");
  // Three files: an error in the middle one names the middle one.
  std::ofstream(dir / "middle.toml") << "extends = \"parent.toml\"\n[tuner]\nlocal_evals = -3\n";
  refused("extends = \"middle.toml\"\n", "middle.toml:3: tuner.local_evals");
  std::ofstream(dir / "middle.toml") << "extends = \"parent.toml\"\n[base]\n\"sim.cycles\" = 5\n";
  std::ofstream(dir / "top.toml")
      << "extends = \"middle.toml\"\n[base]\n\"sim.measure_cycle\" = 5\n";
  const ExperimentPlan top = load_plan(dir / "top.toml", {});
  EXPECT_EQ(top.configs[0].config.cycles, 5);
  EXPECT_EQ(top.configs[0].config.measure_cycle, 5);
  EXPECT_EQ(top.tuner.global_evals, 7);
}

}  // namespace
}  // namespace rct
