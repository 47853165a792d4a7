// A check shared by the tests of parameter keys: each bad key=value is refused by set_parameter or
// validate with one line that names the key.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "rct/config/parameters.hpp"

namespace rct::test {

inline void expect_refused_naming_the_key(
    const std::vector<std::pair<std::string, std::string>>& bad) {
  for (const auto& [key, value] : bad) {
    RunConfig c;
    try {
      set_parameter(c, key, value);
      validate(c);
      ADD_FAILURE() << key << "=" << value << " accepted";
    } catch (const std::exception& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(key), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

}  // namespace rct::test
