// A file that grows by whole lines, for records that must survive a killed process: a header,
// then one line per record, each appended with one write(2). Opening it drops a torn last line
// (a process killed mid-write) and writes the header to a new or empty file.
#pragma once

#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>

namespace rct {

/// What is in the file does not start with the expected header: another file (or another
/// version's); callers say which and what to do.
struct ForeignLogFile : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class LineLog {
 public:
  /// Opens (creating) `path` and locks it (flock) for this writer. `header` ends with a newline.
  /// Throws std::runtime_error naming the file when another process holds it, when what is there
  /// does not start with `header`, or when it cannot be opened or repaired.
  LineLog(const std::filesystem::path& path, const std::string& header);
  ~LineLog();
  LineLog(const LineLog&) = delete;
  LineLog& operator=(const LineLog&) = delete;

  /// The complete lines that were there when it was opened (header excluded).
  const std::string& kept() const { return kept_; }
  /// Appends one complete line (with its newline); thread-safe. A write that fails (a full disk)
  /// throws std::runtime_error naming the file and the cause, takes back what it wrote of the line,
  /// and every later append throws the same.
  void append(const std::string& line);

 private:
  void open_locked(const std::string& header);

  std::filesystem::path path_;
  std::string kept_;
  int fd_ = -1;
  std::size_t size_ = 0;  // bytes of complete lines (header included)
  std::string failed_;    // the first failed write's message
  std::mutex mutex_;
};

}  // namespace rct
