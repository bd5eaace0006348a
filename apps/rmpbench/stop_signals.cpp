// The stop handlers of `run` and `reproduce` (stop_signals.h).
#include "stop_signals.h"

#include <signal.h>
#include <sys/types.h>

#include <array>
#include <csignal>
#include <cstdio>

#include "rmpbench/core/json_check.h"

namespace rmpbench::cli {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signals{0};  // stop signals seen so far
// Process groups of the running children (reproduce's stages); 0 = a free slot.
std::array<std::atomic<pid_t>, kMaxChildren> g_children{};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free &&
                  std::atomic<pid_t>::is_always_lock_free,
              "the signal handler uses them");

void signalChildren(int sig) {
  for (const std::atomic<pid_t>& c : g_children) {
    const pid_t p = c.load();
    if (p > 0) kill(-p, sig);
  }
}

// Only async-signal-safe calls: atomics, kill, signal, raise.
extern "C" void onStopSignal(int sig) {
  const int n = g_signals.fetch_add(1) + 1;
  g_stop.store(true);
  if (n == 1) {
    signalChildren(SIGTERM);
    return;
  }
  signalChildren(SIGKILL);
  signal(sig, SIG_DFL);
  raise(sig);  // delivered when the handler returns: the default action ends the process
}

}  // namespace

std::atomic<bool>& stopRequested() { return g_stop; }

void installStopHandlers() {
  struct sigaction sa = {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a wait in progress returns EINTR and sees the stop
  struct sigaction old = {};
  const bool int_ignored = sigaction(SIGINT, nullptr, &old) == 0 && old.sa_handler == SIG_IGN;
  if (!int_ignored) sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigset_t stops;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);  // ignored: a pending one is discarded on unblocking
  sigaddset(&stops, SIGTERM);
  sigprocmask(SIG_UNBLOCK, &stops, nullptr);
  // A stop ends the read of a large input too (ReadStopped; the command exits 130).
  setJsonReadStop(&g_stop);
  // A closed stdout or stderr (`| head -1`, a `less` quit early) costs the output, not the run:
  // writes to it fail with EPIPE, which stdio drops, and the run goes on to its summary
  // (docs/architecture.md "Errors"). Inherited by reproduce's stages.
  signal(SIGPIPE, SIG_IGN);
}

bool stoppedBeforeAny(const char* what) {
  if (!g_stop.load()) return false;
  std::fprintf(stderr, "rmpbench: interrupted before any %s ran; nothing written\n", what);
  return true;
}

ChildGuard::ChildGuard() {
  sigset_t stops;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  sigprocmask(SIG_BLOCK, &stops, &old_mask_);
}

ChildGuard::~ChildGuard() { sigprocmask(SIG_SETMASK, &old_mask_, nullptr); }

bool ChildGuard::add(pid_t pid) {
  for (std::atomic<pid_t>& c : g_children) {
    pid_t free_slot = 0;
    if (c.compare_exchange_strong(free_slot, pid)) {
      if (g_stop.load()) kill(-pid, SIGTERM);  // the stop came before the child existed
      return true;
    }
  }
  return false;
}

void removeChild(pid_t pid) {
  for (std::atomic<pid_t>& c : g_children) {
    pid_t p = pid;
    if (c.compare_exchange_strong(p, 0)) return;
  }
}

}  // namespace rmpbench::cli
