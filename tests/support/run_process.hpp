#pragma once
// Runs an executable without a shell (posix_spawn with an argument vector) for the end-to-end
// tests of the CLIs (tests/apps): stdout and stderr captured in anonymous temporary files, or
// stdout sent to /dev/full or closed; extra environment entries; the exit code.
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

namespace ftmr::test {

enum class Stdout {
  kCapture,  ///< captured into RunResult::out
  kDevFull,  ///< opened on /dev/full (every write fails with ENOSPC)
  kClosed,   ///< file descriptor 1 closed
};

struct RunOptions {
  Stdout stdout_mode = Stdout::kCapture;
  /// "NAME=value" entries replacing (or adding to) the inherited environment, e.g. "PATH=/nonexistent".
  std::vector<std::string> env;
  /// > 0: send `signal` to the child this many seconds after the start (if it still runs).
  double signal_after_s = 0;
  int signal = 2;  ///< SIGINT
};

struct RunResult {
  int code = -1;  ///< exit status; 128 + signal if killed; -1 if the spawn failed
  std::string out, err;
};

/// Runs `exe` (a path, not searched on PATH) with `args` (argv[1..]); waits for it.
RunResult run_process(const std::string& exe, const std::vector<std::string>& args, const RunOptions& options = {});

/// True if an executable file `name` is in one of the directories of $PATH.
bool on_path(const std::string& name);

/// The path of the first executable file `name` in the directories of $PATH ("" if none).
std::string find_on_path(const std::string& name);

/// The words of `s` split at spaces (no quoting): for flag lists whose values have no spaces.
std::vector<std::string> words(const std::string& s);

/// The argument lists one after another.
std::vector<std::string> concat(std::initializer_list<std::vector<std::string>> parts);

/// The arguments separated by spaces, for messages.
std::string joined(const std::vector<std::string>& args);

/// The bytes of the file at `path` ("" if it cannot be read).
std::string slurp(const std::filesystem::path& path);

/// A fresh empty folder <temp>/ftmr_<tag>_<pid>/<name> (removed first if it exists).
std::filesystem::path scratch_dir(const std::string& tag, const std::string& name);

}  // namespace ftmr::test
