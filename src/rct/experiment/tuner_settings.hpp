// The tuner's settings declared once: every key of an experiment or sweep file's [tuner] table,
// what it means, the values it takes and how it is written. The file reader (config_file.cpp),
// experiment_toml, run.json, run ids, the Python module's `tuner=` and `rct tune`'s options all
// read this table; [tuner.bounds], a table of its own, is read beside it.
#pragma once

#include <string>
#include <vector>

#include "rct/params/parameter_row.hpp"
#include "rct/tune/gain_tuner.hpp"

namespace rct {

/// One [tuner] key (row.key, without "tuner."), set and read through its text like a run
/// parameter (row.set, row.get, row.check).
struct TunerSetting {
  /// What a file's value must be: a number, a whole number, or a name (a string).
  enum class Kind { kNumber, kCount, kName };
  /// The search's interval of log10(eta) (a run id hashes the tuned gain's own interval instead),
  /// a setting of the search, one of the stability guard (hashed and written only when the search
  /// is guarded), or the search's axis (hashed and written only when not log): the ids and files
  /// of searches without them stay as they were.
  enum class Role { kInterval, kSearch, kGuard, kScale };
  ParameterRow<TunerParams> row;
  Kind kind;
  Role role;
  std::string expected;  ///< what a refusal says: "expected a count >= 0 (at most 1000000)"
};

/// The settings in the order files, run.json and run ids write them.
const std::vector<TunerSetting>& tuner_settings();

/// Whether `s` is written to files and run.json and hashed into run ids for `p`: the guard's
/// settings only when p is guarded, the scale only when not log, every other always.
bool written(const TunerSetting& s, const TunerParams& p);

/// The setting named `key`, or null.
const TunerSetting* find_tuner_setting(const std::string& key);

/// Sets `key` from its text; throws std::invalid_argument with the setting's `expected` words
/// (or "unknown" for a key that is no setting).
void set_tuner_setting(TunerParams& p, const std::string& key, const std::string& text);

}  // namespace rct
