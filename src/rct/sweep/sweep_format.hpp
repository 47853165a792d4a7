// The sweep file's keys declared once (params/toml_format.hpp), and the file as read: the runs'
// expansion (sweep_plan.cpp) resolves it. Internal to the sweep reader; `rct formats sweep`
// prints the declaration.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rct/experiment/config_file.hpp"
#include "rct/params/toml_format.hpp"

namespace rct {

/// A sweep expands to at most this many runs (a range longer than this is refused as it is read).
inline constexpr std::size_t kMaxSweepRuns = 1000000;

/// One swept key (an axis, or a member of a zip group) as its file gives it.
struct Axis {
  std::string key;
  std::string label;  ///< its dotted key from the top: "axes.key", "quick.zip.key"
  std::string at;     ///< "file:line: <label>"
  std::vector<std::string> values;
};

/// What [base], [tuner], [axes] and [[zip]] say, at the top or in [quick].
struct SweepPart {
  std::optional<std::vector<Assignment>> base;
  /// Read after the file, over the [tuner] before it (quick's over the top's), at its own site;
  /// points into the document read, so valid only while it lives.
  const toml::node* tuner = nullptr;
  TomlSite tuner_site;
  std::optional<std::vector<Axis>> axes;
  std::optional<std::vector<std::vector<Axis>>> zip;
};

/// The sweep file as read. Its parts' `tuner` pointers are valid while the document lives.
struct SweepFile {
  std::string description;  ///< [sweep] description
  SweepPart main;
  std::optional<SweepPart> quick;
};

/// The sweep file's top-level keys ([sweep], [base], [tuner], [axes], [[zip]], [quick]).
const TomlFormat<SweepFile>& sweep_format();

/// The [sweep] description of a sweep file's text ("" when it has none or does not read).
std::string sweep_file_description(const std::string& text, const std::string& name);

}  // namespace rct
