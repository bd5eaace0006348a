#pragma once
/// Internal: host-callable launchers of the rmpb_cuda kernels (each checks its launch).
#include <cuda_runtime_api.h>

#include <cstdint>

#include "rmpbench/map/field_view.h"
#include "rmpbench/policy/raycast.h"
#include "rmpbench/policy/rmp_math.h"
#include "rmpbench/worlds/flat_world.h"

namespace rmpbench::cuda_detail {

// The flattened world and its queries are shared with the host World (worlds/flat_world.h).
using namespace ::rmpbench::flat;  // NOLINT(google-build-using-namespace)

/// Grid geometry as plain numbers (GridSpec without Eigen).
struct GridDesc {
  double origin_m[3] = {0, 0, 0};
  double voxel_size_m = 0.2;
  int nx = 0, ny = 0, nz = 0;
  RMPB_HD long long count() const { return static_cast<long long>(nx) * ny * nz; }
};

/// occ[v] = World::isOccupied(centre of voxel v), bit for bit (point robot).
void launchOccupancy(const FlatWorldView& world, const GridDesc& grid, uint8_t* occ,
                     cudaStream_t stream);

/// Exact signed EDT of `occ` (as signedEdt): esdf in metres; tsdf (if not null) clamped to
/// ±tsdf_trunc_m. `sq_a`, `sq_b`: scratch of grid.count() int32 each. `sq_out` (optional)
/// receives the signed squared voxel distances (as signedEdtSquaredVox).
void launchSignedEdt(const uint8_t* occ, const GridDesc& grid, int32_t* sq_a, int32_t* sq_b,
                     float* esdf, float* tsdf, float tsdf_trunc_m, int32_t* sq_out,
                     cudaStream_t stream);

/// Values reduced per evaluation: ΣA (6), ΣAf (3), rays hit (as a double).
constexpr int kSumWidth = 10;

/// Single query: N rays from one state, one launch; the last block writes kSumWidth doubles to
/// `out` (device or mapped host memory). `partials`: ceil(N/kRayBlock)·kSumWidth doubles;
/// `counter`: one zeroed unsigned (left zeroed).
constexpr int kRayBlock = 256;
void launchRayPolicySingle(const FieldView& esdf, const PolicyParams& p, const RaycastParams& rp,
                           const Vec3f* dirs, int num_rays, float scale, Vec3f x, Vec3f v,
                           double* partials, unsigned* counter, double* out, cudaStream_t stream);
/// Kernel function pointer of the single-query kernel (for graph node updates).
const void* rayPolicySingleKernel();

/// Persistent single query: the host writes `state` then `seq` (host→device, mapped pinned
/// memory); block 0 relays it to the grid through `PersistentRelay` (device memory); the last
/// block writes `sum` then `seq` of the reply (mapped pinned memory). Separate cache lines.
struct alignas(64) PersistentDoorbell {
  unsigned seq = 0;
  unsigned stop = 0;
  float state[6] = {0, 0, 0, 0, 0, 0};  // x (m), ẋ (m/s)
};
struct alignas(64) PersistentReply {
  double sum[kSumWidth] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  unsigned seq = 0;
};
struct alignas(64) PersistentRelay {
  unsigned cmd = 0;
  float state[6] = {0, 0, 0, 0, 0, 0};
};
constexpr unsigned kPersistentExit = 0xffffffffu;  ///< relay command: leave the loop
/// Blocks of the persistent grid for N rays: every block resident at once (occupancy-limited).
int persistentGridBlocks(int num_rays);
/// Launches the persistent grid (returns at once; it runs until idle for idle_ns or `stop`).
/// `start_seq`: the last served doorbell value (a different door->seq is served at once);
/// `relay->cmd` must equal start_seq and `counter` be zero at launch.
void launchRayPolicyPersistent(const FieldView& esdf, const PolicyParams& p,
                               const RaycastParams& rp, const Vec3f* dirs, int num_rays,
                               float scale, int blocks, PersistentDoorbell* door,
                               PersistentRelay* relay, PersistentReply* reply, double* partials,
                               unsigned* counter, unsigned start_seq, unsigned long long idle_ns,
                               cudaStream_t stream);

/// Arithmetic of the batched kernels (ray_math.cuh; docs/method.md "GPU arithmetic modes").
enum class GpuMathKind : int {
  Exact = 0,     ///< the CPU's float operations: bitwise the CPU's hit distances
  Fast = 1,      ///< FMA, hardware exp/log, approximate division, float per-thread sums
  FastHalf = 2,  ///< Fast on an IEEE-half copy of the field (rounded toward −∞)
};

/// True if the batched refill kernel serves these settings (nearest lookup, < 2³¹ voxels); else
/// the per-ray kernel runs, in exact arithmetic whatever the mode.
bool batchRefillApplies(const FieldView& esdf, const RaycastParams& rp);

/// Batched: states (B × 6 floats: x, v) × N rays. out: B × kSumWidth doubles. `partials`:
/// B·blocks_per_state·kSumWidth doubles (unused when blocks_per_state == 1). `half_field`: the
/// field as half bits (launchFieldToHalf), needed for FastHalf only.
void launchRayPolicyBatch(const FieldView& esdf, const PolicyParams& p, const RaycastParams& rp,
                          const Vec3f* dirs, int num_rays, float scale, const float* states,
                          int num_states, int blocks_per_state, double* partials, double* out,
                          cudaStream_t stream, GpuMathKind math = GpuMathKind::Exact,
                          const unsigned short* half_field = nullptr);

/// half_field[i] = field[i] as IEEE half bits, rounded toward −∞ (count values).
void launchFieldToHalf(const float* field, unsigned short* half_field, long long count,
                       cudaStream_t stream);

/// Per-ray hit distances in the given arithmetic, by the refill kernel's trace functions
/// (launchHitDistances where the refill kernel does not apply), for tests.
void launchHitDistancesMath(const FieldView& esdf, const RaycastParams& rp, const Vec3f* dirs,
                            int num_rays, Vec3f x, float* out, cudaStream_t stream,
                            GpuMathKind math, const unsigned short* half_field);

/// Per-ray hit distances (negative = none) at one state, for tests.
void launchHitDistances(const FieldView& esdf, const RaycastParams& rp, const Vec3f* dirs,
                        int num_rays, Vec3f x, float* out, cudaStream_t stream);

}  // namespace rmpbench::cuda_detail
