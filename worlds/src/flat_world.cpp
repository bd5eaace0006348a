#include "rmpbench/worlds/flat_world.h"

#include <algorithm>

#include "rmpbench/core/error.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench::flat {
namespace {

FlatNode opNode(FlatOp op) {
  FlatNode f;
  f.op = op;
  return f;
}

/// Emits the postfix program of n; `open` = strict (interior) semantics. Tracks stack depth.
void emit(const CsgNode& n, bool open, int depth, std::vector<FlatNode>& out, int& max_stack) {
  max_stack = std::max(max_stack, depth + 1);
  if (n.isPrimitive()) {
    out.push_back(flatLeaf(n, open));
    return;
  }
  if (n.children.empty()) {
    out.push_back(opNode(FlatOp::False));
    return;
  }
  switch (n.op) {
    case CsgOp::Union:
    case CsgOp::Intersection: {
      const FlatOp op = n.op == CsgOp::Union ? FlatOp::Or : FlatOp::And;
      emit(n.children[0], open, depth, out, max_stack);
      for (size_t i = 1; i < n.children.size(); ++i) {
        emit(n.children[i], open, depth + 1, out, max_stack);
        out.push_back(opNode(op));
      }
      return;
    }
    case CsgOp::Difference: {
      // contains(): first child closed, the rest open; the strict test: the reverse.
      emit(n.children[0], open, depth, out, max_stack);
      if (n.children.size() == 1) return;
      emit(n.children[1], !open, depth + 1, out, max_stack);
      for (size_t i = 2; i < n.children.size(); ++i) {
        emit(n.children[i], !open, depth + 2, out, max_stack);
        out.push_back(opNode(FlatOp::Or));
      }
      out.push_back(opNode(FlatOp::AndNot));
      return;
    }
    default:
      return;
  }
}

void collectPrims(const CsgNode& n, std::vector<FlatNode>& prims) {
  if (n.isPrimitive()) {
    prims.push_back(flatLeaf(n, false));
    return;
  }
  for (const CsgNode& c : n.children) collectPrims(c, prims);
}

}  // namespace

FlatNode flatLeaf(const CsgNode& n, bool open) {
  RMPB_CHECK(n.isPrimitive());
  FlatNode f;
  f.open = open ? 1 : 0;
  for (int a = 0; a < 3; ++a) f.c[a] = n.center_m[a];
  if (n.op == CsgOp::Sphere) {
    f.op = FlatOp::Sphere;
    f.h[0] = n.radius_m;
  } else {
    f.op = FlatOp::Box;
    for (int a = 0; a < 3; ++a) f.h[a] = 0.5 * n.size_m[a];  // as CsgNode::contains computes it
  }
  return f;
}

FlatProgram flattenNode(const CsgNode& node) {
  FlatProgram p;
  emit(node, false, 0, p.nodes, p.max_stack);
  return p;
}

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

FlatWorldView wallsView(const World& world) {
  // Interior = [min + t, max − t], open; walls of thickness 0 still bound it.
  FlatWorldView v;
  for (int a = 0; a < 3; ++a) {
    v.in_lo[a] = world.bounds.min[a] + world.wall_thickness_m;
    v.in_hi[a] = world.bounds.max[a] - world.wall_thickness_m;
    if (!(v.in_lo[a] < v.in_hi[a])) v.degenerate = 1;
  }
  return v;
}

FlatWorld flattenWorld(const World& world) {
  FlatWorld f;
  const FlatWorldView walls = wallsView(world);
  for (int a = 0; a < 3; ++a) {
    f.in_lo[a] = walls.in_lo[a];
    f.in_hi[a] = walls.in_hi[a];
  }
  f.degenerate = walls.degenerate != 0;
  f.union_only = world.geometry.isUnionOfPrimitives();
  emit(world.geometry, false, 0, f.nodes, f.max_stack);
  if (f.max_stack > kMaxFlatStack)
    throw InputError("world: CSG tree too deep for the GPU backend (bit stack > 64)");
  if (f.union_only) collectPrims(world.geometry, f.prims);
  return f;
}

}  // namespace rmpbench::flat
