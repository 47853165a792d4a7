// The tuner's settings, declared once (experiment/tuner_settings.hpp), as every reader of the table
// sees them: a file's [tuner] values (whole numbers of any size a count takes), a plan written
// back and read again, run.json's tuner block, the run-id text of a guarded search spelled out,
// and the messages that refuse a value.
#include "rct/experiment/tuner_settings.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "rct/config/run_identity.hpp"
#include "rct/experiment/reproduce.hpp"
#include "rct/experiment/run_id.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

const char* const kRows =
    "[[config]]\ntable = 1\ngains = \"high\"\nscheme = \"B\"\nsignal = \"v\"\neta = \"tuned\"\n";

ExperimentPlan plan_with_tuner(const test::ScratchDir& dir, const std::string& tuner) {
  const auto file = dir / "plan.toml";
  std::ofstream(file) << "[tuner]\n" << tuner << kRows;
  return load_plan(file, {});
}

std::string refusal(const test::ScratchDir& dir, const std::string& tuner) {
  try {
    plan_with_tuner(dir, tuner);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TunerSettings, CountsOfAnySizeACountTakesAreRead) {
  const test::ScratchDir dir("tuner_settings_counts");
  EXPECT_EQ(plan_with_tuner(dir, "global_evals = 100000\n").tuner.global_evals, 100000);
  EXPECT_EQ(plan_with_tuner(dir, "local_evals = 1000000\n").tuner.local_evals, 1000000);
  EXPECT_EQ(plan_with_tuner(dir, "guard_cycles = 3.0\n").tuner.guard_cycles, 3);
  const std::string count = "expected a count >= 0 (at most 1000000)";
  EXPECT_NE(refusal(dir, "global_evals = 1000001\n").find("tuner.global_evals: " + count),
            std::string::npos);
  EXPECT_NE(refusal(dir, "global_evals = 2.5\n").find(count), std::string::npos);
  EXPECT_NE(refusal(dir, "guard_cycles = -1\n").find("tuner.guard_cycles: " + count),
            std::string::npos);
  EXPECT_NE(refusal(dir, "guard_margin = -0.5\n").find("expected decades >= 0 (0: no margin)"),
            std::string::npos);
  EXPECT_NE(refusal(dir, "objective = \"Eq\"\n").find("expected \"Ep\", \"Ev\" or \"Ec\""),
            std::string::npos);
  EXPECT_NE(refusal(dir, "global_algorithm = 3\n").find("expected an NLopt algorithm name"),
            std::string::npos);
  EXPECT_NE(refusal(dir, "log10_lo = \"low\"\n").find("tuner.log10_lo: expected a number"),
            std::string::npos);
  EXPECT_NE(refusal(dir, "log10_lo = nan\n").find("tuner.log10_lo: expected a number"),
            std::string::npos);
  EXPECT_NE(refusal(dir, "stride = 2\n").find("unknown key 'tuner.stride'"), std::string::npos);
}

TEST(TunerSettings, APlanWrittenBackReadsToTheSameSettingsGuardAndBoundsIncluded) {
  const test::ScratchDir dir("tuner_settings_round_trip");
  const ExperimentPlan plan = plan_with_tuner(
      dir,
      "log10_lo = -5.5\nlog10_hi = -1.25\nglobal_evals = 100000\nlocal_evals = 0\n"
      "global_algorithm = \"GRID\"\nlocal_algorithm = \"GOLDEN\"\nobjective = \"Ev\"\n"
      "guard_cycles = 30\nguard_margin = 0.1\nguard_ev_factor = 1.5\nscale = \"linear\"\n"
      "[tuner.bounds]\n\"pid.ki\" = [1.0, 3.5]\n");
  const std::string text = experiment_toml(plan, {}, dir, "# back\n");
  for (const TunerSetting& s : tuner_settings())
    EXPECT_NE(text.find("\n" + s.row.key + " = "), std::string::npos) << s.row.key;
  std::ofstream(dir / "back.toml") << text;
  const ExperimentPlan back = load_plan(dir / "back.toml", {});
  for (const TunerSetting& s : tuner_settings())
    EXPECT_EQ(s.row.get(back.tuner), s.row.get(plan.tuner)) << s.row.key;
  EXPECT_EQ(back.tuner.global_evals, 100000);
  EXPECT_EQ(back.tuner.bounds, plan.tuner.bounds);
  EXPECT_EQ(back.tuner.scale, "linear");
  // Unguarded, the guard's keys are not written, and on the log axis the scale is not (files from
  // before them stay as they were).
  const ExperimentPlan plain = plan_with_tuner(dir, "global_evals = 5\n");
  EXPECT_EQ(experiment_toml(plain, {}, dir, "").find("guard_"), std::string::npos);
  EXPECT_EQ(experiment_toml(plain, {}, dir, "").find("scale"), std::string::npos);
  EXPECT_NE(refusal(dir, "scale = \"cubic\"\n").find("tuner.scale"), std::string::npos)
      << refusal(dir, "scale = \"cubic\"\n");
}

// The run-id text of a tuned run, spelled out: the gain's interval, the search's settings in the
// declared order, and the guard's only when guarded. Every id of a tuned sweep hashes this form.
TEST(TunerSettings, ARunIdHashesTheSearchInItsFixedForm) {
  RunConfig cfg;
  cfg.scheme = "B";
  TunerParams t;
  const std::string identity = "rct-run-id 2\n" + run_identity(cfg, "learning.eta");
  EXPECT_EQ(run_id(cfg, true, t),
            hex16(fnv1a64(identity + "tuned:-6,-1,18,10,GN_DIRECT_L,LN_BOBYQA,Ep\n")));
  t.guard_cycles = 30;
  t.guard_margin = 0.1;
  t.guard_ev_factor = 1.5;
  t.objective = "Ev";
  EXPECT_EQ(run_id(cfg, true, t),
            hex16(fnv1a64(identity + "tuned:-6,-1,18,10,GN_DIRECT_L,LN_BOBYQA,Ev\n" +
                          "guard:30,0.1,1.5\n")));
  // The linear axis is another search (the log axis, the default, adds nothing: ids stay).
  t = {};
  t.scale = "linear";
  EXPECT_EQ(
      run_id(cfg, true, t),
      hex16(fnv1a64(identity + "tuned:-6,-1,18,10,GN_DIRECT_L,LN_BOBYQA,Ep\n" + "scale:linear\n")));
}

TEST(TunerSettings, RunJsonWritesTheTunerUnderTheFilesKeys) {
  const test::ScratchDir dir("tuner_settings_run_json");
  for (const bool guarded : {false, true}) {
    ExperimentPlan plan = plan_with_tuner(
        dir, guarded ? "guard_cycles = 30\nguard_margin = 0.1\nscale = \"linear\"\n[tuner.bounds]\n"
                       "\"pid.ki\" = [1, 3]\n"
                     : "global_evals = 7\n");
    for (TableConfig& c : plan.configs) {  // written as run at a fixed eta: no tuner result needed
      c.tuned = false;
      c.config.eta = 1e-3;
    }
    std::vector<ConfigOutcome> out(plan.configs.size());
    for (ConfigOutcome& o : out) o.gain_used = 1e-3;
    write_reproduction(dir / "out", plan, out, 1.0);
    const nlohmann::json j =
        nlohmann::json::parse(read_text_file(dir / "out" / "run.json").value());
    std::set<std::string> keys;
    for (const auto& [k, v] : j["tuner"].items()) keys.insert(k);
    std::set<std::string> expected;
    for (const TunerSetting& s : tuner_settings())
      if (s.role == TunerSetting::Role::kSearch || s.role == TunerSetting::Role::kInterval ||
          guarded)  // the guarded file also sets the scale
        expected.insert(s.row.key);
    if (guarded) expected.insert("bounds");
    EXPECT_EQ(keys, expected) << (guarded ? "guarded" : "unguarded");
    EXPECT_EQ(j["tuner"]["global_evals"], guarded ? 18 : 7);
    EXPECT_EQ(j["tuner"]["global_algorithm"], "GN_DIRECT_L");
    if (guarded) {
      EXPECT_EQ(j["tuner"]["guard_margin"], 0.1);
      EXPECT_EQ(j["tuner"]["bounds"]["pid.ki"], nlohmann::json::array({1.0, 3.0}));
    }
  }
}

}  // namespace
}  // namespace rct
