// Experiment files written back (experiment_toml: a calibration's best.toml) read to the same
// rows: every configuration, whether its gain is tuned, and its fixed eta.
#include <gtest/gtest.h>

#include <fstream>

#include "rct/experiment/reproduce.hpp"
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

}  // namespace
}  // namespace rct
