// The shipped arms other than the paper's (2, 6 and 7 joints), each with a circle in its
// workspace (the default circle is the PUMA's): for the planar arm one in its plane, for the
// six-joint PUMA the paper's, for the Panda one in front of it from Franka's ready pose. Shared by
// the tests that run the loop on them (docs/model.md, Arms of 2 to 7 joints).
#pragma once

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "rct/config/parameters.hpp"

namespace rct::test {

struct ArmCase {
  const char* file;  ///< in robots/
  int joints;
  std::vector<std::pair<std::string, std::string>> task;  ///< keys set after robot
};
inline void PrintTo(const ArmCase& a, std::ostream* os) { *os << a.file; }

inline const std::vector<ArmCase>& shipped_arm_cases() {
  static const std::vector<ArmCase> cases = {
      {"planar2.toml",
       2,
       {{"task.centre_m", "1.1,0.5,0"},
        {"task.diameter_m", "0.3"},
        {"task.tilt_deg", "0"},
        {"task.ik_start_rad", "-0.3,1.6"}}},
      {"puma560.toml", 6, {{"task.ik_start_rad", "0.3,-0.6,2.6,0,0.4,0"}}},
      {"panda.toml",
       7,
       {{"task.centre_m", "0.45,0,0.45"},
        {"task.diameter_m", "0.2"},
        {"task.tilt_deg", "30"},
        {"task.ik_start_rad", "0,-0.785,0,-2.356,0,1.571,0.785"}}},
  };
  return cases;
}

/// The default run on the arm, its task set (ConfigError for a bad key or value), and the
/// adaptive laws' gains lowered: their defaults are the PUMA-3's tuned ones (docs/baselines.md),
/// and on these arms Slotine-Li's gamma = 1e4 diverges within 10 ms (1e3 on the Panda and the
/// six-joint PUMA too), Lewis' F = 10 on the Panda. A gain is the arm's to tune (rct tune);
/// gamma = 100 and F = 1 are stable on all three.
inline RunConfig on_arm(const ArmCase& a) {
  RunConfig c;
  set_parameter(c, "robot", std::string(RCT_SOURCE_DIR) + "/robots/" + a.file);
  for (const auto& [k, v] : a.task) set_parameter(c, k, v);
  set_parameter(c, "adaptive.gamma", "100");
  set_parameter(c, "lewis.gain", "1");
  validate(c);
  return c;
}

/// "planar2", "puma560", "panda": a test name.
inline std::string arm_name(const ArmCase& a) {
  const std::string s = a.file;
  return s.substr(0, s.find('.'));
}

}  // namespace rct::test
