// `rct reproduce`'s claims: claims.md and claim_seeds.csv.
#include <cmath>
#include <sstream>

#include "rct/experiment/reproduce.hpp"
#include "rct/experiment/reproduce_writers.hpp"
#include "rct/io/number_text.hpp"
#include "rct/paper/claims.hpp"

namespace rct::reproduce_detail {

// E_p lookup by (gains, scheme, signal) in the tuned results or the paper-eta runs, at claim seed
// `seed` (0: the rows' own). A row without a network has one value for every seed; at the paper's
// eta a network row without a paper eta is passed over, as if missing.
struct Lookup {
  const ExperimentPlan& plan;
  const std::vector<ConfigOutcome>& out;
  bool paper_eta;
  std::size_t seed = 0;
  double ep(const std::string& gains, const std::string& scheme, const std::string& signal) const {
    for (std::size_t i = 0; i < plan.configs.size(); ++i) {
      const TableConfig& c = plan.configs[i];
      if (c.gains != gains || c.scheme != scheme) continue;
      if (c.network && c.signal != signal) continue;
      if (!c.network) return out[i].seed_ep.at(0);
      const std::vector<double>& v = paper_eta ? out[i].seed_ep_paper : out[i].seed_ep;
      if (v.empty()) continue;
      return v.at(seed);
    }
    return std::nan("");
  }
  EpLookup function() const {
    return [this](const std::string& g, const std::string& sc, const std::string& si) {
      return ep(g, sc, si);
    };
  }
};

// E_p of every network row at every claim seed (what claims.md's tallies are judged on).
std::string claim_seeds_csv(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  std::string s = "table,gains,scheme,signal,network_seed,Ep,Ep_paper_eta\n";
  for (std::size_t i = 0; i < plan.configs.size(); ++i) {
    const TableConfig& c = plan.configs[i];
    if (!c.network) continue;
    for (std::size_t k = 0; k < out[i].seed_ep.size(); ++k)
      s += std::to_string(c.table) + "," + c.gains + "," + c.scheme + "," + c.signal + "," +
           std::to_string(c.config.network.seed + k) + "," + fmt(out[i].seed_ep[k]) + "," +
           (k < out[i].seed_ep_paper.size() ? fmt(out[i].seed_ep_paper[k]) : "") + "\n";
  }
  return s;
}

std::string claims_md(const ExperimentPlan& plan, const std::vector<ConfigOutcome>& out) {
  std::ostringstream s;
  const std::string paper_eta =
      plan.paper_eta_scale == 1.0
          ? std::string("the paper's own η")
          : short_number(plan.paper_eta_scale, 3) + " × the paper's η (`paper_eta_scale`)";
  s << "# The paper's claims, judged\n\n"
    << "Each claim is judged on the tuned-η tables (E_p, "
    << to_string(plan.configs.front().config.reading)
    << " reading) by the stated test, and again on our runs at " << paper_eta
    << ". A missing or diverged value fails the test.\n\n";
  if (plan.claim_seeds > 1) {
    const std::size_t n = std::size_t(plan.claim_seeds);
    s << "## Over " << n << " network seeds\n\n"
      << "Every network row run at its network.seed and the " << n - 1
      << " next ones (η retuned at each seed; the rows without a network do not depend on it; "
         "every E_p in claim_seeds.csv); the sections below judge each row's own seed alone.\n\n"
      << "| claim | tuned η | at " << paper_eta << " |\n|---|---|---|\n";
    int k = 0;
    for (const Claim& c : paper_claims()) {
      int pass = 0, pass_p = 0;
      for (std::size_t seed = 0; seed < n; ++seed) {
        pass += c.judge(Lookup{plan, out, false, seed}.function()).first ? 1 : 0;
        pass_p += c.judge(Lookup{plan, out, true, seed}.function()).first ? 1 : 0;
      }
      s << "| " << ++k << ". " << c.statement << " | PASS " << pass << "/" << n << " | PASS "
        << pass_p << "/" << n << " |\n";
    }
    s << "\n";
  }
  const Lookup tuned{plan, out, false}, paper{plan, out, true};
  int k = 0;
  for (const Claim& c : paper_claims()) {
    const auto [ok, figures] = c.judge(tuned.function());
    const auto [ok_p, figures_p] = c.judge(paper.function());
    s << "## " << ++k << ". " << (ok ? "PASS" : "FAIL") << " — " << c.statement << "\n\n"
      << "- Test: " << c.test << "\n- Tuned η: " << figures
      << "\n- At the paper's η: " << (ok_p ? "PASS" : "FAIL") << " ("
      << (ok_p == ok ? "agrees" : "disagrees") << "): " << figures_p << "\n\n";
  }
  return s.str();
}

}  // namespace rct::reproduce_detail
