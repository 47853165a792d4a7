// Experiment files (rct reproduce, experiments/paper.toml): load_plan, and an accepted plan
// written back by experiment_toml reads to the same configurations.
#include <optional>

#include "fuzz_input.hpp"
#include "rct/experiment/reproduce.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::write_input("fuzz-experiment.toml", fuzz::text_of(data, size));
  std::optional<ExperimentPlan> plan;
  if (!fuzz::accepted([&] { plan = load_plan(file, {}); })) return 0;
  for (const TableConfig& c : plan->configs) fuzz::expect_parameters_round_trip(c.config);
  std::optional<ExperimentPlan> again;
  try {
    const auto back = fuzz::write_input("fuzz-experiment-back.toml",
                                        experiment_toml(*plan, {}, fuzz::workspace(), "# back\n"));
    again = load_plan(back, {});
  } catch (const std::exception& e) {
    fuzz::finding(std::string("an accepted plan does not read back: ") + e.what());
  }
  if (again->configs.size() != plan->configs.size()) fuzz::finding("a plan reads back resized");
  for (std::size_t i = 0; i < plan->configs.size(); ++i)
    if (config_identity(again->configs[i]) != config_identity(plan->configs[i]) ||
        again->configs[i].tuned != plan->configs[i].tuned)
      fuzz::finding("row " + std::to_string(i) +
                    " reads back as another configuration: " + config_identity(again->configs[i]) +
                    " vs " + config_identity(plan->configs[i]));
  return 0;
}
