#include "rct/config/run_identity.hpp"

#include "rct/config/parameters.hpp"

namespace rct {

std::string run_identity(const RunConfig& cfg, const std::string& tuned_key) {
  static const RunConfig defaults;
  const std::unique_ptr<Scheme> scheme = schemes().make(cfg.scheme);
  std::string text;
  const std::vector<ParameterRow<RunConfig>>& rows = parameter_rows();
  const std::vector<ParameterSpec>& specs = parameter_specs();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ParameterRow<RunConfig>& r = rows[i];
    if (r.key == tuned_key || !parameter_applies(specs[i], cfg.scheme, *scheme) || !r.matters(cfg))
      continue;
    const std::string value = r.get(cfg);
    if (value != r.get(defaults)) text += r.key + "=" + value + "\n";
  }
  return text;
}

}  // namespace rct
