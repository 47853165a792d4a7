#include "cli/parse.hpp"

#include <stdexcept>

#include "rct/io/number_text.hpp"

namespace rct::cli {

JointVec parse_joint_vector(const std::string& text, const std::string& what) {
  std::vector<double> values;
  try {
    values = parse_number_list(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what() + " (in '" + text + "')");
  }
  if (values.size() != static_cast<std::size_t>(kJoints))
    throw std::invalid_argument(what + ": expected " + std::to_string(kJoints) +
                                " comma-separated values, got " + std::to_string(values.size()));
  return Vec3(values[0], values[1], values[2]);
}

}  // namespace rct::cli
