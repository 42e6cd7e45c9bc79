// The binary tree the BVH build makes before it collapses it into 4-wide nodes (src/backends/
// thesis internals: bvh_build.cpp builds it, bvh_collapse.cpp collapses it).
#pragma once

#include <cstddef>
#include <cstdint>

#include "backends/thesis/bvh_build.h"
#include "core/bounds.h"

namespace tt::bvh {

// A binary node. Plain floats, not an Aabb (whose members start empty): `new BNode[2n]` then
// writes nothing, where the Aabbs' initialisation was a serial pass over 2n nodes (88 MB at 1M
// spheres) before the build. Every field is set by the builder.
struct BNode {
  float lo[3], hi[3];
  uint32_t start, count;  // leaf when count > 0: range of the index array
  uint32_t left;          // inner: the children are left and left + 1 (node indices)
  uint32_t n4;            // inner: the Node4s its collapse makes (see Collapser), 0 for a leaf
  float area;             // inner: the box's halfArea() (the collapse compares the children's)
  void setBox(const Aabb& b) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = b.lo[a];
      hi[a] = b.hi[a];
    }
  }
};

// The children a binary node's Node4 gets: its two, then the inner child with the largest surface
// opened (replaced by its first child, its second appended) until there are four or only leaves.
// A root that is a leaf is its own one child. Returns the number of children.
int kidsOf(const BNode* bin, uint32_t b, uint32_t kids[4]);

struct CollapseResult {
  int depth = 0;      // Node4 levels
  size_t leaves = 0;  // leaf codes
};

// Writes the Node4s of the binary tree `bin` (root at 0) to `out`, which has room for the root's
// n4 (1 when the root is a leaf), in depth-first order.
CollapseResult collapse(const BNode* bin, Node4* out);

}  // namespace tt::bvh
