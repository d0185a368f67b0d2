// Interrupt handling of the CLIs (include/ftmr/io/interrupt.hpp). The handler only uses
// async-signal-safe calls (unlink, write, signal, raise) on data prepared in advance.
#include "ftmr/io/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <cstring>
#include <unistd.h>

namespace ftmr::io {
namespace {

constexpr int kSlots = 32;
constexpr size_t kPathMax = 4096;

struct Slot {
  std::atomic<int> state{0};  ///< 0 free, 1 being filled, 2 registered
  char path[kPathMax];
};
Slot g_slots[kSlots];
char g_prog[128] = "ftmr";

void say(const char* s) noexcept {
  size_t n = std::strlen(s);
  while (n > 0) {
    const ssize_t w = ::write(STDERR_FILENO, s, n);
    if (w <= 0) return;
    s += w;
    n -= static_cast<size_t>(w);
  }
}

extern "C" void on_interrupt(int sig) {
  int removed = 0;
  for (Slot& s : g_slots)
    if (s.state.load() == 2 && ::unlink(s.path) == 0) ++removed;
  say(g_prog);
  say(sig == SIGINT ? ": interrupted by SIGINT" : ": interrupted by SIGTERM");
  say(removed > 0 ? ": unfinished output removed; files already written are complete\n"
                  : ": files already written are complete, the rest was not written\n");
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void install_interrupt_handlers(std::string_view prog) noexcept {
  const size_t n = prog.size() < sizeof(g_prog) - 1 ? prog.size() : sizeof(g_prog) - 1;
  std::memcpy(g_prog, prog.data(), n);
  g_prog[n] = '\0';
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

PendingTemporary::PendingTemporary(const char* path) noexcept {
  if (!path || std::strlen(path) >= kPathMax) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::strcpy(g_slots[i].path, path);
      g_slots[i].state.store(2);
      slot_ = i;
      return;
    }
  }
}

void PendingTemporary::release() noexcept {
  if (slot_ >= 0) g_slots[slot_].state.store(0);
  slot_ = -1;
}

PendingTemporary::~PendingTemporary() { release(); }

}  // namespace ftmr::io
