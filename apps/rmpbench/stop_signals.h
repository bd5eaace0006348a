#pragma once
/// The stop of the long commands (`run`, `reproduce`): the first SIGINT/SIGTERM asks them to stop
/// taking work and finish cleanly (exit 130, the message says how to continue); a second one
/// kills (docs/architecture.md "Errors"). `reproduce` runs its stages' child processes each
/// in its own process group and passes the stop on to them: the first signal as SIGTERM (each
/// child stops as it would on its own), the second as SIGKILL before the process itself ends. So
/// a signal sent to `reproduce` alone (`kill PID`, a batch scheduler) stops its children too, and
/// a terminal's Ctrl-C reaches each child exactly once.
#include <signal.h>
#include <sys/types.h>

#include <atomic>
#include <cstddef>

namespace rmpbench::cli {

/// Set by the first SIGINT/SIGTERM once installStopHandlers() ran; lock-free, so the handler may
/// set it.
std::atomic<bool>& stopRequested();

/// Installs the handlers and unblocks SIGINT and SIGTERM, so a stop already pending, or one
/// arriving before the work, is seen before anything is written. Called from the command's CLI11
/// preparse callback, as soon as the command line names it (before its options are read and its
/// input loaded: installed after the load, a Ctrl-C in those milliseconds once killed the process
/// with no message). A SIGINT ignored when rmpbench started (a background job of a
/// non-interactive shell, `nohup`-like launchers) stays ignored, as such a job expects; SIGTERM
/// is handled always. The handlers do not restart system calls: a `waitpid` in progress returns
/// EINTR, so the waiting loop sees the stop. A JSON read in progress (a world of a million
/// obstacles) sees it too and throws ReadStopped (setJsonReadStop). SIGPIPE is ignored: output
/// to a closed pipe is dropped and the command goes on (its records are the files it writes).
void installStopHandlers();

/// Where a stop came before any work: prints "rmpbench: interrupted before any WHAT ran; nothing
/// written" and returns true (the command then exits 130); false otherwise.
bool stoppedBeforeAny(const char* what);

/// At most this many children are passed the stop at once (callers run no more in parallel).
constexpr std::size_t kMaxChildren = 1024;

/// The scope of starting one child: SIGINT and SIGTERM are blocked from construction to
/// destruction, so a stop either comes before add() (add passes it on) or after (the handler
/// does), never in between. Start the child with an empty signal mask and its own process group
/// (posix_spawnattr POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP), then add() its pid.
class ChildGuard {
 public:
  ChildGuard();
  ~ChildGuard();
  ChildGuard(const ChildGuard&) = delete;
  ChildGuard& operator=(const ChildGuard&) = delete;
  /// Registers the child's process group for the stop; false when kMaxChildren run already.
  bool add(pid_t pid);

 private:
  sigset_t old_mask_;
};

/// Unregisters a child once it is reaped.
void removeChild(pid_t pid);

}  // namespace rmpbench::cli
