// The calibration's record of finished runs (DIR/.runs-journal.csv), so that an interrupted
// `rct calibrate` resumes: the search is deterministic, so a rerun asks for the same runs in the
// same order and finds each one here up to where it stopped, then goes on. Keyed by run id
// (run_id: the run's identity, and the tuner when its gain is tuned), so a run found is the same
// run whatever else in the calibration file changed; kept for one build of rct only (the caller
// names it: the CLI hashes its own executable), since another build may compute a run differently.
#pragma once

#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "rct/io/line_log.hpp"

namespace rct {

/// What a calibration keeps of one run (a row at one seed, its gain tuned or not).
struct JournalEntry {
  double ep = 0, ev = 0, ec = 0;
  bool diverged = false;
  double diverged_fraction = 1.0;
  long simulations = 0;  ///< closed-loop runs it took (a tuned one: the search's and the guard's)
};

class RunJournal {
 public:
  /// Opens (creating) the journal at `path` for the build `build` (one line, no newline). Throws
  /// std::runtime_error naming the file when another build wrote it, or a line of it is garbled,
  /// with what to do.
  RunJournal(const std::filesystem::path& path, const std::string& build);

  std::optional<JournalEntry> find(const std::string& id) const;  ///< thread-safe
  void record(const std::string& id, const JournalEntry& e);      ///< thread-safe
  std::size_t size() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  LineLog log_;
  mutable std::mutex mutex_;
  std::map<std::string, JournalEntry> runs_;
};

/// The journal's file in a calibration's output directory.
std::filesystem::path journal_path(const std::filesystem::path& out);

}  // namespace rct
