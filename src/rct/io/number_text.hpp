// Numbers read from text (command line, experiment files), strictly: no trailing garbage, no
// NaN or infinity; and numbers written as text.
#pragma once

#include <string>
#include <vector>

namespace rct {

/// Surrounding blanks (spaces, tabs) removed.
std::string trim(const std::string& s);

/// A finite number; throws std::invalid_argument "'text' is not a finite number".
double parse_finite(const std::string& text);

/// The shortest text that reads back to the same double (std::to_chars: 0.15, not
/// 0.14999999999999999); "nan", "inf", "-inf" spelled that way.
std::string format_double(double v);

/// A number for a table, to `digits` significant digits (%g); NaN (missing) as "—".
std::string short_number(double v, int digits = 4);

/// "a,b,c" -> {a, b, c}; throws std::invalid_argument naming the first bad item.
std::vector<double> parse_number_list(const std::string& text);

}  // namespace rct
