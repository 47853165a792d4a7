// Numbers as the project writes them: the shortest text that reads back to the same double, in
// every committed result file; run.json through a JSON library, control characters included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "rct/experiment/reproduce.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/csv_text.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

TEST(FormatDouble, IsTheShortestTextThatReadsBackToTheSameBits) {
  EXPECT_EQ(format_double(0.15), "0.15");
  EXPECT_EQ(format_double(0.8), "0.8");
  EXPECT_EQ(format_double(1e-3), "0.001");
  EXPECT_EQ(format_double(625.0), "625");
  EXPECT_EQ(format_double(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_double(std::nan("")), "nan");
  EXPECT_EQ(format_double(-INFINITY), "-inf");
  std::mt19937_64 rng(7);
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string s = format_double(v);
    const double back = std::strtod(s.c_str(), nullptr);
    ASSERT_EQ(std::memcmp(&back, &v, sizeof v), 0) << s;
    ASSERT_LE(s.size(), 24u);
  }
}

// Every numeric cell of every committed CSV is in that form: it reads back to a double whose
// shortest text is the cell itself (nothing but the formatting changed when they were rewritten).
TEST(FormatDouble, EveryCommittedResultIsShortestAndRoundTrips) {
  const std::filesystem::path results = std::filesystem::path(RCT_SOURCE_DIR) / "results";
  ASSERT_TRUE(std::filesystem::exists(results));
  long numbers = 0, files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(results)) {
    if (entry.path().extension() != ".csv") continue;
    ++files;
    const auto text = read_text_file(entry.path());
    ASSERT_TRUE(text) << entry.path();
    const auto rows = parse_csv(*text, entry.path().string());
    // Run ids are hex hashes, some of which read as numbers ("6475481739462e55"): not numbers.
    const std::size_t id_column =
        rows.empty()
            ? std::string::npos
            : std::size_t(std::find(rows[0].begin(), rows[0].end(), "id") - rows[0].begin());
    for (const auto& row : rows)
      for (std::size_t col = 0; col < row.size(); ++col) {
        if (col == id_column) continue;
        const std::string& cell = row[col];
        // A cell may hold "a,b,c" (a three-vector parameter).
        std::size_t start = 0;
        while (start <= cell.size()) {
          const std::size_t end = std::min(cell.find(',', start), cell.size());
          const std::string item = cell.substr(start, end - start);
          start = end + 1;
          char* stop = nullptr;
          const double v = std::strtod(item.c_str(), &stop);
          if (item.empty() || stop != item.c_str() + item.size() || !std::isfinite(v)) continue;
          if (item.find_first_of(".eE") == std::string::npos) continue;  // whole numbers, ids
          ++numbers;
          ASSERT_EQ(format_double(v), item) << entry.path() << ": " << cell;
        }
      }
  }
  EXPECT_GT(files, 20);
  EXPECT_GT(numbers, 10000);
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

}  // namespace
}  // namespace rct
