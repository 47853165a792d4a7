// What this build is: its version, git commit and the versions of the libraries it was built
// with (recorded in run.json, printed by `rct --version`).
#pragma once

#include <string>

namespace rct {

/// git_commit and git_dirty are stamped at build time (cmake/build_stamp.cmake): the commit the
/// binary was built from and whether the work tree had changes or untracked files beside it.
struct BuildInfo {
  std::string version, git_commit;
  bool git_dirty = false;
  std::string sundials, nlopt, eigen;
};

BuildInfo build_info();

/// "rct 0.1.0 (commit f3f32f6; SUNDIALS 6.4.1, NLopt 2.7.1, Eigen 3.4.0)", with ", modified" after
/// the commit when the work tree differed from it.
std::string version_line();

}  // namespace rct
