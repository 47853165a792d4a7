// Sweep files (rct sweep, experiments/sweep-*.toml, with and without [quick]): every run of an
// accepted plan validates and reads back through its parameters' text, and the same text gives
// the same runs again (no state or uninitialised value leaks into a plan).
#include <optional>

#include "fuzz_input.hpp"
#include "rct/config/parameters.hpp"
#include "rct/sweep/sweep_plan.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::text_of(data, size);
  for (const bool quick : {false, true}) {
    std::optional<SweepPlan> plan;
    if (!fuzz::accepted([&] { plan = parse_sweep(text, "fuzz-sweep.toml", {}, quick); })) continue;
    constexpr std::size_t kChecked = 64;  // a sweep may expand to a million runs
    for (std::size_t i = 0; i < plan->runs.size() && i < kChecked; ++i) {
      try {
        validate(plan->runs[i].config);
      } catch (const ConfigError& e) {
        fuzz::finding(std::string("an accepted sweep holds an invalid run: ") + e.what());
      }
      fuzz::expect_parameters_round_trip(plan->runs[i].config);
    }
    const SweepPlan again = parse_sweep(text, "fuzz-sweep.toml", {}, quick);
    if (again.hash != plan->hash || again.runs.size() != plan->runs.size())
      fuzz::finding("the same sweep text gave other runs");
  }
  return 0;
}
