#include "rct/config/run_identity.hpp"

#include "rct/config/parameters.hpp"

namespace rct {

std::string run_identity(const RunConfig& cfg, const std::string& tuned_key) {
  static const std::vector<std::string> defaults = [] {
    const RunConfig d;
    std::vector<std::string> v;
    for (const ParameterRow<RunConfig>& r : parameter_rows()) v.push_back(r.get(d));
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
