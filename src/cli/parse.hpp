// Small parsers for command-line values.
#pragma once

#include <string>

#include "rct/types.hpp"

namespace rct::cli {

/// "a,b,c" -> vector; throws std::invalid_argument naming `what` on a malformed number or a
/// wrong count.
JointVec parse_joint_vector(const std::string& text, const std::string& what);

}  // namespace rct::cli
