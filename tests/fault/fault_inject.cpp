// An LD_PRELOAD shim that makes file writes fail the way a full or failing disk does, so that the
// tests can run the real `rct` binary against ENOSPC, EIO and short writes (tests/fault).
//
//   RCT_FAULT_MATCH  a substring of the paths whose files fail (required; unset: the shim is idle)
//   RCT_FAULT_OP     write (default), open, fsync or rename: the call that fails
//   RCT_FAULT_ERRNO  ENOSPC (default), EIO or EROFS
//   RCT_FAULT_AFTER  bytes the matching files take in all before a write fails (default 0); the
//                    write that crosses the limit is cut short there, as a filling disk does
//
// Only files opened by path after the process starts are tracked (open, openat, fopen and their
// 64-bit names); write and writev on them count and fail; fsync, fdatasync and rename fail when
// asked, for a matching path.
#include <dlfcn.h>
#include <fcntl.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

constexpr int kMaxFd = 4096;
std::atomic<bool> matched[kMaxFd];
std::atomic<long long> written{0};

const char* env(const char* name) { return std::getenv(name); }

bool matches(const char* path) {
  const char* m = env("RCT_FAULT_MATCH");
  return m && *m && path && std::strstr(path, m);
}

bool op_is(const char* op) {
  const char* o = env("RCT_FAULT_OP");
  return std::strcmp(o && *o ? o : "write", op) == 0;
}

int fault_errno() {
  const char* e = env("RCT_FAULT_ERRNO");
  if (e && std::strcmp(e, "EIO") == 0) return EIO;
  if (e && std::strcmp(e, "EROFS") == 0) return EROFS;
  return ENOSPC;
}

long long allowed() {
  const char* a = env("RCT_FAULT_AFTER");
  return a ? std::atoll(a) : 0;
}

template <class F>
F real(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

bool writes(int flags) { return (flags & O_ACCMODE) != O_RDONLY; }

int track(int fd, const char* path, int flags) {
  if (fd >= 0 && fd < kMaxFd) matched[fd] = matches(path) && writes(flags);
  return fd;
}

bool open_fails(const char* path, int flags) {
  if (matches(path) && writes(flags) && op_is("open")) {
    errno = fault_errno();
    return true;
  }
  return false;
}

// How many of `n` bytes a write to fd may pass, or -1 (errno set) when it must fail.
ssize_t budget(int fd, size_t n) {
  if (fd < 0 || fd >= kMaxFd || !matched[fd] || !op_is("write")) return ssize_t(n);
  const long long before = written.fetch_add(static_cast<long long>(n));
  const long long left = allowed() - before;
  if (left >= static_cast<long long>(n)) return ssize_t(n);
  written -= static_cast<long long>(n) - (left > 0 ? left : 0);
  if (left > 0) return ssize_t(left);
  errno = fault_errno();
  return -1;
}

int open_with(const char* name, int dirfd, const char* path, int flags, mode_t mode) {
  if (open_fails(path, flags)) return -1;
  int fd;
  if (dirfd == -1)
    fd = real<int (*)(const char*, int, ...)>(name)(path, flags, mode);
  else
    fd = real<int (*)(int, const char*, int, ...)>(name)(dirfd, path, flags, mode);
  return track(fd, path, flags);
}

int mode_flags(const char* mode) {
  return mode && (std::strchr(mode, 'w') || std::strchr(mode, 'a') || std::strchr(mode, '+'))
             ? O_WRONLY
             : O_RDONLY;
}

FILE* fopen_with(const char* name, const char* path, const char* mode) {
  if (open_fails(path, mode_flags(mode))) return nullptr;
  FILE* f = real<FILE* (*)(const char*, const char*)>(name)(path, mode);
  if (f) track(fileno(f), path, mode_flags(mode));
  return f;
}

mode_t mode_arg(int flags, va_list ap) {
  return (flags & O_CREAT) || (flags & O_TMPFILE) == O_TMPFILE ? mode_t(va_arg(ap, int)) : 0;
}

}  // namespace

extern "C" {

int open(const char* path, int flags, ...) {
  va_list ap;
  va_start(ap, flags);
  const mode_t mode = mode_arg(flags, ap);
  va_end(ap);
  return open_with("open", -1, path, flags, mode);
}

int open64(const char* path, int flags, ...) {
  va_list ap;
  va_start(ap, flags);
  const mode_t mode = mode_arg(flags, ap);
  va_end(ap);
  return open_with("open64", -1, path, flags, mode);
}

int openat(int dirfd, const char* path, int flags, ...) {
  va_list ap;
  va_start(ap, flags);
  const mode_t mode = mode_arg(flags, ap);
  va_end(ap);
  return open_with("openat", dirfd == -1 ? AT_FDCWD : dirfd, path, flags, mode);
}

int openat64(int dirfd, const char* path, int flags, ...) {
  va_list ap;
  va_start(ap, flags);
  const mode_t mode = mode_arg(flags, ap);
  va_end(ap);
  return open_with("openat64", dirfd == -1 ? AT_FDCWD : dirfd, path, flags, mode);
}

FILE* fopen(const char* path, const char* mode) { return fopen_with("fopen", path, mode); }
FILE* fopen64(const char* path, const char* mode) { return fopen_with("fopen64", path, mode); }

ssize_t write(int fd, const void* buf, size_t n) {
  const ssize_t ok = budget(fd, n);
  if (ok < 0) return -1;
  return real<ssize_t (*)(int, const void*, size_t)>("write")(fd, buf, size_t(ok));
}

ssize_t writev(int fd, const struct iovec* iov, int count) {
  size_t n = 0;
  for (int i = 0; i < count; ++i) n += iov[i].iov_len;
  const ssize_t ok = budget(fd, n);
  if (ok < 0) return -1;
  if (size_t(ok) == n)
    return real<ssize_t (*)(int, const struct iovec*, int)>("writev")(fd, iov, count);
  // Cut short: the first `ok` bytes, as one write.
  ssize_t done = 0;
  for (int i = 0; i < count && done < ok; ++i) {
    const size_t part = std::min(iov[i].iov_len, size_t(ok - done));
    const ssize_t w =
        real<ssize_t (*)(int, const void*, size_t)>("write")(fd, iov[i].iov_base, part);
    if (w < 0) return done > 0 ? done : -1;
    done += w;
  }
  return done;
}

int close(int fd) {
  if (fd >= 0 && fd < kMaxFd) matched[fd] = false;
  return real<int (*)(int)>("close")(fd);
}

int fsync(int fd) {
  if (fd >= 0 && fd < kMaxFd && matched[fd] && op_is("fsync")) {
    errno = fault_errno();
    return -1;
  }
  return real<int (*)(int)>("fsync")(fd);
}

int fdatasync(int fd) {
  if (fd >= 0 && fd < kMaxFd && matched[fd] && op_is("fsync")) {
    errno = fault_errno();
    return -1;
  }
  return real<int (*)(int)>("fdatasync")(fd);
}

int rename(const char* from, const char* to) {
  if ((matches(from) || matches(to)) && op_is("rename")) {
    errno = fault_errno();
    return -1;
  }
  return real<int (*)(const char*, const char*)>("rename")(from, to);
}

}  // extern "C"
