#pragma once
/// The world files of experiments, each read and parsed once per process (docs/architecture.md,
/// "World files"): the parse of an experiment reads a file's bytes once, hashes them (the world's
/// identity in the resolved experiment) and parses the world from the same bytes; the preflight
/// and the trials use that world, never the file again.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "rmpbench/worlds/world.h"

namespace rmpbench {

class JsonIn;

/// A world file as one read found it.
struct LoadedWorldFile {
  std::string hash;  ///< FNV-1a 64 of its bytes, 16 hex digits (WorldSpec::file_hash)
  World world;       ///< parsed from those bytes
};

/// The world files parseExperiment read, by path as resolved, each with the file's identity
/// when it was read (device, inode, size, modification time): a later parse that names a file
/// again (sharing this cache) gets that read unless the file changed since, and then reads it
/// again. Thread-safe. One per parse unless the caller shares it (`rmpbench reproduce` parses
/// each experiment once per planner to learn which ones this build accepts, then to run).
class WorldFileCache {
 public:
  /// The world file `file`. `where` (its entry of "world.files") names the refusals of a file
  /// that is no regular file or cannot be opened ("world.files[0]: cannot read world file
  /// 'w.json' (no such regular file)"); the read's and the parse's errors name the file as every
  /// JSON input's do ("w.json: too large for a JSON input ...", "w.json: geometry: ...").
  std::shared_ptr<const LoadedWorldFile> load(const JsonIn& where, const std::string& file);
  /// Files read and parsed so far (a file served from an earlier read not counted).
  size_t reads() const;

 private:
  struct Identity {
    uint64_t device = 0, inode = 0, size = 0;
    int64_t mtime_s = 0, mtime_ns = 0;
    bool operator==(const Identity& o) const;
  };
  struct Entry {
    Identity identity;
    std::shared_ptr<const LoadedWorldFile> loaded;
  };
  mutable std::mutex mu_;
  std::map<std::string, Entry> entries_;
  size_t reads_ = 0;
};

}  // namespace rmpbench
