#include "rct/paper/claims.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rct/io/number_text.hpp"

namespace rct {

namespace {
std::string num(double v) { return short_number(v); }

}  // namespace

// NaN (missing or diverged) fails every comparison, as it should.
const std::vector<Claim>& paper_claims() {
  static const std::vector<Claim> all = {
      // "Far better" as 5x: the paper's own weakest ratio is Scheme C's at low gains, 252.25 /
      // 32.02 = 7.9 (C "fails badly at low gains", claim 3), so the threshold sits below it.
      {"Every NN scheme tracks far better than the uncompensated controller, at both gains.",
       "for g in {high, low}, S in {A, B, C, feedforward}: E_p(unc, g) / E_p(S, g) ≥ 5",
       [](const EpLookup& ep) {
         bool ok = true;
         std::string f;
         for (const char* g : {"high", "low"})
           for (const char* s : {"A", "B", "C", "feedforward"}) {
             const double r = ep(g, "uncompensated", "") / ep(g, s, "v");
             ok = ok && r >= 5;
             f += std::string(g) + " " + s + ": " + num(r) + "; ";
           }
         return std::pair{ok, f};
       }},
      {"Schemes A and B are excellent and comparable (B the best choice for its size).",
       "for g in {high, low}: max(E_p(A), E_p(B)) / min(E_p(A), E_p(B)) ≤ 3",
       [](const EpLookup& ep) {
         bool ok = true;
         std::string f;
         for (const char* g : {"high", "low"}) {
           const double a = ep(g, "A", "v"), b = ep(g, "B", "v");
           // Not max(a, b) / min(a, b): std::max and std::min return their first argument when
           // the second is NaN, so a diverged B would give a / a = 1 and pass.
           const double r = std::max(a / b, b / a);
           ok = ok && r <= 3;
           f += std::string(g) + ": A " + num(a) + ", B " + num(b) + ", ratio " + num(r) + "; ";
         }
         return std::pair{ok, f};
       }},
      {"Scheme C is about 10x worse than A/B at high gains, and fails badly at low gains.",
       "E_p(C)/E_p(B) ≥ 5 at high gains and ≥ 100 at low gains",
       [](const EpLookup& ep) {
         const double rh = ep("high", "C", "v") / ep("high", "B", "v");
         const double rl = ep("low", "C", "v") / ep("low", "B", "v");
         return std::pair{rh >= 5 && rl >= 100, "C/B high " + num(rh) + ", low " + num(rl)};
       }},
      {"RCT (Scheme A) beats the torque-level feedforward scheme, more so at low gains.",
       "E_p(ff)/E_p(A) ≥ 2 at both gains, and larger at low than at high gains",
       [](const EpLookup& ep) {
         const double rh = ep("high", "feedforward", "v") / ep("high", "A", "v");
         const double rl = ep("low", "feedforward", "v") / ep("low", "A", "v");
         return std::pair{rh >= 2 && rl >= 2 && rl > rh,
                          "ff/A high " + num(rh) + ", low " + num(rl)};
       }},
      {"A and B keep their accuracy when the gains drop (robust to gain variation).",
       "for S in {A, B}: E_p(S, low)/E_p(S, high) ≤ 0.2 · E_p(unc, low)/E_p(unc, high)",
       [](const EpLookup& ep) {
         const double ru = ep("low", "uncompensated", "") / ep("high", "uncompensated", "");
         const double ra = ep("low", "A", "v") / ep("high", "A", "v");
         const double rb = ep("low", "B", "v") / ep("high", "B", "v");
         return std::pair{
             ra <= 0.2 * ru && rb <= 0.2 * ru,
             "low/high: A " + num(ra) + ", B " + num(rb) + ", uncompensated " + num(ru)};
       }},
      {"For Scheme B, training signal v beats vPD, which beats vP, at both gains.",
       "for g in {high, low}: E_p(B, v) < E_p(B, vPD) < E_p(B, vP)",
       [](const EpLookup& ep) {
         bool ok = true;
         std::string f;
         for (const char* g : {"high", "low"}) {
           const double v = ep(g, "B", "v"), pd = ep(g, "B", "vPD"), p = ep(g, "B", "vP");
           ok = ok && v < pd && pd < p;
           f += std::string(g) + ": v " + num(v) + ", vPD " + num(pd) + ", vP " + num(p) + "; ";
         }
         return std::pair{ok, f};
       }},
  };
  return all;
}

}  // namespace rct
