// The CSV text the project reads and writes (io/csv_text.hpp): quoted cells with commas and
// quotes, an unterminated quote refused, and lines written back to the cells they were read from.
#include "rct/io/csv_text.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace rct {
namespace {

TEST(CsvText, ReadsQuotedCellsWithCommasAndQuotes) {
  const auto rows = parse_csv("a,b,c\n1,\"0.8,0.8\",\"say \"\"hi\"\"\"\n2,,x", "t.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][1], "0.8,0.8");
  EXPECT_EQ(rows[1][2], "say \"hi\"");
  EXPECT_EQ(rows[2], (std::vector<std::string>{"2", "", "x"}));
  EXPECT_THROW(parse_csv("a\n\"open\n", "t.csv"), std::runtime_error);
}

TEST(CsvText, ALineReadsBackToItsCells) {
  const std::vector<std::string> cells{"plain", "", "0.8,0.8", "say \"hi\"", "two\nlines", "end"};
  const std::string line = csv_line(cells);
  EXPECT_EQ(line, "plain,,\"0.8,0.8\",\"say \"\"hi\"\"\",\"two\nlines\",end\n");
  const auto rows = parse_csv(line, "t.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0], cells);
}

}  // namespace
}  // namespace rct
