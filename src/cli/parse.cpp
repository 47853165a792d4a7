#include "cli/parse.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace rct::cli {

JointVec parse_joint_vector(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(',', start);
    std::string item =
        text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? "" : item.substr(first, last - first + 1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size() || !std::isfinite(v))
      throw std::invalid_argument(what + ": '" + item + "' is not a finite number (in '" + text +
                                  "')");
    values.push_back(v);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (values.size() != static_cast<std::size_t>(kJoints))
    throw std::invalid_argument(what + ": expected " + std::to_string(kJoints) +
                                " comma-separated values, got " + std::to_string(values.size()));
  return JointVec(values[0], values[1], values[2]);
}

}  // namespace rct::cli
