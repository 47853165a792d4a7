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
  std::string key, at;  // at: "file:line: axes.key"
  std::vector<std::string> values;
};

/// What [base], [tuner], [axes] and [[zip]] say, at the top or in [quick].
struct SweepPart {
  std::optional<std::vector<Assignment>> base;
  const toml::node* tuner = nullptr;  // read over the one before it, at its own site
  TomlSite tuner_site;
  std::optional<std::vector<Axis>> axes;
  std::optional<std::vector<std::vector<Axis>>> zip;
};

struct SweepFile {
  SweepPart main;
  std::optional<SweepPart> quick;
};

/// The sweep file's top-level keys ([sweep], [base], [tuner], [axes], [[zip]], [quick]).
const TomlFormat<SweepFile>& sweep_format();

}  // namespace rct
