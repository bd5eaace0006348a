#include "rmpbench/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"

namespace rmpbench {

namespace {
void writeAll(int fd, const std::string& data, const std::string& path) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ResourceError(path + ": write failed: " + std::strerror(errno));  // e.g. disk full
    }
    done += static_cast<size_t>(n);
  }
}
}  // namespace

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(path + ": cannot write: " + std::strerror(errno));
  try {
    writeAll(fd, content, path);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::fsync(fd) != 0) {  // a full disk may only show here
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    throw ResourceError(path + ": write failed: " + std::strerror(err));
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw InputError(path + ": rename failed: " + std::strerror(errno));
  }
}

LineAppender::LineAppender(const std::string& path, double sync_interval_s)
    : path_(path), sync_interval_s_(sync_interval_s), last_sync_s_(monotonicSeconds()) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path + ": cannot open for append: " + std::strerror(errno));
}

LineAppender::~LineAppender() {
  if (fd_ < 0) return;
  (void)::fdatasync(fd_);  // best effort: sync() reports failures
  ::close(fd_);
}

void LineAppender::sync() {
  if (::fdatasync(fd_) != 0 && errno != EINVAL)  // EINVAL: a pipe or special file, nothing to sync
    throw ResourceError(path_ + ": write failed: " + std::strerror(errno));
  last_sync_s_ = monotonicSeconds();
}

void LineAppender::append(const std::string& line) {
  // A failed write (a full disk) leaves no cut-off line: the file goes back to its last line end.
  const off_t end = ::lseek(fd_, 0, SEEK_END);
  try {
    writeAll(fd_, line + "\n", path_);
  } catch (...) {
    if (end >= 0 && ::ftruncate(fd_, end) != 0) {
      // nothing more to do: the reader drops a cut-off last line (docs/formats.md)
    }
    throw;
  }
  // One fdatasync per line made the disk the bottleneck of fast runs (~1.5 ms a line here).
  if (monotonicSeconds() - last_sync_s_ >= sync_interval_s_) sync();
}

void makeDirectories(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw InputError(path + ": cannot create directory: " + ec.message());
}

}  // namespace rmpbench
