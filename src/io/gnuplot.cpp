#include "ftmr/io/gnuplot.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ftmr/io/output.hpp"

extern char** environ;

namespace ftmr::io {
namespace fs = std::filesystem;

namespace {

/// Output of one child process run.
struct ChildResult {
  bool started = false;
  int exit_code = -1;
  std::string out, err;
  std::string why;  ///< reason it did not start
};

/// Runs `gnuplot` with stdin from `stdin_fd`, capturing stdout and stderr (poll loop, so a large
/// SVG never blocks on a full pipe).
ChildResult run_gnuplot_child(int stdin_fd) {
  ChildResult r;
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0) {
    r.why = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  if (::pipe(err_pipe) != 0) {
    r.why = std::string("pipe: ") + std::strerror(errno);
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    return r;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, stdin_fd, 0);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  posix_spawn_file_actions_addclose(&fa, out_pipe[0]);
  posix_spawn_file_actions_addclose(&fa, err_pipe[0]);
  char arg0[] = "gnuplot";
  char* argv[] = {arg0, nullptr};
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, "gnuplot", &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (rc != 0) {
    r.why = std::string("cannot start gnuplot: ") + std::strerror(rc);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    return r;
  }
  r.started = true;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open = 2;
  char buf[65536];
  while (open > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[k].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[k]->append(buf, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[k].fd);
        fds[k].fd = -1;
        --open;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return r;
}

std::string first_lines(const std::string& s, int n) {
  std::string out;
  std::istringstream in(s);
  std::string line;
  for (int k = 0; k < n && std::getline(in, line); ++k) out += (k ? " | " : "") + line;
  return out;
}

}  // namespace

bool gnuplot_available() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string p(path);
  size_t start = 0;
  while (start <= p.size()) {
    const size_t end = p.find(':', start);
    std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (dir.empty()) dir = ".";
    const std::string exe = dir + "/gnuplot";
    struct stat st {};
    if (::stat(exe.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(exe.c_str(), X_OK) == 0) return true;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return false;
}

const char* to_string(PlotStatus s) {
  switch (s) {
    case PlotStatus::kWritten: return "written";
    case PlotStatus::kNoGnuplot: return "no_gnuplot";
    case PlotStatus::kGnuplotFailed: return "gnuplot_failed";
  }
  return "unknown";
}

std::string gnuplot_datablock(std::string_view name, std::string_view csv) {
  std::string s = "$" + std::string(name) + " << FTMR_END_OF_DATA\n";
  size_t start = 0;
  while (start < csv.size()) {
    size_t end = csv.find('\n', start);
    if (end == std::string_view::npos) end = csv.size();
    std::string_view line = csv.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!line.empty() && line.front() != '#') {
      s.append(line);
      s += '\n';
    }
    start = end + 1;
  }
  return s + "FTMR_END_OF_DATA\n";
}

PlotReport write_svg_plot(const fs::path& target, std::string_view script, int width, int height) {
  PlotReport rep;
  if (!gnuplot_available()) {
    rep.status = PlotStatus::kNoGnuplot;
    rep.message = "gnuplot not found on PATH";
    return rep;
  }
  // Private script file (0600) in the temporary directory; unlinked at once after open, so
  // nothing is left behind whatever happens next.
  const char* tmpdir = std::getenv("TMPDIR");
  std::string tmpl = std::string(tmpdir && *tmpdir ? tmpdir : "/tmp") + "/ftmr-gnuplot.XXXXXX";
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) {
    rep.message = std::string("cannot create a temporary script: ") + std::strerror(errno);
    return rep;
  }
  ::unlink(tmpl.c_str());
  std::ostringstream full;
  full << "set encoding utf8\n"  // titles hold UTF-8 (phi, theta): written as text, drawn by a font that has them
       << "set terminal svg size " << width << "," << height << " dynamic enhanced font 'sans,12'\n"
       << "set output\n"
       << script << "\n";
  const std::string text = full.str();
  size_t off = 0;
  while (off < text.size()) {
    const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      rep.message = std::string("cannot write the temporary script: ") + std::strerror(errno);
      ::close(fd);
      return rep;
    }
    off += static_cast<size_t>(n);
  }
  ::lseek(fd, 0, SEEK_SET);
  const ChildResult r = run_gnuplot_child(fd);
  ::close(fd);
  if (!r.started) {
    rep.message = r.why;
    return rep;
  }
  const bool looks_like_svg = r.out.find("<svg") != std::string::npos && r.out.find("</svg>") != std::string::npos;
  if (r.exit_code != 0 || !looks_like_svg) {
    rep.message = "gnuplot exited with " + std::to_string(r.exit_code) +
                  (looks_like_svg ? std::string() : std::string(", no SVG on its output")) +
                  (r.err.empty() ? std::string() : ": " + first_lines(r.err, 3));
    return rep;
  }
  write_file_atomic(target, r.out);
  rep.status = PlotStatus::kWritten;
  return rep;
}

}  // namespace ftmr::io
