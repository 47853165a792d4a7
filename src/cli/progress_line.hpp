// The progress of a long command on stderr: on a terminal one line rewritten in place (\r), as
// often as it changes; elsewhere (a Slurm output file, a CI log) whole lines, the first, then at
// most one every `log_interval_s`, and the last, so that a log reads line by line.
#pragma once

#include <cstdio>
#include <string>

namespace rct::cli {

class ProgressLine {
 public:
  explicit ProgressLine(std::FILE* out = stderr, double log_interval_s = 10.0);
  /// Shows `text` at `elapsed_s`; `last`: the final state (always shown).
  void show(const std::string& text, double elapsed_s, bool last = false);
  /// Ends the line on a terminal (once something was shown and not yet ended).
  void finish();
  bool terminal() const { return terminal_; }

 private:
  std::FILE* out_;
  bool terminal_;
  double interval_s_;
  double last_shown_s_ = -1.0;
  bool open_ = false;
};

/// printf-style text for ProgressLine::show.
std::string progress_text(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace rct::cli
