// Tests of read_file and write_file_atomic.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "interp/interp.hpp"

using namespace evo;
namespace fs = std::filesystem;

namespace {

/// A fresh directory under the system temp dir, removed at scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "evo-files-XXXXXX").string();
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    REQUIRE(mkdtemp(buf.data()) != nullptr);
    path = buf.data();
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  /// Names of the directory's entries.
  std::vector<std::string> entries() const {
    std::vector<std::string> r;
    for (const auto& e : fs::directory_iterator(path)) r.push_back(e.path().filename().string());
    return r;
  }
};

}  // namespace

TEST_CASE("write_file_atomic creates and replaces content, leaving no temp files", "[files]") {
  TempDir dir;
  std::string p = (dir.path / "run.gp").string();
  write_file_atomic(p, "first version\n");
  CHECK(read_file(p) == "first version\n");
  write_file_atomic(p, "second");
  CHECK(read_file(p) == "second");
  write_file_atomic(p, "");
  CHECK(read_file(p).empty());
  std::string big(3 * 1024 * 1024 + 17, 'x');
  big[12345] = '\0';  // binary-safe
  write_file_atomic(p, big);
  CHECK(read_file(p) == big);
  CHECK(dir.entries() == std::vector<std::string>{"run.gp"});
}

TEST_CASE("write_file_atomic leaves no temp file when a stale one exists", "[files]") {
  TempDir dir;
  std::string p = (dir.path / "a.txt").string();
  // A stale temp name from this very process: the writer must pick another and not touch it.
  std::string stale = p + ".tmp." + std::to_string(static_cast<long>(getpid())) + ".0";
  write_file_atomic(stale, "stale");
  write_file_atomic(p, "fresh");
  CHECK(read_file(p) == "fresh");
  CHECK(read_file(stale) == "stale");
  CHECK(dir.entries().size() == 2);
}

TEST_CASE("write_file_atomic fails cleanly on a missing directory", "[files]") {
  TempDir dir;
  std::string p = (dir.path / "no-such-dir" / "out.gp").string();
  try {
    write_file_atomic(p, "x");
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains(p));
    CHECK_THAT(std::string(e.what()), Catch::Contains("No such file or directory"));
  }
  CHECK(dir.entries().empty());
}

TEST_CASE("write_file_atomic onto a directory fails and removes its temp file", "[files]") {
  TempDir dir;
  fs::create_directory(dir.path / "taken");
  std::string p = (dir.path / "taken").string();
  try {
    write_file_atomic(p, "x");
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains(p));
  }
  CHECK(dir.entries() == std::vector<std::string>{"taken"});
}

TEST_CASE("read_file of a missing file names the path", "[files]") {
  TempDir dir;
  std::string p = (dir.path / "missing.gp").string();
  try {
    read_file(p);
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains(p));
    CHECK_THAT(std::string(e.what()), Catch::Contains("No such file or directory"));
  }
  CHECK_THROWS_WITH(read_file(dir.path.string()), Catch::Contains(dir.path.string()));  // a directory
}

TEST_CASE("read_file reads only regular files: a FIFO and a device are refused at once, named", "[files]") {
  TempDir dir;
  const std::string fifo = (dir.path / "pipe.gp").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // Without a writer, opening a FIFO for reading would block forever: this must return.
  CHECK_THROWS_WITH(read_file(fifo), Catch::Contains(fifo) && Catch::Contains("a FIFO; expected a regular file"));
  CHECK_THROWS_WITH(read_file("/dev/zero"), Catch::Contains("/dev/zero") && Catch::Contains("a character device"));
  CHECK_THROWS_WITH(read_file(dir.path.string()), Catch::Contains("a directory"));
}

TEST_CASE("read_file refuses a file past kMaxReadFileBytes, naming it", "[files]") {
  TempDir dir;
  const std::string big = (dir.path / "big.gp").string();
  // A sparse file: no disk space used.
  write_file_atomic(big, "");
  REQUIRE(::truncate(big.c_str(), static_cast<off_t>(kMaxReadFileBytes) + 1) == 0);
  CHECK_THROWS_WITH(read_file(big), Catch::Contains(big) && Catch::Contains("larger than the limit of 256 MiB"));
}
