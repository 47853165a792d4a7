// What every fuzz target shares: a private copy of the shipped experiment files to resolve the
// names a fuzzed file gives (experiment = "paper.toml", paper_values = "paper_tables.csv"), the
// fuzzed bytes written as a file where a reader takes a path, and the rule for what counts as a
// finding.
//
// A reader may refuse an input only with the project's documented errors (ConfigError, or
// std::runtime_error for files) carrying one non-empty line. Anything else is a finding: a
// sanitizer report, a crash, a hang, or another exception (std::out_of_range from a bare stoi,
// std::bad_alloc, toml++'s or std::filesystem's own errors, runtime_errors though they are),
// which would reach the user as an unclear message.
#pragma once

#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "rct/config/run_config.hpp"
#include "rct/params/parameter_row.hpp"

namespace rct::fuzz {

/// The fuzzed bytes as text.
inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// A directory of this process holding copies of experiments/ (made on first use, removed at
/// exit).
const std::filesystem::path& workspace();

/// Writes `text` to workspace()/name and returns the path.
std::filesystem::path write_input(const std::string& name, const std::string& text);

/// Aborts (a finding) unless the refusal's message is one non-empty line.
void expect_clear_message(const std::exception& e);

/// Aborts with `what` (a finding): a property of an accepted input that does not hold.
[[noreturn]] void finding(const std::string& what);

/// Aborts unless every parameter of an accepted configuration reads back through its text form
/// (get_parameter, then set_parameter on the defaults; K_P and K_D only with gains.set = custom,
/// since a named set gives them) to the same text, and the copy validates.
void expect_parameters_round_trip(const RunConfig& cfg);

/// Runs `body`; a ConfigError or std::runtime_error is a refusal (its message checked, false
/// returned), anything else escapes to libFuzzer (or the replay driver) as a finding. True: the
/// input was accepted.
template <class Body>
bool accepted(Body&& body) {
  try {
    body();
    return true;
  } catch (const toml::parse_error& e) {  // a std::runtime_error, but the library's own words
    finding(std::string("a TOML parse error escaped without file and line: ") + e.what());
  } catch (const std::filesystem::filesystem_error& e) {  // likewise, std::filesystem's
    finding(std::string("a filesystem error escaped: ") + e.what());
  } catch (const ConfigError& e) {
    expect_clear_message(e);
  } catch (const std::runtime_error& e) {
    expect_clear_message(e);
  }
  return false;
}

}  // namespace rct::fuzz
