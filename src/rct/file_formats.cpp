#include "rct/file_formats.hpp"

#include "rct/calibrate/calibration_file.hpp"
#include "rct/experiment/reproduce.hpp"
#include "rct/robot_file/robot_file.hpp"
#include "rct/sweep/sweep_plan.hpp"

namespace rct {

std::vector<FileFormat> file_formats() {
  return {{"experiment", experiment_file_docs()},
          {"sweep", sweep_file_docs()},
          {"calibration", calibration_file_docs()},
          {"robot", robot_file_docs()}};
}

}  // namespace rct
