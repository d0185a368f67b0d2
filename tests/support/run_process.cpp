#include "run_process.hpp"

#include <chrono>
#include <csignal>
#include <thread>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace ftmr::test {
namespace {

/// An anonymous temporary file (unlinked at once), read back after the child exits.
class TempFile {
 public:
  TempFile() {
    const char* dir = std::getenv("TMPDIR");
    std::string path = std::string(dir && *dir ? dir : "/tmp") + "/ftmr_run_XXXXXX";
    fd_ = ::mkostemp(path.data(), O_CLOEXEC);  // dup2 in the child clears the flag
    if (fd_ >= 0) ::unlink(path.c_str());
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  int fd() const { return fd_; }
  std::string read_all() const {
    std::string s;
    if (fd_ < 0 || ::lseek(fd_, 0, SEEK_SET) != 0) return s;
    char buf[4096];
    for (ssize_t n; (n = ::read(fd_, buf, sizeof buf)) != 0;) {
      if (n < 0) {
        if (errno == EINTR) continue;
        break;
      }
      s.append(buf, static_cast<size_t>(n));
    }
    return s;
  }

 private:
  int fd_ = -1;
};

std::string env_name(const std::string& entry) { return entry.substr(0, entry.find('=')); }

}  // namespace

RunResult run_process(const std::string& exe, const std::vector<std::string>& args, const RunOptions& options) {
  RunResult r;
  TempFile out, err;
  if (out.fd() < 0 || err.fd() < 0) return r;

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  switch (options.stdout_mode) {
    case Stdout::kCapture: posix_spawn_file_actions_adddup2(&fa, out.fd(), 1); break;
    case Stdout::kDevFull: posix_spawn_file_actions_addopen(&fa, 1, "/dev/full", O_WRONLY, 0); break;
    case Stdout::kClosed: posix_spawn_file_actions_addclose(&fa, 1); break;
  }
  posix_spawn_file_actions_adddup2(&fa, err.fd(), 2);

  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  // The inherited environment with the entries of options.env replaced or added.
  std::vector<std::string> env_store;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    bool replaced = false;
    for (const std::string& o : options.env) replaced = replaced || env_name(o) == env_name(entry);
    if (!replaced) env_store.push_back(entry);
  }
  env_store.insert(env_store.end(), options.env.begin(), options.env.end());
  std::vector<char*> envp;
  for (std::string& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);

  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (spawned != 0) return r;
  int status = 0;
  bool reaped = false;
  if (options.signal_after_s > 0) {
    // Poll until the child ends or the delay has passed, then send the signal once.
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.signal_after_s);
    for (;;) {
      const pid_t w = ::waitpid(pid, &status, WNOHANG);
      if (w == pid) {
        reaped = true;
        break;
      }
      if (std::chrono::steady_clock::now() >= until) {
        ::kill(pid, options.signal);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  while (!reaped && ::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = out.read_all();
  r.err = err.read_all();
  return r;
}

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::istringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string file = (dir.empty() ? std::string(".") : dir) + "/" + name;
    struct stat st {};
    if (::stat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(file.c_str(), X_OK) == 0) return file;
  }
  return "";
}

bool on_path(const std::string& name) { return !find_on_path(name).empty(); }

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string w; in >> w;) v.push_back(w);
  return v;
}

std::vector<std::string> concat(std::initializer_list<std::vector<std::string>> parts) {
  std::vector<std::string> v;
  for (const auto& p : parts) v.insert(v.end(), p.begin(), p.end());
  return v;
}

std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += (s.empty() ? "" : " ") + a;
  return s;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::filesystem::path scratch_dir(const std::string& tag, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / ("ftmr_" + tag + "_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace ftmr::test
