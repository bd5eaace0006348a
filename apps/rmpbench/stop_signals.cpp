// The stop handlers of `run` and `reproduce` (stop_signals.h).
#include "stop_signals.h"

#include <csignal>
#include <cstdio>

namespace rmpbench::cli {

namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler sets it");

extern "C" void onStopSignal(int) { g_stop.store(true); }

}  // namespace

std::atomic<bool>& stopRequested() { return g_stop; }

void installStopHandlers() {
  struct sigaction sa = {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  struct sigaction old = {};
  const bool int_ignored = sigaction(SIGINT, nullptr, &old) == 0 && old.sa_handler == SIG_IGN;
  if (!int_ignored) sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigset_t stops;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);  // ignored: a pending one is discarded on unblocking
  sigaddset(&stops, SIGTERM);
  sigprocmask(SIG_UNBLOCK, &stops, nullptr);
}

bool stoppedBeforeAny(const char* what) {
  if (!g_stop.load()) return false;
  std::fprintf(stderr, "rmpbench: interrupted before any %s ran; nothing written\n", what);
  return true;
}

}  // namespace rmpbench::cli
