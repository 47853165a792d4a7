#include "rct/params/parameter_text.hpp"

#include <string>
#include <vector>

#include "rct/io/number_text.hpp"

namespace rct {

long parse_whole_number(const std::string& text) {
  const std::string s = trim(text);
  long v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size())
    throw std::invalid_argument("'" + text + "' is not a whole number");
  return v;
}

bool parse_bool(const std::string& text) {
  const std::string s = trim(text);
  if (s == "true" || s == "1") return true;
  if (s == "false" || s == "0") return false;
  throw std::invalid_argument("'" + text + "' is not true or false");
}

std::array<double, 3> parse_triple(const std::string& text) {
  const std::vector<double> v = parse_number_list(text);
  if (v.size() == 1) return {v[0], v[0], v[0]};
  if (v.size() != 3) throw std::invalid_argument("'" + text + "' needs 1 or 3 numbers");
  return {v[0], v[1], v[2]};
}

std::string triple_text(const std::array<double, 3>& v, bool one_when_equal) {
  if (one_when_equal && v[1] == v[0] && v[2] == v[0]) return format_double(v[0]);
  return format_double(v[0]) + "," + format_double(v[1]) + "," + format_double(v[2]);
}

JointVec parse_joint_values(const std::string& text, Eigen::Index joints) {
  const std::vector<double> v = parse_number_list(text);
  if (v.size() == 1) return JointVec::Constant(joints > 0 ? joints : 1, v[0]);
  if (v.empty() || v.size() > std::size_t(kMaxJoints))
    throw std::invalid_argument("'" + text + "' needs 1 number, or one per joint (up to " +
                                std::to_string(kMaxJoints) + ")");
  return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size()));
}

std::string joint_text(const JointVec& v, bool one_when_equal) {
  if (v.size() == 0) return "";
  if (one_when_equal && (v.array() == v[0]).all()) return format_double(v[0]);
  std::string s;
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? "," : "") + format_double(v[i]);
  return s;
}

TypedText typed_text(const std::string& text) {
  if (text == "true" || text == "false") return {TypedText::kBool, {}};
  try {
    std::vector<double> v = parse_number_list(text);
    if (v.size() != 1) return {TypedText::kNumbers, std::move(v)};
    const bool whole = text.find_first_of(".eE") == std::string::npos;
    return {whole ? TypedText::kWhole : TypedText::kNumber, std::move(v)};
  } catch (const std::invalid_argument&) {
    return {TypedText::kText, {}};
  }
}

std::string triple_text(const Vec3& v, bool one_when_equal) {
  return triple_text(std::array<double, 3>{v[0], v[1], v[2]}, one_when_equal);
}

}  // namespace rct
