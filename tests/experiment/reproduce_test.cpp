// The reproduction (experiment/reproduce.hpp): a shortened run against its golden CSV, job-count
// independence, the tables' fitted marks and closeness, paper_eta_scale, claim seeds and their
// tallies, and run.json.
#include "rct/experiment/reproduce.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rct/experiment/tuning.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

// Golden output (the SUNDIALS examples' habit): a shortened reproduction against the CSV it
// produced when it was checked in. Text cells must match exactly; numbers to 1e-6 relative, which
// admits last-bit differences of another libm amplified by online learning, but not a change of
// model, controller, learning rule, tuner or measures.
TEST(Reproduce, ShortenedRunMatchesItsGoldenCsv) {
  const std::filesystem::path data(RCT_TEST_DATA_DIR);
  const ExperimentPlan plan = load_plan(data / "short_reproduce.toml", {});
  const test::ScratchDir out("golden_test");
  write_reproduction(out, plan, run_plan(plan, 2, nullptr), 0.0);
  // The uncompensated row asks for its time series: one cycle (4000 samples and the final one)
  // every kTimeseriesStride samples, and a header.
  const auto series = read_csv(out / "timeseries" / "table1_uncompensated.csv");
  ASSERT_EQ(series.size(), 1u + 4001 / kTimeseriesStride + 1);
  EXPECT_EQ(series[0][0], "t");
  EXPECT_EQ(std::stod(series[2][0]), kTimeseriesStride * 1e-3);
  EXPECT_FALSE(std::filesystem::exists(out / "timeseries" / "table1_B_v.csv"));
  // tuned_gains.csv: the one tuned row (B), its gain equal to table1.csv's, the edge above it.
  const auto gains = read_csv(out / "tuned_gains.csv");
  ASSERT_EQ(gains.size(), 2u);
  EXPECT_EQ(gains[0][0], "table");
  EXPECT_EQ(gains[1][2], "B");
  EXPECT_EQ(gains[1][4], "learning.eta");
  const double gain = std::stod(gains[1][5]), edge = std::stod(gains[1][6]);
  ASSERT_TRUE(std::isfinite(edge));  // the search's grid reaches the diverging side (3.2e-3)
  EXPECT_GT(edge, gain);
  EXPECT_EQ(gains[1][7], "diverged");  // no guard here: only divergence within the run
  EXPECT_NEAR(std::stod(gains[1][8]), std::log10(edge / gain), 1e-12);
  const auto got = read_csv(out / "table1.csv");
  const auto want = read_csv(data / "short_reproduce_golden.csv");
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t r = 0; r < want.size(); ++r) {
    ASSERT_EQ(got[r].size(), want[r].size()) << "row " << r;
    for (std::size_t c = 0; c < want[r].size(); ++c) {
      const std::string& w = want[r][c];
      char* end = nullptr;
      const double wv = std::strtod(w.c_str(), &end);
      if (r > 0 && !w.empty() && end == w.c_str() + w.size() && std::isfinite(wv)) {
        const double gv = std::stod(got[r][c]);
        EXPECT_NEAR(gv, wv, 1e-6 * std::abs(wv)) << want[0][c] << ", row " << r;
      } else {
        EXPECT_EQ(got[r][c], w) << want[0][c] << ", row " << r;
      }
    }
  }
}

TEST(Reproduce, JobCountDoesNotChangeResults) {
  const ExperimentPlan plan =
      load_plan(std::filesystem::path(RCT_TEST_DATA_DIR) / "short_reproduce.toml", {});
  const auto a = run_plan(plan, 1, nullptr), b = run_plan(plan, 2, nullptr);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].run.metrics.position.sum_squared(), b[i].run.metrics.position.sum_squared());
    EXPECT_TRUE(a[i].gain_used == b[i].gain_used ||
                (std::isnan(a[i].gain_used) && std::isnan(b[i].gain_used)));
  }
}

// A calibrated plan's tables say per row which measures were fitted, and the closeness section
// gives the median |log10(ours / paper)| of each row group (one row each here: its own ratio).
TEST(Reproduce, TablesMarkFittedRowsAndSayHowCloseTheyAre) {
  ExperimentPlan plan =
      load_plan(std::filesystem::path(RCT_TEST_DATA_DIR) / "short_reproduce.toml", {});
  plan.configs[1].fitted = {"Ep", "Ec"};
  const auto outcomes = run_plan(plan, 2, nullptr);
  const test::ScratchDir out("fitted_marks_test");
  write_reproduction(out, plan, outcomes, 0.0);
  const std::string md = read_text_file(out / "tables.md").value_or("");
  EXPECT_NE(md.find("| fitted: Ep, Ec |"), std::string::npos) << md;
  EXPECT_NE(md.find("| predicted |"), std::string::npos);
  const double unc_ep = measure(plan.configs[1].config, outcomes[1].run, "Ep");
  const double unc_ec = measure(plan.configs[1].config, outcomes[1].run, "Ec");
  const double unc_ev = measure(plan.configs[1].config, outcomes[1].run, "Ev");
  // Paper: E_p 0.9412, E_v 1.6467, E_c 0.2495 (Table 1, uncompensated); no network: the same at
  // tuned and at the paper's eta.
  const auto d = [](double ours, double paper) {
    const std::string t = short_number(std::abs(std::log10(ours / paper)), 2);
    return t + " | " + t + " | ";
  };
  std::string want =
      "| uncompensated | fitted | 1 | " + d(unc_ep, 0.9412) + d(unc_ev, 1.6467) + d(unc_ec, 0.2495);
  want.pop_back();
  EXPECT_NE(md.find(want), std::string::npos) << want << "\n" << md;
  EXPECT_NE(md.find("| A, B (Tables 1–2) | held out | 1 |"), std::string::npos);
  // The pooled line of the held-out network rows: B's three measures, none diverged.
  const struct {
    double ep, ev, ec;
  } b{measure(plan.configs[0].config, outcomes[0].run, "Ep"),
      measure(plan.configs[0].config, outcomes[0].run, "Ev"),
      measure(plan.configs[0].config, outcomes[0].run, "Ec")};
  std::vector<double> pooled = {std::abs(std::log10(b.ep / 0.00028)),
                                std::abs(std::log10(b.ev / 1.10915)),
                                std::abs(std::log10(b.ec / 0.000055))};
  std::sort(pooled.begin(), pooled.end());
  ASSERT_FALSE(outcomes[0].run.diverged);
  EXPECT_NE(md.find("| held out | 1 | " + short_number(pooled[1], 2) + " | 0 | 1 | "),
            std::string::npos)
      << md;

  // Without marks: one line per group, no cell column.
  plan.configs[1].fitted.clear();
  write_reproduction(out, plan, outcomes, 0.0);
  const std::string plain = read_text_file(out / "tables.md").value_or("");
  EXPECT_EQ(plain.find("predicted"), std::string::npos);
  EXPECT_NE(plain.find("| uncompensated | all | 1 |"), std::string::npos);
  std::filesystem::remove_all(out);
}

// Runs "at the paper's eta" use paper_eta_scale times it: B's paper eta is 2e-4 (Table 1).
TEST(Reproduce, PaperEtaScaleMultipliesThePaperEta) {
  ExperimentPlan plan =
      load_plan(std::filesystem::path(RCT_TEST_DATA_DIR) / "short_reproduce.toml", {});
  plan.paper_eta_scale = 0.25;
  const auto outcomes = run_plan(plan, 2, nullptr);
  ASSERT_TRUE(outcomes[0].paper_eta_run.has_value());
  RunConfig cfg = plan.configs[0].config;
  cfg.eta = 0.25 * 2e-4;
  cfg.alpha = 0.9;
  const RunResult direct = run_closed_loop(cfg);
  EXPECT_EQ(outcomes[0].paper_eta_run->metrics.position.sum_squared(),
            direct.metrics.position.sum_squared());
  cfg.eta = 2e-4;  // and not the paper's own
  EXPECT_NE(outcomes[0].paper_eta_run->metrics.position.sum_squared(),
            run_closed_loop(cfg).metrics.position.sum_squared());
  const test::ScratchDir out("eta_scale_test");
  write_reproduction(out, plan, outcomes, 0.0);
  const auto paper_eta = read_csv(out / "paper_eta.csv");
  ASSERT_GE(paper_eta.size(), 2u);
  EXPECT_EQ(paper_eta[1][6], format_double(0.25 * 2e-4));  // the eta run
  EXPECT_EQ(paper_eta[1][12], format_double(2e-4));        // the paper's
  EXPECT_NE(read_text_file(out / "claims.md").value_or("").find("0.25 × the paper's η"),
            std::string::npos);
  std::filesystem::remove_all(out);
}

// claim_seeds = 3: every network row also runs at network seeds +1 and +2 (tuned again), each the
// same as a plan whose rows start at that seed; a row without a network runs once. The claims are
// tallied over the seeds, whatever the job count.
TEST(Reproduce, ClaimSeedsRerunNetworkRowsAtTheNextSeeds) {
  const auto file = std::filesystem::path(RCT_TEST_DATA_DIR) / "short_reproduce.toml";
  ExperimentPlan plan = load_plan(file, {});
  plan.claim_seeds = 3;
  const auto a = run_plan(plan, 1, nullptr), b = run_plan(plan, 2, nullptr);
  ASSERT_EQ(a[0].seed_ep.size(), 3u);
  ASSERT_EQ(a[0].seed_ep_paper.size(), 3u);
  EXPECT_EQ(a[1].seed_ep.size(), 1u);
  // Seed 0 is the plain reproduction's outcome, time series and tuned eta included.
  const auto one = run_plan(load_plan(file, {}), 2, nullptr);
  EXPECT_EQ(a[0].run.metrics.position.sum_squared(), one[0].run.metrics.position.sum_squared());
  EXPECT_EQ(a[0].gain_used, one[0].gain_used);
  EXPECT_EQ(a[1].timeseries_csv, one[1].timeseries_csv);
  EXPECT_FALSE(a[1].timeseries_csv.empty());
  EXPECT_EQ(a[0].seed_ep[0], measure(plan.configs[0].config, one[0].run, "Ep"));
  const ExperimentPlan third = load_plan(file, {{"network.seed", "3", "test"}});
  const auto c = run_plan(third, 2, nullptr);
  EXPECT_EQ(a[0].seed_ep[2], measure(third.configs[0].config, c[0].run, "Ep"));
  EXPECT_EQ(a[0].seed_ep_paper[2], measure(third.configs[0].config, *c[0].paper_eta_run, "Ep"));
  EXPECT_NE(a[0].seed_ep[1], a[0].seed_ep[2]);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(a[0].seed_ep[k], b[0].seed_ep[k]);
    EXPECT_EQ(a[0].seed_ep_paper[k], b[0].seed_ep_paper[k]);
  }
  const test::ScratchDir out("claim_seeds_test");
  write_reproduction(out, plan, a, 0.0);
  const std::string md = read_text_file(out / "claims.md").value_or("");
  EXPECT_NE(md.find("## Over 3 network seeds"), std::string::npos) << md;
  const auto csv = read_csv(out / "claim_seeds.csv");
  ASSERT_EQ(csv.size(), 4u);  // header and B/v at seeds 1, 2, 3
  EXPECT_EQ(csv[3][4], "3");
  EXPECT_EQ(csv[3][5], format_double(a[0].seed_ep[2]));
  std::filesystem::remove_all(out);
}

// The tallies count the seeds at which a claim holds, at tuned and at the paper's eta: claim 2
// (max/min of A and B ≤ 3 at both gains) on E_p values set by hand over the paper's rows.
TEST(Reproduce, ClaimTalliesCountTheSeedsAtWhichAClaimHolds) {
  ExperimentPlan plan =
      load_plan(std::filesystem::path(RCT_SOURCE_DIR) / "experiments" / "paper.toml", {});
  plan.claim_seeds = 3;
  std::vector<ConfigOutcome> out(plan.configs.size());
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    ConfigOutcome& o = out[i];
    if (!c.network) {
      o.seed_ep = {1.0};
      continue;
    }
    o.gain_used = 1e-3;
    o.seed_ep = {1e-3, 1e-3, 1e-3};
    o.seed_ep_paper = {1e-3, 1e-3, 1e-3};
    o.paper_eta_run = RunResult{};
    if (c.scheme == "A" && c.gains == "low") {
      o.seed_ep = {2e-3, 4e-3, 2e-3};        // ratio 2, 4, 2: holds at seeds 1 and 3
      o.seed_ep_paper = {4e-3, 2e-3, 4e-3};  // holds at seed 2 only
    }
  }
  const test::ScratchDir dir("claim_tally_test");
  write_reproduction(dir, plan, out, 0.0);
  const std::string md = read_text_file(dir / "claims.md").value_or("");
  EXPECT_NE(md.find("| 2. Schemes A and B are excellent and comparable (B the best choice for its "
                    "size). | PASS 2/3 | PASS 1/3 |"),
            std::string::npos)
      << md;
  // Claim 6 needs v < vPD < vP: equal values fail it at every seed.
  EXPECT_NE(md.find("at both gains. | PASS 0/3 | PASS 0/3 |"), std::string::npos) << md;
  // The first seed's detailed verdict agrees with its tally entry.
  EXPECT_NE(md.find("## 2. PASS — Schemes A and B"), std::string::npos) << md;
  std::filesystem::remove_all(dir);
}

TEST(RunJson, IsValidJsonWithTypedValuesWhateverTheStrings) {
  ExperimentPlan plan =
      load_plan(std::filesystem::path(RCT_TEST_DATA_DIR) / "short_reproduce.toml", {});
  plan.configs.resize(1);
  plan.configs[0].tuned = false;
  plan.configs[0].config.eta = 2e-4;
  plan.source = std::string("odd\x01name\t\"quoted\"\\.toml");
  std::vector<ConfigOutcome> out(1);
  out[0].gain_used = 2e-4;
  const test::ScratchDir dir("run_json_test");
  write_reproduction(dir, plan, out, 1.5);
  const nlohmann::json j = nlohmann::json::parse(read_text_file(dir / "run.json").value());
  EXPECT_EQ(j["experiment"], plan.source);
  EXPECT_EQ(j["wall_s"], 1.5);
  const auto& p = j["configurations"][0]["parameters"];
  EXPECT_EQ(p["learning.eta"], 2e-4);
  EXPECT_EQ(p["sim.cycles"], 1);
  EXPECT_EQ(p["model.friction"], true);
  EXPECT_EQ(p["task.centre_m"], nlohmann::json::array({0.5, 0.15, 0.1}));
  EXPECT_EQ(p["integrator.method"], "adams");
  std::filesystem::remove_all(dir);
}

// A row at a gain given as a word (pid.ki = auto, not tuned) writes that word where the gain goes
// (run.json, the table's gain column, tables.md): a failed read of it once wrote K_I = 0, a run
// that run.json would then have rerun as another.
TEST(RunJson, AGainGivenAsAWordIsWrittenAsThatWord) {
  const test::ScratchDir dir("run_json_word_gain");
  std::ofstream(dir / "plan.toml") << "[[config]]\ntable = 1\ngains = \"high\"\nscheme = \"pid\"\n";
  const ExperimentPlan plan = load_plan(dir / "plan.toml", {});
  ASSERT_TRUE(plan.configs[0].learning_gain);
  ASSERT_FALSE(plan.configs[0].tuned);
  std::vector<ConfigOutcome> out(1);
  out[0].gain_used = gain_value(plan.configs[0].config, *plan.configs[0].learning_gain);
  EXPECT_TRUE(std::isnan(out[0].gain_used));
  write_reproduction(dir / "out", plan, out, 1.0);
  const nlohmann::json j = nlohmann::json::parse(read_text_file(dir / "out" / "run.json").value());
  EXPECT_EQ(j["configurations"][0]["parameters"]["pid.ki"], "auto");
  const auto rows = read_csv(dir / "out" / "table1.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].back(), "auto");
  EXPECT_EQ(rows[1][rows[1].size() - 2], "pid.ki");
  EXPECT_NE(read_text_file(dir / "out" / "tables.md").value().find("K_I = auto"),
            std::string::npos);
}

}  // namespace
}  // namespace rct
