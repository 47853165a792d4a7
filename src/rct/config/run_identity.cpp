#include "rct/config/run_identity.hpp"

#include "rct/config/parameters.hpp"

namespace rct {

// A run at the new default carries the key; one at the old value keeps its id, and no finished
// row is reused for a run it is not. The baselines' gains moved to their tuned values.
const std::map<std::string, std::string>& moved_defaults() {
  static const std::map<std::string, std::string> m = {
      {"pid.ki", "100"}, {"adaptive.gamma", "0.001"}, {"lewis.gain", "10"}, {"ilc.gain", "0.1"}};
  return m;
}

std::string run_identity(const RunConfig& cfg, const std::string& tuned_key) {
  static const std::vector<std::string> defaults = [] {
    const RunConfig d;
    std::vector<std::string> v;
    for (const ParameterRow<RunConfig>& r : parameter_rows()) {
      const auto earlier = moved_defaults().find(r.key);
      v.push_back(earlier == moved_defaults().end() ? r.get(d) : earlier->second);
    }
    return v;
  }();
  const std::unique_ptr<Scheme> scheme = schemes().make(cfg.scheme);
  std::string text;
  const std::vector<ParameterRow<RunConfig>>& rows = parameter_rows();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ParameterRow<RunConfig>& r = rows[i];
    if (r.key == tuned_key || !parameter_applies(r.key, r.scope, cfg.scheme, *scheme) ||
        !r.matters(cfg))
      continue;
    const std::string value = r.get(cfg);
    if (value != defaults[i]) text += r.key + "=" + value + "\n";
  }
  return text;
}

}  // namespace rct
