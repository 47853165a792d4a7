// Sweep files (rct sweep, experiments/sweep-*.toml, with and without [quick]): an accepted plan's
// runs are distinct, sorted, and named by their own run id.
#include <optional>

#include "fuzz_input.hpp"
#include "rct/sweep/sweep_plan.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::text_of(data, size);
  for (const bool quick : {false, true}) {
    std::optional<SweepPlan> plan;
    if (!fuzz::accepted([&] { plan = parse_sweep(text, "fuzz-sweep.toml", {}, quick); })) continue;
    for (std::size_t i = 0; i < plan->runs.size(); ++i) {
      const SweepRun& r = plan->runs[i];
      if (i > 0 && !(plan->runs[i - 1].id < r.id)) fuzz::finding("runs not sorted and distinct");
      if (run_id(r.config, r.tuned, plan->tuner) != r.id)
        fuzz::finding("a run's id is not its own");
    }
    if (!plan->runs.empty()) fuzz::expect_parameters_round_trip(plan->runs.front().config);
  }
  return 0;
}
