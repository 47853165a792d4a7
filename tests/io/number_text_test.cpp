// Numbers as the project writes them: the shortest text that reads back to the same double, in
// every committed result file; run.json through a JSON library, control characters included.
#include "rct/io/number_text.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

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
    // A calibration's run journal (.runs-journal.csv) is kept beside its results to resume, but is
    // not committed (.gitignore): its first column is a hex run id without a header.
    if (entry.path().filename().string().front() == '.') continue;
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

}  // namespace
}  // namespace rct
