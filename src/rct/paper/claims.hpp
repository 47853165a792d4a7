// The paper's six claims (SPEC.md, end), each as a test on E_p cells. One definition serves the
// reproduction (results/claims.md) and the studies' report (PASS fractions over seeds and
// conditions).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace rct {

/// E_p of a cell: gains "high" or "low", scheme, training signal (ignored for schemes without a
/// network: pass ""). NaN when the cell diverged or is missing; NaN fails every test.
using EpLookup = std::function<double(const std::string& gains, const std::string& scheme,
                                      const std::string& signal)>;

struct Claim {
  std::string statement;  ///< the paper's claim, in words
  std::string test;       ///< the test, as a formula
  /// PASS or FAIL, and the figures it was judged on.
  std::function<std::pair<bool, std::string>(const EpLookup&)> judge;
};

const std::vector<Claim>& paper_claims();

}  // namespace rct
