// The converged-level comparison: levels and spreads by hand, the verdict's three
// outcomes, and a reproduction with [converged] whose converged.csv reads back to the runs' own
// cycles at every seed.
#include "rct/metrics/converged_level.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "rct/config/assembly.hpp"
#include "rct/experiment/reproduce.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/io/number_text.hpp"
#include "rct/schemes/lewis_nn.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

const double kNan = std::nan("");

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& f) {
  return parse_csv(read_text_file(f).value_or(""), f.string());
}

// Seed 1's last three cycles 4, 2, 3 (median 3), seed 2's 1, 5, 6 (median 5): level = median(3,
// 5) = 4, spread [1, 6]; the cycles before the last three do not count.
TEST(ConvergedLevel, MedianOfPerSeedMediansAndTheWholeSpread) {
  const ConvergedLevel l = converged_level({{100, 4, 2, 3}, {-50, 1, 5, 6}}, 3);
  EXPECT_EQ(l.level, 4.0);
  EXPECT_EQ(l.lo, 1.0);
  EXPECT_EQ(l.hi, 6.0);
  EXPECT_EQ(l.seeds, 2);
  EXPECT_EQ(l.diverged, 0);
  const ConvergedLevel one = converged_level({{9, 7, 8}}, 2);  // median of 7, 8
  EXPECT_EQ(one.level, 7.5);
}

TEST(ConvergedLevel, ADivergedSeedMakesTheLevelDiverged) {
  const ConvergedLevel l = converged_level({{1, 2, 3}, {1, 2, kNan}, {1, 2, 3}}, 2);
  EXPECT_EQ(l.diverged, 1);
  EXPECT_EQ(l.seeds, 3);
  EXPECT_TRUE(std::isnan(l.level));
  // A NaN before the last n cycles does not count (it cannot happen in a run, but is not read).
  EXPECT_EQ(converged_level({{kNan, 2, 3}}, 2).diverged, 0);
  EXPECT_THROW(converged_level({{1, 2}}, 3), std::invalid_argument);
  EXPECT_THROW(converged_level({{1, 2}}, 0), std::invalid_argument);
}

TEST(ConvergedLevel, AheadOnlyWhenTheWholeSpreadIsBelow) {
  const ConvergedLevel ref{10, 8, 12, 1, 0};
  const Verdict ahead = compare_levels({2, 1, 7.9, 5, 0}, ref);
  EXPECT_EQ(ahead.verdict, "ahead");
  EXPECT_DOUBLE_EQ(ahead.ratio, 0.2);
  EXPECT_EQ(compare_levels({2, 1, 8.1, 5, 0}, ref).verdict, "tie");  // one cycle reaches into it
  EXPECT_EQ(compare_levels({30, 12.5, 40, 1, 0}, ref).verdict, "behind");
  EXPECT_DOUBLE_EQ(compare_levels({30, 12.5, 40, 1, 0}, ref).ratio, 3.0);
  EXPECT_EQ(compare_levels({30, 11, 40, 1, 0}, ref).verdict, "tie");
  EXPECT_EQ(compare_levels({kNan, kNan, kNan, 3, 1}, ref).verdict, "diverged");
  EXPECT_EQ(compare_levels(ref, {kNan, kNan, kNan, 3, 1}).verdict, "diverged");
}

// A short experiment: half-second cycles, four of them, the last two compared; two seeds. B (a
// network) and lewis_nn (random first layer) run at both seeds, uncompensated once. converged.csv
// is the levels of the runs' own cycles; seed 1 of lewis_nn is the run at lewis.seed + 1; B, which
// learns, is ahead of uncompensated by far, and cycles.csv carries E_v beside E_p.
TEST(ConvergedLevel, AReproductionComparesTheLastCyclesOverSeeds) {
  const test::ScratchDir dir("converged_test");
  const auto file = dir / "converged.toml";
  std::ofstream(file) << R"(claim_seeds = 2

[converged]
cycles = 2
reference = "uncompensated"

[base]
"sim.cycles" = 4
"sim.measure_cycle" = 4
"task.period_s" = 0.5

[tuner]
log10_lo = -4.0
log10_hi = -2.0
global_evals = 4
local_evals = 2

[[config]]
table = 1
gains = "high"
scheme = "uncompensated"

[[config]]
table = 1
gains = "high"
scheme = "B"
signal = "v"
eta = "tuned"

[[config]]
table = 1
gains = "high"
scheme = "lewis_nn"
set = { "lewis.gain" = 100 }
)";
  const ExperimentPlan plan = load_plan(file, {});
  EXPECT_FALSE(plan.configs[0].seeded);
  EXPECT_TRUE(plan.configs[1].seeded);
  EXPECT_TRUE(plan.configs[2].seeded);
  const auto out = run_plan(plan, 2, nullptr);
  ASSERT_EQ(out[0].seed_cycle_ep.size(), 1u);
  ASSERT_EQ(out[1].seed_cycle_ep.size(), 2u);
  ASSERT_EQ(out[2].seed_cycle_ep.size(), 2u);
  EXPECT_NE(out[2].seed_cycle_ep[0][3], out[2].seed_cycle_ep[1][3]);

  // lewis_nn at seed offset 1 is the plain run at lewis.seed + 1.
  RunConfig lewis = plan.configs[2].config;
  lewis.block<LewisParams>().seed += 1;
  const RunResult r = run_closed_loop(lewis);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(out[2].seed_cycle_ep[1][k], r.cycle_position[k].reading(lewis.reading));
    EXPECT_EQ(out[2].seed_cycle_ev[1][k], r.cycle_velocity[k].reading(lewis.reading));
  }

  write_reproduction(dir / "out", plan, out, 0.0);
  const auto csv = read_csv(dir / "out" / "converged.csv");
  ASSERT_EQ(csv.size(), 4u);
  const std::vector<std::string> header = csv[0];
  const auto col = [&](const std::string& name) {
    return std::size_t(std::find(header.begin(), header.end(), name) - header.begin());
  };
  for (std::size_t i = 0; i < 3; ++i) {
    const ConvergedLevel ep = converged_level(out[i].seed_cycle_ep, 2);
    const ConvergedLevel ev = converged_level(out[i].seed_cycle_ev, 2);
    const std::vector<std::string>& row = csv[i + 1];
    EXPECT_EQ(row[col("Ep")], format_double(ep.level));
    EXPECT_EQ(row[col("Ep_lo")], format_double(ep.lo));
    EXPECT_EQ(row[col("Ep_hi")], format_double(ep.hi));
    EXPECT_EQ(row[col("Ev")], format_double(ev.level));
    EXPECT_EQ(row[col("first_cycle")], "3");
    EXPECT_EQ(row[col("last_cycle")], "4");
    EXPECT_EQ(row[col("seeds")], i == 0 ? "1" : "2");
  }
  // Level of seed 0 alone for uncompensated: the median of its cycles 3 and 4.
  EXPECT_EQ(csv[1][col("Ep")],
            format_double(0.5 * (out[0].seed_cycle_ep[0][2] + out[0].seed_cycle_ep[0][3])));
  EXPECT_EQ(csv[1][col("Ep_verdict")], "reference");
  EXPECT_EQ(csv[2][col("Ep_verdict")], "ahead");
  EXPECT_LT(std::stod(csv[2][col("Ep_ratio")]), 0.1);

  const auto cycles = read_csv(dir / "out" / "cycles.csv");
  ASSERT_EQ(cycles[0].back(), "Ev");
  EXPECT_EQ(cycles[1][6],
            format_double(out[0].run.cycle_velocity[0].reading(plan.configs[0].config.reading)));
  const auto seeds = read_csv(dir / "out" / "seed_cycles.csv");
  EXPECT_EQ(seeds.size(), 1u + 4u + 2 * 4u + 2 * 4u);
  const std::string md = read_text_file(dir / "out" / "tables.md").value_or("");
  EXPECT_NE(md.find("## Converged level: the last 2 cycles, 2 seeds"), std::string::npos) << md;
  EXPECT_NE(md.find("**ahead**"), std::string::npos) << md;

  // The plan reads back from its own experiment file with the same comparison.
  std::ofstream(dir / "again.toml") << experiment_toml(plan, {}, dir, "");
  const ExperimentPlan again = load_plan(dir / "again.toml", {});
  EXPECT_EQ(again.converged_cycles, 2);
  EXPECT_EQ(again.converged_reference, "uncompensated");
}

}  // namespace
}  // namespace rct
