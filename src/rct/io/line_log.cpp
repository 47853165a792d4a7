#include "rct/io/line_log.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "rct/io/atomic_file.hpp"

namespace rct {

LineLog::LineLog(const std::filesystem::path& path, const std::string& header) : path_(path) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  if (ec)
    throw std::runtime_error("cannot create directory " + path.parent_path().string() + ": " +
                             ec.message());
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  try {
    open_locked(header);
  } catch (...) {
    ::close(fd_);  // and with it the lock
    fd_ = -1;
    throw;
  }
}

void LineLog::open_locked(const std::string& header) {
  const std::filesystem::path& path = path_;
  // One writer at a time: a second process would append between this one's lines, or cut them
  // off below. Where the file system has no locks (some NFS), go on without.
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK)
    throw std::runtime_error(path.string() +
                             ": in use by another rct process; wait for it to end, or stop it");
  const auto t = read_text_file(path);
  if (!t) throw std::runtime_error("cannot read " + path.string());
  const std::string& text = *t;
  // Keep the header and the complete lines; drop a torn tail (a process killed mid-write).
  std::size_t keep = text.rfind('\n');
  keep = keep == std::string::npos ? 0 : keep + 1;
  // Shorter than the header: a torn header (a prefix of it) is rewritten; anything else is
  // another file, not to be wiped.
  if (keep < header.size()) {
    if (header.compare(0, std::min(text.size(), header.size()), text, 0, header.size()) != 0)
      throw ForeignLogFile(path.string() + ": not the expected header");
    keep = 0;
  }
  if (keep > 0 && text.compare(0, header.size(), header) != 0)
    throw ForeignLogFile(path.string() + ": not the expected header");
  if (keep > 0) kept_ = text.substr(header.size(), keep - header.size());
  if (::ftruncate(fd_, off_t(keep)) != 0 || ::fcntl(fd_, F_SETFL, O_APPEND) != 0)
    throw std::runtime_error("cannot repair " + path.string() + ": " + std::strerror(errno));
  size_ = keep;
  if (keep == 0) append(header);
}

LineLog::~LineLog() {
  if (fd_ >= 0) ::close(fd_);
}

void LineLog::append(const std::string& line) {
  const std::lock_guard lock(mutex_);
  if (!failed_.empty()) throw std::runtime_error(failed_);
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // A line cut off (the disk full mid-write) is taken back, so that no line follows it in
      // this process; a later open drops it anyway. The log takes no more lines after.
      failed_ = "cannot write " + path_.string() + ": " + std::strerror(n < 0 ? errno : ENOSPC);
      if (done > 0) (void)!::ftruncate(fd_, off_t(size_));
      throw std::runtime_error(failed_);
    }
    done += std::size_t(n);
  }
  size_ += line.size();
}

}  // namespace rct
