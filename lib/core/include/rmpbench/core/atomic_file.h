#pragma once
/// Atomic result writing: content goes to "<path>.tmp.<pid>" and is renamed over `path`, so a
/// killed run never leaves a half-written file.
#include <string>

namespace rmpbench {

/// Writes `content` to `path` atomically (temp file + fsync + rename). Throws InputError on
/// failure.
void writeFileAtomic(const std::string& path, const std::string& content);
/// Appends one line (newline added) and flushes it to disk; used for streamed JSONL results.
class LineAppender {
 public:
  explicit LineAppender(const std::string& path);  ///< Opens for append (creates the file).
  ~LineAppender();
  LineAppender(const LineAppender&) = delete;  // NOTE: owns a file descriptor.
  LineAppender& operator=(const LineAppender&) = delete;
  void append(const std::string& line);  ///< One write() of line+"\n", then fdatasync.
 private:
  int fd_ = -1;
  std::string path_;
};
/// Creates a directory (and parents); throws InputError naming it on failure.
void makeDirectories(const std::string& path);

}  // namespace rmpbench
