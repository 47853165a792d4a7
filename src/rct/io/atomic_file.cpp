#include "rct/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace rct {

namespace {
constexpr std::size_t kBuffer = std::size_t(1) << 20;
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path)
    : path_(std::move(path)), tmp_(path_.string() + ".tmp." + std::to_string(::getpid())) {
  std::error_code ec;
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path(), ec);
  if (ec)
    throw std::runtime_error("cannot create directory " + path_.parent_path().string() + ": " +
                             ec.message());
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) fail("write", errno);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::fail(const std::string& what, int error) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  throw std::runtime_error("cannot " + what + " " + path_.string() + ": " + std::strerror(error));
}

void AtomicFile::append(std::string_view text) {
  if (fd_ < 0) throw std::logic_error("AtomicFile::append after commit or failure");
  buffer_.append(text);
  if (buffer_.size() >= kBuffer) flush();
}

void AtomicFile::flush() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    // A write of 0 bytes makes no progress: the device takes nothing more.
    if (n <= 0) fail("write", n < 0 ? errno : ENOSPC);
    done += std::size_t(n);
  }
  buffer_.clear();
}

void AtomicFile::commit() {
  if (fd_ < 0) throw std::logic_error("AtomicFile::commit twice or after failure");
  flush();
  // Synced before the rename: after a crash the path holds the old file or the whole new one.
  if (::fsync(fd_) != 0) fail("write", errno);
  const int fd = fd_;
  fd_ = -1;  // closed below whatever close says; fail() then only removes the temporary
  if (::close(fd) != 0) fail("write", errno);
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) fail("rename into", errno);
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  AtomicFile f(path);
  f.append(content);
  f.commit();
}

std::optional<std::string> read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream s;
  s << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return s.str();
}

}  // namespace rct
