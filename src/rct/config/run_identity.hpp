// What makes two runs the same run: the one rule reproduce, sweep and calibrate use to run a
// configuration once, and the text sweep ids hash.
#pragma once

#include <map>
#include <string>

#include "rct/config/run_config.hpp"

namespace rct {

/// "key=value" lines, in table order, for every key that can change cfg's run (its row's scope
/// holds cfg.scheme, parameter_applies, and its condition holds, ParameterRow::matters) and whose
/// value differs from its default (for a key whose default changed, its earlier default: ids stay
/// those of the same runs); `tuned_key`, the gain a tuner sets, left out. Equal identities give
/// bit-identical runs (tests/config/contract_test.cpp checks that a key left out changes nothing),
/// and a key added later at a default that changes nothing leaves every identity as it was.
std::string run_identity(const RunConfig& cfg, const std::string& tuned_key = "");

/// The defaults that changed, key -> the value before: an identity is the difference from these,
/// so that the id of every run ever written still names the same run.
const std::map<std::string, std::string>& moved_defaults();

}  // namespace rct
