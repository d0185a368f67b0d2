#pragma once
// SIGINT / SIGTERM during a run: temporaries of unfinished atomic writes are removed, one line on
// stderr says what happened ("interrupted by SIGINT: ... files already written are complete"),
// and the process ends with the signal's default action (exit status 128 + signal in a shell).
// Every output file is written to a temporary and renamed (output.hpp), so an interrupted run
// leaves each target either as it was before or complete, never partial.
#include <string_view>

namespace ftmr::io {

/// Installs the handlers (run_cli does, with its program name). Idempotent.
void install_interrupt_handlers(std::string_view prog) noexcept;

/// Registers a temporary file the handler must remove if the process is interrupted while it
/// exists; unregistered by the destructor (or release()). At most 32 at a time (more are not
/// tracked, and then only the ordinary cleanup applies). Async-signal-safe bookkeeping.
class PendingTemporary {
 public:
  explicit PendingTemporary(const char* path) noexcept;
  ~PendingTemporary();
  PendingTemporary(const PendingTemporary&) = delete;
  PendingTemporary& operator=(const PendingTemporary&) = delete;
  void release() noexcept;

 private:
  int slot_ = -1;
};

}  // namespace ftmr::io
