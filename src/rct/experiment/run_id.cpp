#include "rct/experiment/run_id.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>

#include "rct/config/run_identity.hpp"
#include "rct/experiment/tuner_settings.hpp"
#include "rct/experiment/tuning.hpp"
#include "rct/io/number_text.hpp"
#include "rct/schemes/scheme.hpp"

namespace rct {

std::string hex16(std::uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string run_id(const RunConfig& cfg, bool tuned, const TunerParams& tuner) {
  const std::optional<LearningGain> gain = scheme_learning_gain(cfg.scheme);
  if (!gain) tuned = false;
  // Ids v2: only what can change the run, and differs from its default (config/run_identity.hpp),
  // so that a key added at a default that changes nothing keeps every id.
  std::string text = "rct-run-id 2\n" + run_identity(cfg, tuned ? gain->key : "");
  if (tuned) {
    const Log10Interval in = search_interval(tuner, *gain);
    // The tuned gain's own interval, then the search's settings in declared order; only a guarded
    // search adds its guard, and only a linear one its scale, so that other sweeps' ids stay.
    text += "tuned:" + format_double(in.lo) + "," + format_double(in.hi);
    std::string guard;
    for (const TunerSetting& s : tuner_settings()) {
      if (s.role == TunerSetting::Role::kSearch) text += "," + s.row.get(tuner);
      if (s.role == TunerSetting::Role::kGuard)
        guard += (guard.empty() ? "" : ",") + s.row.get(tuner);
    }
    text += "\n";
    if (tuner.guarded()) text += "guard:" + guard + "\n";
    if (tuner.scale != TunerParams{}.scale) text += "scale:" + tuner.scale + "\n";
  }
  return hex16(fnv1a64(text));
}

bool is_run_id(const std::string& s) {
  return s.size() == 16 && std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

}  // namespace rct
