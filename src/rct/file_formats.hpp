// The file formats rct reads (experiment, sweep, calibration, robot), each as its reader declares
// its keys: the one list `rct formats` and the Python module's file_formats() print. It sits above
// every layer (it names readers of layers 8 and 9), as src/cli does.
#pragma once

#include <string>
#include <vector>

#include "rct/params/toml_format.hpp"

namespace rct {

struct FileFormat {
  std::string name;  ///< "experiment", "sweep", "calibration", "robot"
  std::vector<TomlFormatDoc> tables;
};

/// Every format, in the order the docs list them.
std::vector<FileFormat> file_formats();

}  // namespace rct
