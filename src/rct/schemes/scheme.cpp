#include "rct/schemes/scheme.hpp"

#include "rct/schemes/network_compensator.hpp"
#include "rct/signals/training_signal.hpp"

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

std::unique_ptr<Compensator> Scheme::make_compensator(const SchemeContext& ctx) const {
  if (!network()) return std::make_unique<NoCompensation>();
  return std::make_unique<NetworkCompensator>(*network(), training_signals().make(ctx.signal),
                                              ctx.network, ctx.controller.joints());
}

std::optional<LearningGain> Scheme::learning_gain() const {
  if (!network()) return std::nullopt;
  return LearningGain{"learning.eta", "η", -6.0, -1.0};
}

std::optional<LearningGain> scheme_learning_gain(const std::string& name) {
  return schemes().make(name)->learning_gain();
}

bool scheme_random_start(const std::string& name) { return schemes().make(name)->random_start(); }

bool scheme_has_network(const std::string& name) {
  return schemes().make(name)->network() != nullptr;
}

}  // namespace rct
