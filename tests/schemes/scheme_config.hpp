// What the schemes' tests start from: a run of one scheme, every other key at its default.
#pragma once

#include <string>

#include "rct/config/run_config.hpp"

namespace rct::test {

inline RunConfig scheme_config(const std::string& scheme) {
  RunConfig c;
  c.scheme = scheme;
  return c;
}

}  // namespace rct::test
