// Error messages are one line (the CLI prints them after "rct: error: ", logs keep them whole):
// input quoted into a message may hold newlines or other control characters.
#pragma once

#include <string>

namespace rct {

/// `text` with every control character written as an escape: \n, \r, \t, or \xHH.
std::string one_line(const std::string& text);

}  // namespace rct
