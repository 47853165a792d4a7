#include "rct/build_info.hpp"

#include <sundials/sundials_config.h>

#include <Eigen/Core>
#include <nlopt.hpp>

#ifndef RCT_VERSION
#define RCT_VERSION "unknown"
#endif

namespace rct {

namespace build_stamp {  // the build directory's generated/build_stamp.cpp
extern const char* const kCommit;
extern const bool kDirty;
}  // namespace build_stamp

BuildInfo build_info() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  return {RCT_VERSION,
          build_stamp::kCommit,
          build_stamp::kDirty,
          SUNDIALS_VERSION,
          std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix),
          std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
              std::to_string(EIGEN_MINOR_VERSION)};
}

std::string version_line() {
  const BuildInfo b = build_info();
  return "rct " + b.version + " (commit " + b.git_commit + (b.git_dirty ? ", modified" : "") +
         "; SUNDIALS " + b.sundials + ", NLopt " + b.nlopt + ", Eigen " + b.eigen + ")";
}

}  // namespace rct
