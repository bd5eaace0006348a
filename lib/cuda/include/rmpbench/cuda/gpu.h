#pragma once
/// GPU backend entry points that need no CUDA headers: availability, device facts, and the
/// stream handle every GPU object takes (injected, so callers can overlap work).
#include <string>

namespace rmpbench {

/// True if a CUDA device can be used; otherwise false and, if `why` is set, a one-line reason.
bool gpuAvailable(std::string* why = nullptr);

/// Facts about the current CUDA device, for result files.
struct GpuInfo {
  std::string name;             ///< e.g. "NVIDIA H100 80GB HBM3"
  std::string driver_version;   ///< CUDA driver API version, e.g. "13.0"
  std::string runtime_version;  ///< CUDA runtime the library was built with
  std::string nvidia_driver;    ///< kernel driver version (from /proc), "" if unknown
  int compute_major = 0, compute_minor = 0;
  int multiprocessors = 0;
  double memory_gib = 0;
};

/// Facts about device 0. ResourceError if no GPU is usable (message says why).
GpuInfo gpuInfo();

/// Throws ResourceError ("--device gpu: <why>") unless a GPU is usable.
void requireGpu(const std::string& what = "GPU backend");

/// Owns a CUDA stream (non-blocking). Handed to GPU objects by reference: they enqueue on it.
/// NOTE: copies are deleted because two owners would destroy the same stream handle.
class GpuStream {
 public:
  GpuStream();  ///< ResourceError if no GPU is usable
  ~GpuStream();
  GpuStream(const GpuStream&) = delete;
  GpuStream& operator=(const GpuStream&) = delete;
  /// The cudaStream_t, as an opaque pointer (cast in code that includes CUDA headers).
  void* handle() const { return stream_; }
  /// Blocks until all work enqueued on the stream has finished.
  void synchronize() const;

 private:
  void* stream_ = nullptr;
};

}  // namespace rmpbench
