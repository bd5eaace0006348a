#pragma once
/// Atomic result writing: content goes to "<path>.tmp.<pid>" and is renamed over `path`, so a
/// killed run never leaves a half-written file.
#include <string>

namespace rmpbench {

/// Writes `content` to `path` atomically (temp file + fsync + rename). Throws InputError on
/// failure.
void writeFileAtomic(const std::string& path, const std::string& content);
/// Appends one line (newline added) per call, each with its own write(): the line is in the file
/// (for readers, and after a kill of the process) when append returns. fdatasync (the line on
/// disk through a power loss) runs when `sync_interval_s` has passed since the last one (0: after
/// every line), on sync() and, best effort, on destruction; used for streamed JSONL results.
class LineAppender {
 public:
  /// Opens for append (creates the file).
  explicit LineAppender(const std::string& path, double sync_interval_s = 1.0);
  ~LineAppender();
  LineAppender(const LineAppender&) = delete;  // NOTE: owns a file descriptor.
  LineAppender& operator=(const LineAppender&) = delete;
  void append(const std::string& line);  ///< One write() of line+"\n" (see the class).
  void sync();                           ///< fdatasync now; ResourceError on failure.

 private:
  int fd_ = -1;
  std::string path_;
  double sync_interval_s_;
  double last_sync_s_;
};
/// Creates a directory (and parents); throws InputError naming it on failure.
void makeDirectories(const std::string& path);

}  // namespace rmpbench
