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
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("read", path, errno);
  std::string out;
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
    out.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  return out;
}

}  // namespace evo
