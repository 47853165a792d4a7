#include "rct/schemes/scheme.hpp"

namespace rct {

const char* to_string(OutputError e) { return e == OutputError::kRaw ? "raw" : "gradient"; }

OutputError parse_output_error(const std::string& s) {
  if (s == "raw") return OutputError::kRaw;
  if (s == "gradient") return OutputError::kGradient;
  throw std::invalid_argument("output error '" + s + "' is not one of: raw, gradient");
}

SchemeRegistry& schemes() {
  static SchemeRegistry registry("scheme");
  return registry;
}

bool scheme_has_network(const std::string& name) {
  return schemes().make(name)->output_count() > 0;
}

}  // namespace rct
