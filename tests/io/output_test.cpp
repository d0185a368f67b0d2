// write_file_atomic / ensure_directory: the target is either the old file or the complete new
// one; temporaries never survive; non-regular targets are never replaced.
#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ftmr/io/output.hpp"

namespace fs = std::filesystem;
using ftmr::io::IoError;
using ftmr::io::write_file_atomic;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ftmr_io_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Number of entries in `d` (a leftover temporary shows up here).
size_t entries(const fs::path& d) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    (void)e;
    ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("write_file_atomic writes, replaces, and leaves only the target", "[io][output]") {
  const fs::path d = fresh_dir("write");
  write_file_atomic(d / "a.json", "first\n");
  CHECK(slurp(d / "a.json") == "first\n");
  write_file_atomic(d / "a.json", std::string(100000, 'x'));
  CHECK(slurp(d / "a.json") == std::string(100000, 'x'));
  CHECK(entries(d) == 1);
  struct stat st {};
  REQUIRE(::stat((d / "a.json").c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0644);
  fs::remove_all(d);
}

TEST_CASE("write_file_atomic refuses a target that is not a regular file", "[io][output]") {
  const fs::path d = fresh_dir("refuse");
  fs::create_directory(d / "sub");
  CHECK_THROWS_AS(write_file_atomic(d / "sub", "x"), ftmr::io::BadInput);
  CHECK(fs::is_directory(d / "sub"));
  REQUIRE(::mkfifo((d / "fifo").c_str(), 0600) == 0);
  CHECK_THROWS_WITH(write_file_atomic(d / "fifo", "x"), Catch::Contains("not a regular file"));
  CHECK(fs::is_fifo(d / "fifo"));
  write_file_atomic(d / "real", "r");
  fs::create_symlink(d / "real", d / "link");
  CHECK_THROWS_AS(write_file_atomic(d / "link", "x"), ftmr::io::BadInput);
  CHECK(fs::is_symlink(d / "link"));
  CHECK(slurp(d / "real") == "r");
  CHECK(entries(d) == 4);  // sub, fifo, real, link: no temporary left
  fs::remove_all(d);
}

TEST_CASE("write_file_atomic into a missing directory fails naming the target", "[io][output]") {
  const fs::path d = fresh_dir("missing");
  CHECK_THROWS_WITH(write_file_atomic(d / "no" / "x.json", "x"), Catch::Contains((d / "no" / "x.json").string()));
  fs::remove_all(d);
}

TEST_CASE("a write that fails part-way keeps the old file and removes the temporary", "[io][output]") {
  // RLIMIT_FSIZE makes write(2) fail with EFBIG after 4 KiB: the same code path as ENOSPC.
  const fs::path d = fresh_dir("partial");
  write_file_atomic(d / "out.csv", "old\n");
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  REQUIRE(::getrlimit(RLIMIT_FSIZE, &old) == 0);
  rlimit small = old;
  small.rlim_cur = 4096;
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
  bool threw = false;
  try {
    write_file_atomic(d / "out.csv", std::string(1 << 20, 'y'));
  } catch (const IoError& e) {
    threw = true;
    CHECK(std::string(e.what()).find("out.csv") != std::string::npos);
  }
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &old) == 0);
  CHECK(threw);
  CHECK(slurp(d / "out.csv") == "old\n");
  CHECK(entries(d) == 1);
  fs::remove_all(d);
}

TEST_CASE("ensure_directory creates parents and rejects a file", "[io][output]") {
  const fs::path d = fresh_dir("dirs");
  ftmr::io::ensure_directory(d / "a" / "b", "--out");
  CHECK(fs::is_directory(d / "a" / "b"));
  write_file_atomic(d / "f", "x");
  CHECK_THROWS_AS(ftmr::io::ensure_directory(d / "f", "--out"), ftmr::io::BadInput);
  CHECK_THROWS_WITH(ftmr::io::ensure_directory(d / "f", "--out"), Catch::StartsWith("--out: cannot create directory"));
  fs::remove_all(d);
}

namespace {
unsigned mode_of(const fs::path& p) {
  struct stat st {};
  REQUIRE(::stat(p.c_str(), &st) == 0);
  return st.st_mode & 07777;
}
}  // namespace

TEST_CASE("write_file_atomic: a new file gets 0666 less the umask, a replaced file keeps its mode", "[io][output]") {
  // Expected modes: open(2) with O_CREAT and mode 0666 gives 0666 & ~umask (POSIX), so 0600 under
  // umask 077 and 0644 under 022; a replaced file keeps the mode it had (here set by chmod).
  const fs::path d = fresh_dir("modes");
  const mode_t old = ::umask(077);
  write_file_atomic(d / "private.json", "{}\n");
  ::umask(022);
  write_file_atomic(d / "shared.json", "{}\n");
  CHECK(mode_of(d / "private.json") == 0600);
  CHECK(mode_of(d / "shared.json") == 0644);
  REQUIRE(::chmod((d / "shared.json").c_str(), 0640) == 0);
  write_file_atomic(d / "shared.json", "{\"again\": 1}\n");
  CHECK(mode_of(d / "shared.json") == 0640);
  CHECK(slurp(d / "shared.json") == "{\"again\": 1}\n");
  ::umask(old);
  fs::remove_all(d);
}

TEST_CASE("check_output_file / ensure_directory find an unwritable place before the work", "[io][output]") {
  // /proc is a directory in which no file can be created (not even by root): the probe fails.
  CHECK_THROWS_WITH(ftmr::io::check_output_file("/proc/ftmr_timings.json", "--timings"),
                    Catch::StartsWith("--timings: /proc/ftmr_timings.json: cannot create a file in /proc"));
  CHECK_THROWS_AS(ftmr::io::check_output_file("/no/such/dir/t.json", "--timings"), IoError);
  const fs::path d = fresh_dir("probe");
  CHECK_NOTHROW(ftmr::io::check_output_file(d / "t.json", "--timings"));
  CHECK(entries(d) == 0);  // the probe leaves nothing behind
  fs::remove_all(d);
}
