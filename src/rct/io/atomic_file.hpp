// Result files are written whole or not at all.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace rct {

/// A file written through a temporary beside it (`path.tmp.PID`) and renamed over `path` by
/// commit(), so a reader sees the old file or the whole new one, never a part. Writes go straight
/// to the temporary (appended text is buffered up to 1 MiB), so a file of any size takes bounded
/// memory. Every failure throws std::runtime_error naming the file and the system's cause ("cannot
/// write out/timeseries.csv: No space left on device"); the temporary is removed then, and by the
/// destructor of a file never committed, leaving `path` as it was.
class AtomicFile {
 public:
  /// Creates missing parent directories and the temporary.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void append(std::string_view text);
  /// Writes what is buffered, syncs it to disk and renames it over the path.
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  void flush();
  [[noreturn]] void fail(const std::string& what, int error);

  std::filesystem::path path_, tmp_;
  std::string buffer_;
  int fd_ = -1;
};

/// Writes `content` to `path` whole or not at all (AtomicFile). Throws std::runtime_error naming
/// the path and the cause on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

/// The whole file, or nothing when it cannot be read (callers say which file it was meant to be).
std::optional<std::string> read_text_file(const std::filesystem::path& path);

}  // namespace rct
