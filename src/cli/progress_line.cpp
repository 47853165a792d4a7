#include "cli/progress_line.hpp"

#include <unistd.h>

#include <cstdarg>

namespace rct::cli {

ProgressLine::ProgressLine(std::FILE* out, double log_interval_s)
    : out_(out), terminal_(isatty(fileno(out)) != 0), interval_s_(log_interval_s) {}

void ProgressLine::show(const std::string& text, double elapsed_s, bool last) {
  if (terminal_) {
    std::fprintf(out_, "\r%s   ", text.c_str());  // the spaces clear a longer line before it
    open_ = true;
    if (last) finish();
    return;
  }
  if (!last && last_shown_s_ >= 0 && elapsed_s - last_shown_s_ < interval_s_) return;
  last_shown_s_ = elapsed_s;
  std::fprintf(out_, "%s\n", text.c_str());
  std::fflush(out_);
}

void ProgressLine::finish() {
  if (terminal_ && open_) std::fprintf(out_, "\n");
  open_ = false;
}

std::string progress_text(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

}  // namespace rct::cli
