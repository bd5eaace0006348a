#pragma once
/// The stop of the long commands (`run`, `reproduce`): the first SIGINT/SIGTERM asks them to stop
/// taking work and finish cleanly (exit 130, the message says how to continue); a second one
/// kills (docs/architecture.md "Exit codes").
#include <atomic>

namespace rmpbench::cli {

/// Set by the first SIGINT/SIGTERM once installStopHandlers() ran; lock-free, so the handler may
/// set it.
std::atomic<bool>& stopRequested();

/// Installs the handlers (SA_RESETHAND: a second signal kills) and unblocks SIGINT and SIGTERM,
/// so a stop already pending, or one arriving before the work, is seen before anything is
/// written. Called from the command's CLI11 preparse callback, as soon as the command line names
/// it (before its options are read and its input loaded: installed after the load, a Ctrl-C in
/// those milliseconds once killed the process with no message). A SIGINT ignored when rmpbench
/// started (a background job of a non-interactive shell, `nohup`-like launchers) stays ignored,
/// as such a job expects; SIGTERM is handled always.
void installStopHandlers();

/// Where a stop came before any work: prints "rmpbench: interrupted before any WHAT ran; nothing
/// written" and returns true (the command then exits 130); false otherwise.
bool stoppedBeforeAny(const char* what);

}  // namespace rmpbench::cli
