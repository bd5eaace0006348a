#pragma once
/// Internal CUDA helpers of rmpb_cuda (never included by public headers): the CUDA_CHECK macro
/// and RAII owners of streams, device buffers, pinned host buffers, events and graphs.
#include <cuda_runtime_api.h>

#include <cstddef>
#include <string>
#include <utility>

#include "rmpbench/core/error.h"

namespace rmpbench::cuda_detail {

/// Throws ResourceError naming the failed call, file and line.
[[noreturn]] void throwCudaError(cudaError_t err, const char* call, const char* file, int line);

}  // namespace rmpbench::cuda_detail

/// Checks a CUDA runtime call; on failure throws ResourceError naming the call.
#define CUDA_CHECK(call)                                                             \
  do {                                                                               \
    const cudaError_t rmpb_err_ = (call);                                            \
    if (rmpb_err_ != cudaSuccess)                                                    \
      ::rmpbench::cuda_detail::throwCudaError(rmpb_err_, #call, __FILE__, __LINE__); \
  } while (0)

namespace rmpbench::cuda_detail {

/// Checks the last launch, naming `kernel` in the error (cudaGetLastError after every launch).
void checkLaunch(const char* kernel, const char* file, int line);
#define RMPB_CHECK_LAUNCH(kernel) ::rmpbench::cuda_detail::checkLaunch(kernel, __FILE__, __LINE__)

/// Owns a device allocation of n elements of T (cudaMalloc / cudaFree).
/// NOTE: copies are deleted because two owners would free the same device pointer; moves
/// transfer ownership.
template <class T>
class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  explicit DeviceBuffer(size_t n) { resize(n); }
  ~DeviceBuffer() { release(); }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& o) noexcept
      : ptr_(std::exchange(o.ptr_, nullptr)), n_(std::exchange(o.n_, 0)) {}
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
    if (this != &o) {
      release();
      ptr_ = std::exchange(o.ptr_, nullptr);
      n_ = std::exchange(o.n_, 0);
    }
    return *this;
  }
  /// Reallocates (contents lost) when n differs from the current size.
  void resize(size_t n) {
    if (n == n_) return;
    release();
    if (n > 0) CUDA_CHECK(cudaMalloc(reinterpret_cast<void**>(&ptr_), n * sizeof(T)));
    n_ = n;
  }
  /// Grows to at least n elements (contents lost when it grows).
  void reserve(size_t n) {
    if (n > n_) resize(n);
  }
  T* get() const { return ptr_; }
  size_t size() const { return n_; }
  size_t bytes() const { return n_ * sizeof(T); }

 private:
  void release() noexcept {
    if (ptr_) cudaFree(ptr_);
    ptr_ = nullptr;
    n_ = 0;
  }
  T* ptr_ = nullptr;
  size_t n_ = 0;
};

/// Owns page-locked host memory of n elements of T (cudaHostAlloc / cudaFreeHost), optionally
/// mapped into the device address space (zero-copy).
/// NOTE: copies are deleted because two owners would cudaFreeHost the same pointer (and pinned
/// memory must never reach plain free()).
template <class T>
class PinnedBuffer {
 public:
  PinnedBuffer() = default;
  PinnedBuffer(size_t n, bool mapped) { allocate(n, mapped); }
  ~PinnedBuffer() { release(); }
  PinnedBuffer(const PinnedBuffer&) = delete;
  PinnedBuffer& operator=(const PinnedBuffer&) = delete;
  PinnedBuffer(PinnedBuffer&& o) noexcept
      : ptr_(std::exchange(o.ptr_, nullptr)),
        dev_(std::exchange(o.dev_, nullptr)),
        n_(std::exchange(o.n_, 0)) {}
  PinnedBuffer& operator=(PinnedBuffer&& o) noexcept {
    if (this != &o) {
      release();
      ptr_ = std::exchange(o.ptr_, nullptr);
      dev_ = std::exchange(o.dev_, nullptr);
      n_ = std::exchange(o.n_, 0);
    }
    return *this;
  }
  void allocate(size_t n, bool mapped) {
    release();
    if (n == 0) return;
    CUDA_CHECK(cudaHostAlloc(reinterpret_cast<void**>(&ptr_), n * sizeof(T),
                             mapped ? cudaHostAllocMapped : cudaHostAllocDefault));
    if (mapped) CUDA_CHECK(cudaHostGetDevicePointer(reinterpret_cast<void**>(&dev_), ptr_, 0));
    n_ = n;
  }
  T* get() const { return ptr_; }
  T* devicePtr() const { return dev_; }  ///< device alias of a mapped buffer (else null)
  size_t size() const { return n_; }

 private:
  void release() noexcept {
    if (ptr_) cudaFreeHost(ptr_);
    ptr_ = nullptr;
    dev_ = nullptr;
    n_ = 0;
  }
  T* ptr_ = nullptr;
  T* dev_ = nullptr;
  size_t n_ = 0;
};

/// Owns a CUDA event (timing enabled unless asked otherwise).
/// NOTE: copies are deleted because two owners would destroy the same event handle.
class CudaEvent {
 public:
  explicit CudaEvent(bool timing = true) {
    CUDA_CHECK(cudaEventCreateWithFlags(&ev_, timing ? cudaEventDefault : cudaEventDisableTiming));
  }
  ~CudaEvent() {
    if (ev_) cudaEventDestroy(ev_);
  }
  CudaEvent(const CudaEvent&) = delete;
  CudaEvent& operator=(const CudaEvent&) = delete;
  cudaEvent_t get() const { return ev_; }
  void record(cudaStream_t s) { CUDA_CHECK(cudaEventRecord(ev_, s)); }
  void synchronize() { CUDA_CHECK(cudaEventSynchronize(ev_)); }
  /// Milliseconds from `start` to this event (both recorded and complete).
  float elapsedMsSince(const CudaEvent& start) const {
    float ms = 0.f;
    CUDA_CHECK(cudaEventElapsedTime(&ms, start.ev_, ev_));
    return ms;
  }

 private:
  cudaEvent_t ev_ = nullptr;
};

/// Owns an instantiated CUDA graph (and the graph it was made from).
/// NOTE: copies are deleted because two owners would destroy the same graph handles.
class CudaGraph {
 public:
  CudaGraph() = default;
  ~CudaGraph() { reset(); }
  CudaGraph(const CudaGraph&) = delete;
  CudaGraph& operator=(const CudaGraph&) = delete;
  /// Takes ownership of a captured graph and instantiates it.
  void adopt(cudaGraph_t g) {
    reset();
    graph_ = g;
    CUDA_CHECK(cudaGraphInstantiate(&exec_, graph_, 0));
  }
  void reset() noexcept {
    if (exec_) cudaGraphExecDestroy(exec_);
    if (graph_) cudaGraphDestroy(graph_);
    exec_ = nullptr;
    graph_ = nullptr;
  }
  bool ready() const { return exec_ != nullptr; }
  cudaGraph_t graph() const { return graph_; }
  cudaGraphExec_t exec() const { return exec_; }
  void launch(cudaStream_t s) { CUDA_CHECK(cudaGraphLaunch(exec_, s)); }

 private:
  cudaGraph_t graph_ = nullptr;
  cudaGraphExec_t exec_ = nullptr;
};

/// cudaStream_t stored behind the public GpuStream's opaque handle.
inline cudaStream_t asStream(void* handle) { return static_cast<cudaStream_t>(handle); }

}  // namespace rmpbench::cuda_detail
