// What this build is: its version, git commit and the versions of the libraries it was built
// with (recorded in run.json, printed by `rct --version`).
#pragma once

#include <string>

namespace rct {

struct BuildInfo {
  std::string version, git_commit, sundials, nlopt, eigen;
};

BuildInfo build_info();

/// "rct 0.1.0 (commit f3f32f6; SUNDIALS 6.4.1, NLopt 2.7.1, Eigen 3.4.0)".
std::string version_line();

}  // namespace rct
