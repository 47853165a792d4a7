// Reading the CSV files rct writes (RFC 4180 quoting: cells with commas, quotes or newlines are
// quoted, quotes doubled).
#pragma once

#include <string>
#include <vector>

namespace rct {

/// Rows of cells. Throws std::runtime_error naming `origin` and the line on an unterminated quote.
std::vector<std::vector<std::string>> parse_csv(const std::string& text, const std::string& origin);

/// One cell as written: quoted (quotes doubled) when it holds a comma, quote, newline or carriage
/// return.
std::string csv_cell(const std::string& s);

/// One line: the cells as csv_cell writes them, joined by commas, then a newline.
std::string csv_line(const std::vector<std::string>& cells);

}  // namespace rct
