#include "ftmr/io/output.hpp"

#include <memory>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <iostream>
#include <sys/stat.h>
#include <unistd.h>

#include "ftmr/io/interrupt.hpp"

namespace ftmr::io {
namespace fs = std::filesystem;

namespace {

std::string os_reason(int err) { return std::strerror(err); }

/// Closes and unlinks a temporary unless released; removed by the interrupt handler too.
struct TempFile {
  std::string path;
  int fd = -1;
  std::unique_ptr<PendingTemporary> pending;
  ~TempFile() {
    if (fd >= 0) ::close(fd);
    if (!path.empty()) ::unlink(path.c_str());
  }
};

}  // namespace

void write_file_atomic(const fs::path& target, std::string_view bytes) {
  const std::string where = target.string();
  if (target.filename().empty()) throw IoError(where + ": not a file name");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st))
    throw BadInput(where + ": exists and is not a regular file; refusing to replace it");
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");

  TempFile tmp;
  std::string tmpl = (dir / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  tmp.fd = ::mkstemp(tmpl.data());
  if (tmp.fd < 0) throw IoError(where + ": cannot create a temporary file in " + dir.string() + ": " + os_reason(errno));
  tmp.path = tmpl;
  tmp.pending = std::make_unique<PendingTemporary>(tmp.path.c_str());

  const char* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(tmp.fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(where + ": write failed: " + os_reason(errno) + " (nothing written)");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::fchmod(tmp.fd, 0644) != 0) throw IoError(where + ": chmod of the temporary failed: " + os_reason(errno));
  if (::fsync(tmp.fd) != 0) throw IoError(where + ": fsync failed: " + os_reason(errno) + " (nothing written)");
  const int fd = tmp.fd;
  tmp.fd = -1;
  if (::close(fd) != 0) throw IoError(where + ": close failed: " + os_reason(errno) + " (nothing written)");
  if (::rename(tmp.path.c_str(), where.c_str()) != 0)
    throw IoError(where + ": cannot rename the temporary onto it: " + os_reason(errno));
  tmp.path.clear();  // renamed: nothing to clean up
  tmp.pending.reset();
}

void check_output_file(const fs::path& target, std::string_view flag) {
  const std::string where = std::string(flag) + ": " + target.string();
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st))
    throw BadInput(where + ": exists and is not a regular file; refusing to replace it");
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw IoError(where + ": its directory " + dir.string() + " does not exist");
}

void ensure_directory(const fs::path& dir, std::string_view flag) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw BadInput(std::string(flag) + ": cannot create directory " + dir.string() +
                  (ec ? ": " + ec.message() : std::string(": exists and is not a directory")));
}

void write_stdout(std::string_view bytes) {
  std::cout.flush();
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size())
    throw IoError(std::string("standard output: write failed: ") + os_reason(errno));
  check_stdout();
}

void check_stdout() {
  std::cout.flush();
  errno = 0;
  const bool flush_failed = std::fflush(stdout) != 0;
  const int err = errno;
  if (flush_failed || std::ferror(stdout) || !std::cout)
    throw IoError(std::string("standard output: write failed") + (err ? ": " + os_reason(err) : std::string()) +
                  " (output lost)");
}

}  // namespace ftmr::io
