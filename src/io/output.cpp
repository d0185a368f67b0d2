#include "ftmr/io/output.hpp"

#include <memory>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <iostream>
#include <sys/stat.h>
#include <unistd.h>

#include "ftmr/io/escape.hpp"
#include "ftmr/io/interrupt.hpp"

namespace ftmr::io {
namespace fs = std::filesystem;

namespace {

std::string os_reason(int err) { return std::strerror(err); }

/// The process umask, read without changing it (Linux: the "Umask:" line of /proc/self/status,
/// read at each write, so a umask set later is honoured); where that is unavailable, umask() is
/// set and restored.
mode_t process_umask() {
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    unsigned value = 0;
    bool found = false;
    while (!found && std::fgets(line, sizeof line, f)) found = std::sscanf(line, "Umask: %o", &value) == 1;
    std::fclose(f);
    if (found) return static_cast<mode_t>(value & 0777);
  }
  const mode_t m = ::umask(022);
  ::umask(m);
  return m;
}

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

/// IoError unless a file can be created in `dir` (creates and removes a temporary: catches a
/// read-only file system and missing permissions, whoever runs it).
void probe_writable(const fs::path& dir, const std::string& where) {
  std::string probe = (dir / ".ftmr-write-probe.XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0)
    throw IoError(where + ": cannot create a file in " + dir.string() + ": " + os_reason(errno) +
                  " (checked before the work)");
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace

void write_file_atomic(const fs::path& target, std::string_view bytes) {
  const std::string where = target.string();
  if (target.filename().empty()) throw IoError(where + ": not a file name");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st))
    throw BadInput(where + ": exists and is not a regular file; refusing to replace it");
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");

  // The mode of the result: that of the file it replaces, else 0666 less the umask (as open(2) with
  // O_CREAT would give); mkstemp itself creates 0600.
  mode_t mode = static_cast<mode_t>(0666 & ~process_umask());
  struct stat old_stat {};
  if (!ec && fs::is_regular_file(st) && ::stat(where.c_str(), &old_stat) == 0) mode = old_stat.st_mode & 07777;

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
  if (::fchmod(tmp.fd, mode) != 0) throw IoError(where + ": chmod of the temporary failed: " + os_reason(errno));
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
  probe_writable(dir, where);
}

void ensure_directory(const fs::path& dir, std::string_view flag) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw BadInput(std::string(flag) + ": cannot create directory " + dir.string() +
                  (ec ? ": " + ec.message() : std::string(": exists and is not a directory")));
  probe_writable(dir, std::string(flag) + ": " + dir.string());
}

void write_stdout(std::string_view raw) {
  std::cout.flush();
  const std::string bytes = terminal_safe(raw);
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size())
    throw IoError(std::string("standard output: write failed: ") + os_reason(errno));
  check_stdout();
}

namespace {

/// A stream buffer in front of stderr's: collects bytes and forwards them through terminal_safe at
/// each newline and each flush (std::cerr is unit-buffered, so that is after every insertion). A
/// trailing 0xc2 is held back until the next byte, so a C1 control split across writes is seen.
class TerminalSafeBuf final : public std::streambuf {
 public:
  explicit TerminalSafeBuf(std::streambuf* out) : out_(out) {}

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    pending_ += traits_type::to_char_type(c);
    if (c == '\n') forward(false);
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    pending_.append(s, static_cast<size_t>(n));
    if (pending_.find('\n') != std::string::npos) forward(false);
    return n;
  }
  int sync() override {
    forward(true);
    return out_->pubsync();
  }

 private:
  void forward(bool all) {
    size_t n = pending_.size();
    if (!all) n = pending_.rfind('\n') + 1;
    else if (n > 0 && static_cast<unsigned char>(pending_[n - 1]) == 0xc2) --n;
    if (n == 0) return;
    const std::string safe = terminal_safe(std::string_view(pending_).substr(0, n));
    out_->sputn(safe.data(), static_cast<std::streamsize>(safe.size()));
    pending_.erase(0, n);
  }
  std::streambuf* out_;
  std::string pending_;
};

}  // namespace

void make_stderr_terminal_safe() {
  // Never destroyed: std::cerr is flushed after static destructors have run.
  static TerminalSafeBuf* const err = new TerminalSafeBuf(std::cerr.rdbuf());
  static TerminalSafeBuf* const log = new TerminalSafeBuf(std::clog.rdbuf());
  std::cerr.rdbuf(err);
  std::clog.rdbuf(log);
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
