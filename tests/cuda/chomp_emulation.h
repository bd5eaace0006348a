#pragma once
/// Host emulation of the CUDA built-ins that lib/cuda/src/chomp_kernels.cu uses, for compiling
/// that kernel as host C++ (RMPB_CHOMP_HOST_EMULATION): one std::thread per CUDA thread of a
/// block, blocks one after another, __syncthreads a barrier, __shared__ variables function
/// statics (one block at a time shares them), %globaltimer the steady clock. Include after
/// <cuda_runtime_api.h> (whose host definitions of these names are replaced here).
#include <cuda_runtime_api.h>

#include <chrono>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

namespace rmpbench::cuda_detail::emulation {

struct Index {
  unsigned x = 0;
};
inline thread_local Index thread_index;
inline Index block_index, block_dim;

/// A reusable barrier for a fixed number of threads (C++17 has no std::barrier).
class Barrier {
 public:
  explicit Barrier(int count) : count_(count) {}
  void wait() {
    std::unique_lock<std::mutex> lock(mu_);
    const unsigned long long gen = generation_;
    if (++arrived_ == count_) {
      arrived_ = 0;
      ++generation_;
      cv_.notify_all();
      return;
    }
    cv_.wait(lock, [&] { return generation_ != gen; });
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  int count_ = 0, arrived_ = 0;
  unsigned long long generation_ = 0;
};

inline Barrier* barrier = nullptr;
inline std::vector<double>* dynamic_shared = nullptr;

inline double* dynamicShared() { return dynamic_shared->data(); }
inline void syncThreads() { barrier->wait(); }
inline unsigned long long timerNs() {
  return static_cast<unsigned long long>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                             std::chrono::steady_clock::now().time_since_epoch())
                                             .count());
}

/// Runs kernel(args...) for `blocks` blocks of `threads` threads; with shared_doubles > 0 every
/// block gets that much fresh "dynamic shared memory" (NaN-filled, so a read before a write
/// shows).
template <class Kernel, class... Args>
void launch(int blocks, int threads, size_t shared_doubles, Kernel kernel, Args... args) {
  std::vector<double> shared;
  dynamic_shared = &shared;
  block_dim.x = static_cast<unsigned>(threads);
  for (int b = 0; b < blocks; ++b) {
    shared.assign(shared_doubles, std::numeric_limits<double>::quiet_NaN());
    block_index.x = static_cast<unsigned>(b);
    Barrier bar(threads);
    barrier = &bar;
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([=] {
        thread_index.x = static_cast<unsigned>(t);
        kernel(args...);
      });
    for (auto& th : pool) th.join();
    barrier = nullptr;
  }
  dynamic_shared = nullptr;
}

}  // namespace rmpbench::cuda_detail::emulation

#undef __global__
#undef __device__
#undef __forceinline__
#undef __launch_bounds__
#undef __shared__
#define __global__
#define __device__
#define __forceinline__ inline
#define __launch_bounds__(...)
#define __shared__ static
#define threadIdx (::rmpbench::cuda_detail::emulation::thread_index)
#define blockIdx (::rmpbench::cuda_detail::emulation::block_index)
#define blockDim (::rmpbench::cuda_detail::emulation::block_dim)
#define __syncthreads() ::rmpbench::cuda_detail::emulation::syncThreads()
