// What makes two runs the same run: the one rule reproduce, sweep and calibrate use to run a
// configuration once, and the text sweep ids hash.
#pragma once

#include <string>

#include "rct/config/run_config.hpp"

namespace rct {

/// "key=value" lines, in table order, for every key that can change cfg's run (its row's scope
/// holds cfg.scheme and its condition holds: parameter_matters) and whose value differs from its
/// default (for a key whose default changed, its earlier default: ids stay those of the same
/// runs); `tuned_key`, the gain a tuner sets, left out. Equal identities give bit-identical
/// runs (tests/contract_test.cpp checks that a key left out changes nothing), and a key added
/// later at a default that changes nothing leaves every identity as it was.
std::string run_identity(const RunConfig& cfg, const std::string& tuned_key = "");

}  // namespace rct
