#include "rmpbench/cuda/gpu_ray_policy.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <sstream>

#include "cuda_util.h"
#include "kernels.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/policy/halton.h"

namespace rmpbench {

using namespace cuda_detail;

namespace {
/// The persistent grid gives the SMs back after this long without a query (and is relaunched,
/// transparently, by the next one): other work on the device never waits on it for longer.
constexpr unsigned long long kPersistentIdleNs = 20'000'000ull;  // 20 ms
}  // namespace

struct GpuRayPolicy::Impl {
  FieldView esdf;
  PolicyParams policy;
  RaycastParams raycast;
  GpuStream* stream = nullptr;
  int num_rays = 0;
  int max_batch = 0;
  int table_rays = 0;
  GpuLaunchMode mode = GpuLaunchMode::Plain;
  GpuMath math = GpuMath::Exact;
  DeviceBuffer<unsigned short> half_field;  // FastHalf: the ESDF as half bits
  DeviceBuffer<Vec3f> dirs;
  DeviceBuffer<double> partials;
  DeviceBuffer<unsigned> counter;
  PinnedBuffer<double> result;  // mapped: the kernel writes the sum straight into it
  // Batch buffers.
  DeviceBuffer<float> batch_states;
  PinnedBuffer<float> batch_states_host;
  DeviceBuffer<double> batch_partials, batch_out;
  PinnedBuffer<double> batch_out_host;
  int batch_bps = 1;
  DeviceBuffer<float> hits;
  CudaGraph graph;
  cudaGraphNode_t graph_node = nullptr;
  int multiprocessors = 132;
  // Persistent single query (created on first use): its own stream, doorbell and reply in mapped
  // pinned memory, relay and counter on the device. `served`: the last answered doorbell value.
  std::unique_ptr<GpuStream> pstream;
  PinnedBuffer<PersistentDoorbell> door;
  PinnedBuffer<PersistentReply> reply;
  DeviceBuffer<PersistentRelay> relay;
  DeviceBuffer<unsigned> pcounter;
  DeviceBuffer<double> ppartials;
  unsigned served = 0;
  bool persistent_running = false;

  cudaStream_t s() const { return asStream(stream->handle()); }
  GpuMathKind mathKind() const {
    return math == GpuMath::Exact  ? GpuMathKind::Exact
           : math == GpuMath::Fast ? GpuMathKind::Fast
                                   : GpuMathKind::FastHalf;
  }
  float scale() const {
    return policy.normalize_by_rays ? 1.f / static_cast<float>(num_rays) : 1.f;
  }

  void ensureTable(int n) {
    if (n <= table_rays) return;
    std::vector<Vec3f> host(n);
    for (int i = 0; i < n; ++i) host[i] = haltonDirection(static_cast<unsigned>(i));
    dirs.resize(n);
    CUDA_CHECK(cudaMemcpy(dirs.get(), host.data(), n * sizeof(Vec3f), cudaMemcpyHostToDevice));
    table_rays = n;
  }

  void setRays(int n) {
    if (n < 1) throw InputError("num_rays must be >= 1 (got " + std::to_string(n) + ")");
    stopPersistent();
    ensureTable(n);
    num_rays = n;
    partials.reserve(static_cast<size_t>((n + kRayBlock - 1) / kRayBlock) * kSumWidth);
    // Blocks per state so that a batch of max_batch states fills the device ~16 blocks/SM deep.
    const int want = std::max(1, (multiprocessors * 16 + max_batch - 1) / max_batch);
    batch_bps = std::max(1, std::min(want, (n + kRayBlock - 1) / kRayBlock));
    batch_partials.reserve(static_cast<size_t>(max_batch) * batch_bps * kSumWidth);
    graph.reset();
    graph_node = nullptr;
  }

  void launchSingle(Vec3f x, Vec3f v) {
    launchRayPolicySingle(esdf, policy, raycast, dirs.get(), num_rays, scale(), x, v,
                          partials.get(), counter.get(), result.devicePtr(), s());
  }

  void buildGraph() {
    cudaStream_t cap = nullptr;
    CUDA_CHECK(cudaStreamCreateWithFlags(&cap, cudaStreamNonBlocking));
    cudaGraph_t g = nullptr;
    CUDA_CHECK(cudaStreamBeginCapture(cap, cudaStreamCaptureModeThreadLocal));
    launchRayPolicySingle(esdf, policy, raycast, dirs.get(), num_rays, scale(), Vec3f{}, Vec3f{},
                          partials.get(), counter.get(), result.devicePtr(), cap);
    CUDA_CHECK(cudaStreamEndCapture(cap, &g));
    CUDA_CHECK(cudaStreamDestroy(cap));
    graph.adopt(g);
    size_t n = 1;
    CUDA_CHECK(cudaGraphGetNodes(g, &graph_node, &n));
    RMPB_CHECK(n == 1);
  }

  cudaStream_t ps() const { return asStream(pstream->handle()); }

  /// Starts the resident grid; the doorbell's current value counts as served.
  void startPersistent() {
    if (!pstream) {
      pstream = std::make_unique<GpuStream>();
      door.allocate(1, true);
      reply.allocate(1, true);
      *door.get() = PersistentDoorbell{};
      *reply.get() = PersistentReply{};
      relay.resize(1);
      pcounter.resize(1);
    }
    relaunchPersistent(served);
  }

  void relaunchPersistent(unsigned start_seq) {
    ppartials.reserve(static_cast<size_t>((num_rays + kRayBlock - 1) / kRayBlock) * kSumWidth);
    PersistentRelay r{};
    r.cmd = start_seq;
    CUDA_CHECK(cudaMemcpyAsync(relay.get(), &r, sizeof r, cudaMemcpyHostToDevice, ps()));
    CUDA_CHECK(cudaMemsetAsync(pcounter.get(), 0, sizeof(unsigned), ps()));
    launchRayPolicyPersistent(esdf, policy, raycast, dirs.get(), num_rays, scale(),
                              persistentGridBlocks(num_rays), door.devicePtr(), relay.get(),
                              reply.devicePtr(), ppartials.get(), pcounter.get(), start_seq,
                              kPersistentIdleNs, ps());
    persistent_running = true;
  }

  /// Asks the grid to leave and waits for it (no-op when it is not running).
  void stopPersistent() {
    if (!persistent_running) return;
    reinterpret_cast<volatile unsigned*>(&door.get()->stop)[0] = 1u;
    std::atomic_thread_fence(std::memory_order_seq_cst);
    persistent_running = false;
    CUDA_CHECK(cudaStreamSynchronize(ps()));
    reinterpret_cast<volatile unsigned*>(&door.get()->stop)[0] = 0u;
  }

  /// One query through the resident grid: write the state, ring, spin on the reply. If the grid
  /// left (idle timeout) before it saw the bell, it is relaunched and serves the same bell.
  const double* evaluatePersistent(Vec3f x, Vec3f v) {
    if (!persistent_running) startPersistent();
    PersistentDoorbell* d = door.get();
    volatile float* st = d->state;
    const float s6[6] = {x.x, x.y, x.z, v.x, v.y, v.z};
    for (int k = 0; k < 6; ++k) st[k] = s6[k];
    unsigned seq = served + 1;
    if (seq == kPersistentExit) seq = 1;
    std::atomic_thread_fence(std::memory_order_seq_cst);
    reinterpret_cast<volatile unsigned*>(&d->seq)[0] = seq;
    const volatile unsigned* answered = &reply.get()->seq;
    // Spin on the reply word only: a driver call in the loop (cudaStreamQuery) costs microseconds
    // and competes with the grid's own traffic. Only a query unanswered for 200 µs asks whether
    // the grid left (idle exit) and relaunches it; a query unanswered for 10 s is an error.
    const auto t0 = std::chrono::steady_clock::now();
    for (uint64_t i = 1; *answered != seq; ++i) {
      if ((i & 255u) != 0) continue;
      const auto waited = std::chrono::steady_clock::now() - t0;
      if (waited < std::chrono::microseconds(200)) continue;
      const cudaError_t q = cudaStreamQuery(ps());
      if (q == cudaSuccess) {  // the grid is gone: it left idle before this bell
        if (*answered == seq) break;
        relaunchPersistent(served);
      } else if (q != cudaErrorNotReady) {
        persistent_running = false;
        CUDA_CHECK(q);
      }
      if (waited > std::chrono::seconds(10))
        throw ResourceError("persistent ray-policy kernel did not answer within 10 s");
    }
    std::atomic_thread_fence(std::memory_order_seq_cst);
    served = seq;
    return reply.get()->sum;
  }

  void launchGraph(Vec3f x, Vec3f v) {
    if (!graph.ready()) buildGraph();
    // Same kernel, same parameters but the state: update the instantiated node in place.
    FieldView e = esdf;
    PolicyParams p = policy;
    RaycastParams rp = raycast;
    const Vec3f* d = dirs.get();
    int n = num_rays;
    float sc = scale();
    double* part = partials.get();
    unsigned* cnt = counter.get();
    double* out = result.devicePtr();
    void* args[] = {&e, &p, &rp, &d, &n, &sc, &x, &v, &part, &cnt, &out};
    cudaKernelNodeParams kp{};
    kp.func = const_cast<void*>(rayPolicySingleKernel());
    kp.gridDim = dim3((num_rays + kRayBlock - 1) / kRayBlock);
    kp.blockDim = dim3(kRayBlock);
    kp.sharedMemBytes = 0;
    kp.kernelParams = args;
    CUDA_CHECK(cudaGraphExecKernelNodeSetParams(graph.exec(), graph_node, &kp));
    graph.launch(s());
  }
};

GpuRayPolicy::GpuRayPolicy(const FieldView& esdf, int num_rays, const PolicyParams& policy,
                           const RaycastParams& raycast, GpuStream& stream, int max_batch_states)
    : impl_(std::make_unique<Impl>()) {
  if (!esdf.data) throw InputError("GpuRayPolicy: the ESDF view has no data");
  if (max_batch_states < 1) throw InputError("max_batch_states must be >= 1");
  Impl& m = *impl_;
  m.esdf = esdf;
  m.policy = policy;
  m.raycast = raycast;
  m.stream = &stream;
  m.max_batch = max_batch_states;
  int dev = 0;
  CUDA_CHECK(cudaGetDevice(&dev));
  CUDA_CHECK(cudaDeviceGetAttribute(&m.multiprocessors, cudaDevAttrMultiProcessorCount, dev));
  m.counter.resize(1);
  CUDA_CHECK(cudaMemset(m.counter.get(), 0, sizeof(unsigned)));
  m.result.allocate(kSumWidth, true);
  m.batch_states.resize(6 * static_cast<size_t>(max_batch_states));
  m.batch_states_host.allocate(6 * static_cast<size_t>(max_batch_states), false);
  m.batch_out.resize(kSumWidth * static_cast<size_t>(max_batch_states));
  m.batch_out_host.allocate(kSumWidth * static_cast<size_t>(max_batch_states), false);
  m.setRays(num_rays);
}

GpuRayPolicy::~GpuRayPolicy() {
  // Never throws: a failure to stop the grid leaves it to the context's teardown.
  try {
    impl_->stopPersistent();
  } catch (const std::exception&) {
  }
}

int GpuRayPolicy::numRays() const { return impl_->num_rays; }
void GpuRayPolicy::setNumRays(int num_rays) { impl_->setRays(num_rays); }
void GpuRayPolicy::setMath(GpuMath math) {
  Impl& m = *impl_;
  if (math == GpuMath::FastHalf && m.half_field.size() == 0) {
    const long long count = static_cast<long long>(m.esdf.nx) * m.esdf.ny * m.esdf.nz;
    m.half_field.resize(static_cast<size_t>(count));
    launchFieldToHalf(m.esdf.data, m.half_field.get(), count, m.s());
  }
  m.math = math;
}
GpuMath GpuRayPolicy::math() const { return impl_->math; }

void GpuRayPolicy::setLaunchMode(GpuLaunchMode mode) {
  if (mode != GpuLaunchMode::Persistent) impl_->stopPersistent();
  impl_->mode = mode;
}
const PolicyParams& GpuRayPolicy::policy() const { return impl_->policy; }
const RaycastParams& GpuRayPolicy::raycast() const { return impl_->raycast; }

namespace {
RayPolicyEval toEval(const double* r) {
  RayPolicyEval e;
  for (int k = 0; k < 6; ++k) e.obstacles.A[k] = r[k];
  for (int k = 0; k < 3; ++k) e.obstacles.Af[k] = r[6 + k];
  e.rays_hit = static_cast<int>(r[9] + 0.5);
  return e;
}
}  // namespace

RayPolicyEval GpuRayPolicy::evaluate(Vec3f x_m, Vec3f v_mps) {
  Impl& m = *impl_;
  if (m.mode == GpuLaunchMode::Persistent) return toEval(m.evaluatePersistent(x_m, v_mps));
  if (m.mode == GpuLaunchMode::Graph) {
    m.launchGraph(x_m, v_mps);
  } else {
    m.launchSingle(x_m, v_mps);
  }
  CUDA_CHECK(cudaStreamSynchronize(m.s()));
  return toEval(m.result.get());
}

void GpuRayPolicy::uploadBatchStates(const std::vector<Vec3f>& x_m,
                                     const std::vector<Vec3f>& v_mps) {
  Impl& m = *impl_;
  m.stopPersistent();
  if (x_m.size() != v_mps.size()) throw InputError("evaluateBatch: x and v differ in length");
  if (x_m.size() > static_cast<size_t>(m.max_batch)) {
    std::ostringstream ss;
    ss << "evaluateBatch: " << counted(x_m.size(), "state") << " > max_batch_states "
       << m.max_batch;
    throw InputError(ss.str());
  }
  float* h = m.batch_states_host.get();
  for (size_t b = 0; b < x_m.size(); ++b) {
    const float s6[6] = {x_m[b].x, x_m[b].y, x_m[b].z, v_mps[b].x, v_mps[b].y, v_mps[b].z};
    for (int k = 0; k < 6; ++k) h[6 * b + k] = s6[k];
  }
  CUDA_CHECK(cudaMemcpyAsync(m.batch_states.get(), h, 6 * sizeof(float) * x_m.size(),
                             cudaMemcpyHostToDevice, m.s()));
}

void GpuRayPolicy::enqueueBatch(int num_states) {
  Impl& m = *impl_;
  m.stopPersistent();
  if (num_states < 1 || num_states > m.max_batch) throw InputError("enqueueBatch: bad state count");
  launchRayPolicyBatch(m.esdf, m.policy, m.raycast, m.dirs.get(), m.num_rays, m.scale(),
                       m.batch_states.get(), num_states, m.batch_bps, m.batch_partials.get(),
                       m.batch_out.get(), m.s(), m.mathKind(), m.half_field.get());
}

void GpuRayPolicy::evaluateBatch(const std::vector<Vec3f>& x_m, const std::vector<Vec3f>& v_mps,
                                 std::vector<RayPolicyEval>& out) {
  Impl& m = *impl_;
  out.clear();
  if (x_m.empty()) return;
  uploadBatchStates(x_m, v_mps);
  enqueueBatch(static_cast<int>(x_m.size()));
  CUDA_CHECK(cudaMemcpyAsync(m.batch_out_host.get(), m.batch_out.get(),
                             kSumWidth * sizeof(double) * x_m.size(), cudaMemcpyDeviceToHost,
                             m.s()));
  CUDA_CHECK(cudaStreamSynchronize(m.s()));
  out.reserve(x_m.size());
  for (size_t b = 0; b < x_m.size(); ++b)
    out.push_back(toEval(m.batch_out_host.get() + kSumWidth * b));
}

void GpuRayPolicy::hitDistances(Vec3f x_m, std::vector<float>& out) {
  Impl& m = *impl_;
  m.stopPersistent();
  m.hits.reserve(m.num_rays);
  launchHitDistancesMath(m.esdf, m.raycast, m.dirs.get(), m.num_rays, x_m, m.hits.get(), m.s(),
                         m.mathKind(), m.half_field.get());
  out.resize(m.num_rays);
  CUDA_CHECK(cudaMemcpyAsync(out.data(), m.hits.get(), sizeof(float) * m.num_rays,
                             cudaMemcpyDeviceToHost, m.s()));
  CUDA_CHECK(cudaStreamSynchronize(m.s()));
}

}  // namespace rmpbench
