// The text forms of parameter values: numbers, whole numbers, true/false and "a,b,c" triples,
// read strictly (no trailing garbage, no NaN or infinity) and written so they read back exactly.
#pragma once

#include <array>
#include <charconv>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/types.hpp"

namespace rct {

/// A whole number in long's range; throws std::invalid_argument "'text' is not a whole number".
long parse_whole_number(const std::string& text);

/// A whole number that fits I (an unsigned seed refuses -1 rather than wrapping to 4294967295).
template <class I>
I whole_number_as(const std::string& text) {
  const long v = parse_whole_number(text);
  if constexpr (std::is_unsigned_v<I>) {
    if (v < 0) throw std::invalid_argument("'" + trim(text) + "' must be >= 0");
    if ((unsigned long)v > (unsigned long)std::numeric_limits<I>::max())
      throw std::invalid_argument("'" + trim(text) + "' is out of range");
  } else {
    if (v < long(std::numeric_limits<I>::min()) || v > long(std::numeric_limits<I>::max()))
      throw std::invalid_argument("'" + trim(text) + "' is out of range");
  }
  return I(v);
}

/// true/1 or false/0; throws std::invalid_argument "'text' is not true or false".
bool parse_bool(const std::string& text);
inline std::string bool_text(bool b) { return b ? "true" : "false"; }

/// "a,b,c", or one number for all three; throws "'text' needs 1 or 3 numbers".
std::array<double, 3> parse_triple(const std::string& text);
inline void assign_triple(Vec3& v, const std::array<double, 3>& a) { v = Vec3(a[0], a[1], a[2]); }
inline void assign_triple(std::array<double, 3>& v, const std::array<double, 3>& a) { v = a; }

/// "a,b,c"; with one_when_equal, "a" when all three are equal.
std::string triple_text(const Vec3& v, bool one_when_equal = false);
std::string triple_text(const std::array<double, 3>& v, bool one_when_equal = false);

/// One number per joint, "a,b,...": 1 to kMaxJoints numbers, one number filling `joints` entries
/// (1 when joints is 0); throws std::invalid_argument "'text' needs 1 number, or one per joint
/// (up to 7)".
JointVec parse_joint_values(const std::string& text, Eigen::Index joints);
/// "a,b,..." (a three-joint vector as triple_text writes it); with one_when_equal, "a" when all
/// are equal.
std::string joint_text(const JointVec& v, bool one_when_equal = false);

/// What a parameter's text form holds, for writers that keep types (TOML, JSON): true/false, one
/// whole number (written without '.', 'e' or 'E'), one other number, several numbers, or text.
struct TypedText {
  enum Kind { kBool, kWhole, kNumber, kNumbers, kText } kind = kText;
  std::vector<double> numbers;  ///< for kWhole, kNumber, kNumbers
};
TypedText typed_text(const std::string& text);

}  // namespace rct
