// Experiment files (rct reproduce, experiments/paper.toml): load_plan, and an accepted plan
// written back by experiment_toml (a calibration's best.toml) reads to the same plan: its own
// keys, its tuner, and every row.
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
  const ExperimentPlan &a = *plan, &b = *again;
  const TunerParams &ta = a.tuner, &tb = b.tuner;
  if (b.title != a.title || b.titles != a.titles || b.paper_eta_scale != a.paper_eta_scale ||
      b.claim_seeds != a.claim_seeds || b.converged_cycles != a.converged_cycles ||
      b.converged_reference != a.converged_reference)
    fuzz::finding("a plan's own keys read back otherwise");
  if (tb.log10_lo != ta.log10_lo || tb.log10_hi != ta.log10_hi ||
      tb.global_evals != ta.global_evals || tb.local_evals != ta.local_evals ||
      tb.global_algorithm != ta.global_algorithm || tb.local_algorithm != ta.local_algorithm ||
      tb.objective != ta.objective || tb.guarded() != ta.guarded() || tb.bounds != ta.bounds ||
      (ta.guarded() && (tb.guard_cycles != ta.guard_cycles || tb.guard_margin != ta.guard_margin ||
                        tb.guard_ev_factor != ta.guard_ev_factor)))
    fuzz::finding("a plan's [tuner] reads back otherwise");
  if (b.configs.size() != a.configs.size()) fuzz::finding("a plan reads back resized");
  for (std::size_t i = 0; i < a.configs.size(); ++i) {
    const TableConfig &x = a.configs[i], &y = b.configs[i];
    if (config_identity(y) != config_identity(x) || y.tuned != x.tuned || y.table != x.table ||
        y.gains != x.gains || y.scheme != x.scheme || y.timeseries != x.timeseries ||
        y.fitted != x.fitted || (x.network && (y.signal != x.signal || y.fixed_eta != x.fixed_eta)))
      fuzz::finding("row " + std::to_string(i) + " reads back as another configuration");
  }
  return 0;
}
