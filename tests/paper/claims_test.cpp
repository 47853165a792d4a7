// The paper's six claims as predicates (claims.hpp), each judged on made-up E_p tables just inside
// and just outside its stated threshold, and on the paper's own Table 1-3 values.
#include "rct/paper/claims.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include "rct/experiment/reproduce.hpp"

namespace rct {
namespace {

using Cell = std::tuple<std::string, std::string, std::string>;  // gains, scheme, signal
using Table = std::map<Cell, double>;

// A table every claim passes, with room on every test.
Table passing() {
  return {{{"high", "uncompensated", ""}, 1.0},
          {{"low", "uncompensated", ""}, 100.0},
          {{"high", "A", "v"}, 1e-3},
          {{"high", "B", "v"}, 1e-3},
          {{"high", "C", "v"}, 1e-2},
          {{"high", "feedforward", "v"}, 1e-2},
          {{"low", "A", "v"}, 2e-3},
          {{"low", "B", "v"}, 2e-3},
          {{"low", "C", "v"}, 1.0},
          {{"low", "feedforward", "v"}, 5e-2},
          {{"high", "B", "vPD"}, 1e-2},
          {{"high", "B", "vP"}, 1e-1},
          {{"low", "B", "vPD"}, 2e-2},
          {{"low", "B", "vP"}, 2e-1}};
}

bool judge(int claim, const Table& t) {
  const EpLookup ep = [&](const std::string& g, const std::string& s, const std::string& sig) {
    const auto it = t.find({g, s, s == "uncompensated" ? "" : sig});
    return it == t.end() ? std::nan("") : it->second;
  };
  return paper_claims().at(std::size_t(claim - 1)).judge(ep).first;
}

TEST(Claims, TheBaseTablePassesEveryClaim) {
  ASSERT_EQ(paper_claims().size(), 6u);
  for (int c = 1; c <= 6; ++c) EXPECT_TRUE(judge(c, passing())) << "claim " << c;
}

// One cell moved to 1% inside and 1% outside a claim's threshold (or onto a strict inequality's
// boundary): the verdict must follow.
struct Edge {
  const char* name;
  int claim;
  Cell cell;
  double inside, outside;
};

class ClaimEdges : public ::testing::TestWithParam<Edge> {};

TEST_P(ClaimEdges, PassJustInsideAndFailJustOutside) {
  const Edge& e = GetParam();
  Table t = passing();
  t[e.cell] = e.inside;
  EXPECT_TRUE(judge(e.claim, t)) << e.name << " at " << e.inside;
  t[e.cell] = e.outside;
  EXPECT_FALSE(judge(e.claim, t)) << e.name << " at " << e.outside;
}

INSTANTIATE_TEST_SUITE_P(
    Thresholds, ClaimEdges,
    ::testing::Values(
        // 1: E_p(unc)/E_p(S) >= 5 at both gains (unc 1 at high gains, 100 at low).
        Edge{"c1_high_C", 1, {"high", "C", "v"}, 0.198, 0.202},
        Edge{"c1_low_ff", 1, {"low", "feedforward", "v"}, 19.8, 20.2},
        // 2: max/min of A and B <= 3 at both gains (B 1e-3 at high, 2e-3 at low).
        Edge{"c2_high_A", 2, {"high", "A", "v"}, 2.97e-3, 3.03e-3},
        Edge{"c2_low_B_below", 2, {"low", "B", "v"}, 2e-3 / 2.97, 2e-3 / 3.03},
        // 3: C/B >= 5 at high gains, >= 100 at low gains.
        Edge{"c3_high", 3, {"high", "C", "v"}, 5.05e-3, 4.95e-3},
        Edge{"c3_low", 3, {"low", "C", "v"}, 0.202, 0.198},
        // 4: ff/A >= 2 at both gains and larger at low gains (10 at high gains: low must exceed
        // it).
        Edge{"c4_high_ratio", 4, {"high", "feedforward", "v"}, 2.02e-3, 1.98e-3},
        Edge{"c4_low_exceeds_high", 4, {"low", "feedforward", "v"}, 2.02e-2, 1.98e-2},
        // 5: low/high of A and B <= 0.2 x that of unc (100: the limit is 20; A high is 1e-3).
        Edge{"c5_A", 5, {"low", "A", "v"}, 19.8e-3, 20.2e-3},
        Edge{"c5_unc", 5, {"low", "uncompensated", ""}, 10.1, 9.9},
        // 6: v < vPD < vP for B at both gains (strict: equal fails).
        Edge{"c6_high_vPD", 6, {"high", "B", "vPD"}, 1.01e-3, 1e-3},
        Edge{"c6_low_vP", 6, {"low", "B", "vP"}, 2.02e-2, 2e-2}),
    [](const auto& info) { return std::string(info.param.name); });

// A missing or diverged (NaN) cell fails every claim that reads it: for each claim, each cell it
// asks for, set to NaN and then removed, one at a time.
TEST(Claims, AMissingCellFailsTheClaimsThatReadIt) {
  for (int c = 1; c <= 6; ++c) {
    std::set<Cell> read;
    const EpLookup spy = [&](const std::string& g, const std::string& s, const std::string& sig) {
      const Cell cell{g, s, s == "uncompensated" ? "" : sig};
      read.insert(cell);
      return passing().at(cell);
    };
    paper_claims().at(std::size_t(c - 1)).judge(spy);
    EXPECT_GE(read.size(), 2u) << "claim " << c;
    for (const Cell& cell : read) {
      Table t = passing();
      t[cell] = std::nan("");
      EXPECT_FALSE(judge(c, t)) << "claim " << c << " with " << std::get<0>(cell) << " "
                                << std::get<1>(cell) << " " << std::get<2>(cell) << " diverged";
      t.erase(cell);
      EXPECT_FALSE(judge(c, t)) << "claim " << c << " without " << std::get<0>(cell) << " "
                                << std::get<1>(cell) << " " << std::get<2>(cell);
    }
  }
  Table t = passing();  // a cell a claim does not read leaves it alone
  t.erase({"low", "B", "vP"});
  EXPECT_TRUE(judge(2, t));
}

// The paper's own values (experiments/paper_tables.csv, Jung & Hsia Tables 1-3) pass every claim,
// each with the margin docs/reproduction.md states (Claims on the paper's own values): the
// threshold of a claim must not fail the paper it judges. Claim 1's weakest cell is Scheme C at
// low gains, 252.25/32.02 = 7.9 below uncompensated (claim 3: C "fails badly at low gains"); its
// 5x leaves the paper a factor 1.6.
TEST(Claims, ThePapersOwnValuesPassEveryClaim) {
  const auto paper =
      read_paper_values(std::filesystem::path(RCT_SOURCE_DIR) / "experiments" / "paper_tables.csv");
  const auto cell = [&](const std::string& g, const std::string& s, const std::string& sig) {
    const std::string signal = s == "uncompensated" ? "" : sig;
    // Table 3 holds the signals; the schemes' v rows are Tables 1 (high) and 2 (low).
    const int table = sig != "v" && s == "B" ? 3 : g == "high" ? 1 : 2;
    const auto it = paper.find(paper_key(table, g, s, signal));
    return it == paper.end() ? std::nan("") : it->second.ep;
  };
  const EpLookup ep = cell;
  const std::vector<Claim>& claims = paper_claims();
  for (std::size_t c = 0; c < claims.size(); ++c)
    EXPECT_TRUE(claims[c].judge(ep).first)
        << "claim " << c + 1 << ": " << claims[c].judge(ep).second;
  // The margins docs/reproduction.md states, from the transcribed values.
  double weakest = INFINITY;
  for (const char* g : {"high", "low"})
    for (const char* s : {"A", "B", "C", "feedforward"})
      weakest = std::min(weakest, cell(g, "uncompensated", "") / cell(g, s, "v"));
  EXPECT_NEAR(weakest, 252.2535 / 32.0186, 1e-12);  // C at low gains: 7.88, against 5
  // Claim 2: A and B within 3x (1.54 high, 1.08 low).
  EXPECT_NEAR(cell("high", "A", "v") / cell("high", "B", "v"), 1.536, 1e-3);
  EXPECT_NEAR(cell("low", "B", "v") / cell("low", "A", "v"), 1.080, 1e-3);
  // Claim 3: C/B at least 5 high, 100 low.
  EXPECT_NEAR(cell("high", "C", "v") / cell("high", "B", "v"), 15.57, 1e-2);
  EXPECT_NEAR(cell("low", "C", "v") / cell("low", "B", "v"), 4815, 1);
  // Claim 4: ff/A at least 2, larger at low gains (by 6.0x).
  const double ff_high = cell("high", "feedforward", "v") / cell("high", "A", "v");
  const double ff_low = cell("low", "feedforward", "v") / cell("low", "A", "v");
  EXPECT_NEAR(ff_high, 19.12, 1e-2);
  EXPECT_NEAR(ff_low, 114.8, 0.1);
  EXPECT_NEAR(ff_low / ff_high, 6.006, 1e-3);
  // Claim 5: low/high of A and B at most 0.2 x uncompensated's 268 = 53.6.
  const double unc = cell("low", "uncompensated", "") / cell("high", "uncompensated", "");
  EXPECT_NEAR(0.2 * unc, 53.60, 1e-2);
  EXPECT_NEAR(cell("low", "A", "v") / cell("high", "A", "v"), 14.31, 1e-2);
  EXPECT_NEAR(cell("low", "B", "v") / cell("high", "B", "v"), 23.75, 1e-2);  // 2.3x inside it
  // Claim 6: v < vPD < vP, the closest step v to vPD at low gains (2.0x).
  EXPECT_NEAR(cell("high", "B", "vPD") / cell("high", "B", "v"), 21.75, 1e-2);
  EXPECT_NEAR(cell("high", "B", "vP") / cell("high", "B", "vPD"), 10.13, 1e-2);
  EXPECT_NEAR(cell("low", "B", "vPD") / cell("low", "B", "v"), 1.988, 1e-3);
  EXPECT_NEAR(cell("low", "B", "vP") / cell("low", "B", "vPD"), 5765, 1);
}

}  // namespace
}  // namespace rct
