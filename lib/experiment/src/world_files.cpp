#include "rmpbench/experiment/world_files.h"

#include <sys/stat.h>

#include <cstdio>
#include <fstream>

#include "rmpbench/core/fnv.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench {

bool WorldFileCache::Identity::operator==(const Identity& o) const {
  return device == o.device && inode == o.inode && size == o.size && mtime_s == o.mtime_s &&
         mtime_ns == o.mtime_ns;
}

std::shared_ptr<const LoadedWorldFile> WorldFileCache::load(const JsonIn& where,
                                                            const std::string& file) {
  // A regular file (the link's target): not a directory, FIFO or device (/dev/zero would never
  // end). Its identity is taken before the read, so a file changed while it is read differs from
  // it at the next look.
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    where.fail("cannot read world file '" + file + "' (no such regular file)");
  const Identity id{static_cast<uint64_t>(st.st_dev), static_cast<uint64_t>(st.st_ino),
                    static_cast<uint64_t>(st.st_size), static_cast<int64_t>(st.st_mtim.tv_sec),
                    static_cast<int64_t>(st.st_mtim.tv_nsec)};
  {
    std::lock_guard<std::mutex> lock(mu_);
    const auto it = entries_.find(file);
    if (it != entries_.end() && it->second.identity == id) return it->second.loaded;
  }
  if (!std::ifstream(file, std::ios::binary)) where.fail("cannot read world file '" + file + "'");
  auto loaded = std::make_shared<LoadedWorldFile>();
  nlohmann::json doc;
  {  // the bytes are hashed and parsed, then let go before the world is built from the document
    const std::string bytes = readJsonText(file);
    loaded->hash = fnv1aHex(bytes);
    doc = parseJson(bytes, file);
  }
  loaded->world = worldFromJson(doc, file);
  std::lock_guard<std::mutex> lock(mu_);
  entries_[file] = {id, loaded};
  ++reads_;
  return loaded;
}

size_t WorldFileCache::reads() const {
  std::lock_guard<std::mutex> lock(mu_);
  return reads_;
}

}  // namespace rmpbench
