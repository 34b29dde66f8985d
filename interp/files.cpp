// Whole-file reading and atomic (write-temp, fsync, rename) writing.
#include "interp/interp.hpp"

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fcntl.h>
#include <sys/stat.h>
#include <system_error>
#include <thread>
#include <unistd.h>

namespace evo {
namespace {

/// The description of an errno value (thread-safe, unlike strerror).
std::string describe(int err) { return std::generic_category().message(err); }

/// Throws the runtime_error "cannot VERB PATH: REASON".
[[noreturn]] void fail(const char* verb, const std::string& path, int err, const std::string& detail = {}) {
  throw std::runtime_error(std::string("cannot ") + verb + " " + path + ": " + (detail.empty() ? "" : detail + ": ") +
                           describe(err));
}

/// Writes all of `data` to `fd`, retrying on EINTR and short writes; returns 0 or errno.
int write_all(int fd, std::string_view data) {
  const char* p = data.data();
  size_t left = data.size();
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  return 0;
}

/// The directory part of `path` ("." if it has none).
std::string directory_of(const std::string& path) {
  size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view contents) {
  if (path.empty()) throw std::runtime_error("cannot write an empty path");
  // PATH.tmp.PID.N with the first N not already taken (O_EXCL makes this safe
  // against other threads and processes writing the same path).
  std::string tmp;
  int fd = -1;
  const std::string base = path + ".tmp." + std::to_string(static_cast<long>(::getpid())) + ".";
  for (unsigned n = 0; fd < 0; ++n) {
    tmp = base + std::to_string(n);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0 && (errno != EEXIST || n > 10000)) fail("write", path, errno, "creating " + tmp);
  }
  auto abandon = [&](int err, const std::string& what) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    fail("write", path, err, what);
  };
  if (int err = write_all(fd, contents)) abandon(err, "writing " + tmp);
  if (::fsync(fd) != 0) abandon(errno, "fsync of " + tmp);
  int rc = ::close(fd);
  fd = -1;
  if (rc != 0) abandon(errno, "closing " + tmp);
  // Test hook of tools/kill-test (docs/reliability.md): EVO_TEST_RENAME_DELAY_MS=N sleeps N ms
  // here, the temporary complete and not yet renamed, so that a SIGKILL can land mid-write.
  // Unset (always, outside that test) it does nothing.
  if (const char* delay = std::getenv("EVO_TEST_RENAME_DELAY_MS"))
    std::this_thread::sleep_for(std::chrono::milliseconds(std::atol(delay)));
  if (::rename(tmp.c_str(), path.c_str()) != 0) abandon(errno, "renaming " + tmp);
  // Make the rename durable. The file is already in place, so a failure here
  // is reported but leaves no temporary behind.
  std::string dir = directory_of(path);
  int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) fail("write", path, errno, "opening directory " + dir + " for fsync");
  int sync_rc = ::fsync(dfd);
  int sync_err = errno;
  ::close(dfd);
  if (sync_rc != 0 && sync_err != EINVAL) fail("write", path, sync_err, "fsync of directory " + dir);
}

std::string read_file(const std::string& path) {
  // O_NONBLOCK: opening a FIFO with no writer would otherwise block here forever; it is then
  // refused by the type check below. Regular files ignore the flag.
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail("read", path, errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    int err = errno;
    ::close(fd);
    fail("read", path, err);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    throw std::runtime_error("cannot read " + path + ": " + kind + "; expected a regular file");
  }
  auto too_big = [&] {
    ::close(fd);
    throw std::runtime_error("cannot read " + path + ": larger than the limit of " +
                             std::to_string(kMaxReadFileBytes >> 20) + " MiB");
  };
  if (static_cast<unsigned long long>(st.st_size) > kMaxReadFileBytes) too_big();
  std::string out;
  out.reserve(static_cast<size_t>(st.st_size));
  char buf[65536];
  for (;;) {
    ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      int err = errno;
      ::close(fd);
      fail("read", path, err);
    }
    if (n == 0) break;
    if (out.size() + static_cast<size_t>(n) > kMaxReadFileBytes) too_big();  // grew while read
    out.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  return out;
}

}  // namespace evo
