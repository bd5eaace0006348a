#pragma once
// The one test of MapOptions::cancel, read by every stage of buildMap (occupancy per i-plane and
// obstacle, the EDT per plane of each pass, and between the stages).
#include <atomic>

namespace rmpbench::detail {

/// True once `cancel` (null = never) is set; relaxed: a stop only needs to be seen soon.
inline bool cancelRequested(const std::atomic<bool>* cancel) {
  return cancel != nullptr && cancel->load(std::memory_order_relaxed);
}

}  // namespace rmpbench::detail
