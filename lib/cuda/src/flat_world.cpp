#include "flat_world.h"

#include <algorithm>

#include "rmpbench/core/error.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench::cuda_detail {
namespace {

FlatNode leaf(const CsgNode& n, bool open) {
  FlatNode f;
  f.open = open ? 1 : 0;
  for (int a = 0; a < 3; ++a) f.c[a] = n.center_m[a];
  if (n.op == CsgOp::Sphere) {
    f.op = kSphere;
    f.h[0] = n.radius_m;
  } else {
    f.op = kBox;
    for (int a = 0; a < 3; ++a) f.h[a] = 0.5 * n.size_m[a];  // as CsgNode::contains computes it
  }
  return f;
}

FlatNode opNode(FlatOp op) {
  FlatNode f;
  f.op = op;
  return f;
}

/// Emits the postfix program of n; `open` = interiorContains semantics. Tracks stack depth.
void emit(const CsgNode& n, bool open, int depth, FlatWorld& out) {
  out.max_stack = std::max(out.max_stack, depth + 1);
  if (n.isPrimitive()) {
    out.nodes.push_back(leaf(n, open));
    return;
  }
  if (n.children.empty()) {
    out.nodes.push_back(opNode(kFalse));
    return;
  }
  switch (n.op) {
    case CsgOp::Union:
    case CsgOp::Intersection: {
      const FlatOp op = n.op == CsgOp::Union ? kOr : kAnd;
      emit(n.children[0], open, depth, out);
      for (size_t i = 1; i < n.children.size(); ++i) {
        emit(n.children[i], open, depth + 1, out);
        out.nodes.push_back(opNode(op));
      }
      return;
    }
    case CsgOp::Difference: {
      // contains(): first child closed, the rest open; interiorContains(): the reverse.
      emit(n.children[0], open, depth, out);
      if (n.children.size() == 1) return;
      emit(n.children[1], !open, depth + 1, out);
      for (size_t i = 2; i < n.children.size(); ++i) {
        emit(n.children[i], !open, depth + 2, out);
        out.nodes.push_back(opNode(kOr));
      }
      out.nodes.push_back(opNode(kAndNot));
      return;
    }
    default:
      return;
  }
}

void collectPrims(const CsgNode& n, std::vector<FlatNode>& prims) {
  if (n.isPrimitive()) {
    prims.push_back(leaf(n, false));
    return;
  }
  for (const CsgNode& c : n.children) collectPrims(c, prims);
}

}  // namespace

FlatWorldView FlatWorld::view(const FlatNode* nodes_ptr, const FlatNode* prims_ptr) const {
  FlatWorldView v;
  v.nodes = nodes_ptr;
  v.num_nodes = static_cast<int>(nodes.size());
  v.prims = prims_ptr;
  v.num_prims = static_cast<int>(prims.size());
  for (int a = 0; a < 3; ++a) {
    v.in_lo[a] = in_lo[a];
    v.in_hi[a] = in_hi[a];
  }
  v.degenerate = degenerate ? 1 : 0;
  v.union_only = union_only ? 1 : 0;
  return v;
}

FlatWorld flattenWorld(const World& world) {
  FlatWorld f;
  // As WorldAccel: interior = [min + t, max − t], open; walls of thickness 0 still bound it.
  for (int a = 0; a < 3; ++a) {
    f.in_lo[a] = world.bounds.min[a] + world.wall_thickness_m;
    f.in_hi[a] = world.bounds.max[a] - world.wall_thickness_m;
    if (!(f.in_lo[a] < f.in_hi[a])) f.degenerate = true;
  }
  f.union_only = world.geometry.isUnionOfPrimitives();
  emit(world.geometry, false, 0, f);
  if (f.max_stack > 64)
    throw InputError("world: CSG tree too deep for the GPU backend (bit stack > 64)");
  if (f.union_only) collectPrims(world.geometry, f.prims);
  return f;
}

}  // namespace rmpbench::cuda_detail
