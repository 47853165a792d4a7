// The arm a run simulates, as the `robot` parameter names it: the built-in PUMA 560 links, or a
// robot file (robot_format.hpp) or a URDF (urdf_file.hpp) read and checked as a whole.
#pragma once

#include <string>
#include <vector>

#include "rct/params/toml_format.hpp"
#include "rct/robot/arm_description.hpp"
#include "rct/robot/puma560.hpp"

namespace rct {

/// The built-in arm, the default of `robot`: links 1–3 of the PUMA 560 (puma560()).
inline constexpr const char* kBuiltinRobot = "puma560-3";

/// The arm a `robot` value names: kBuiltinRobot, or the path (relative to the current directory)
/// of a robot file or of a URDF (a name ending in .urdf: urdf_file.hpp, with its defaults). Throws
/// ConfigError "file:line: key: why" (a URDF: "file: element 'name': why") for a file it refuses.
/// Arms of 2 to 7 joints.
AnyChain robot_arm(const std::string& robot);

/// The arm a robot file's text (read from `origin`) describes, of 2 to 7 joints: its [[joint]]
/// tables, or the URDF its `urdf` key names (read from the file's folder). Beyond each key's own
/// check: each joint gives its twist once (alpha_rad or alpha_deg) and its offset and
/// limits at most once, and the joint-space inertia D(q) is positive definite (every joint moves
/// some inertia).
ArmDescription parse_robot_description(const std::string& text, const std::string& origin);

/// The same file as the chain a run simulates: refused unless it has three joints.
Chain3 parse_robot(const std::string& text, const std::string& origin);

/// The arm a `robot` value names, of any joint count (`rct model`, `rct.model`).
ArmDescription robot_description(const std::string& robot);

/// The robot file's tables as `rct formats robot` prints them.
std::vector<TomlFormatDoc> robot_file_docs();

}  // namespace rct
