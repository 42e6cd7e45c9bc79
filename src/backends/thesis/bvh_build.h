// The hand-written BVH's build (hierarchy.type=bvh): a binary binned-SAH tree over the spheres'
// boxes, collapsed into the 4-wide node layout the traversal in bvh.cpp reads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "backends/common/primitives.h"

namespace tt::bvh {

// A vector whose resize leaves new elements of a trivial type unset (default-, not
// value-initialised): the build's and the backend's big arrays are written in parallel once sized,
// where a resize first zeroed them serially (and took their page faults on one thread).
template <class T>
struct UninitAllocator : std::allocator<T> {
  UninitAllocator() = default;
  template <class U>
  UninitAllocator(const UninitAllocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = UninitAllocator<U>;
  };
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};
template <class T>
using Array = std::vector<T, UninitAllocator<T>>;

// 4-wide node: the boxes of four children as rows lo.x, lo.y, lo.z, hi.x, hi.y, hi.z (an unused
// child has lo = +inf, hi = -inf and code kEmpty).
struct alignas(64) Node4 {
  float b[6][4];
  uint32_t child[4];
};

// A child code is a Node4 index, kEmpty, or a leaf: kLeafBit | start << kCountBits | count, a
// range of the leaf-ordered sphere arrays.
constexpr uint32_t kEmpty = 0xFFFFFFFFu;
constexpr uint32_t kLeafBit = 0x80000000u;
constexpr uint32_t kCountBits = 3;  // count 1..kMaxLeaf in the low bits of a leaf code
constexpr uint32_t kMaxLeaf = 4;    // a leaf holds at most this many spheres (1, 2: no faster)
inline bool isLeaf(uint32_t c) {
  return (c & kLeafBit) != 0;
}
inline uint32_t leafCode(uint32_t start, uint32_t count) {
  return kLeafBit | (start << kCountBits) | count;
}
inline uint32_t leafStart(uint32_t c) {
  return (c & ~kLeafBit) >> kCountBits;
}
inline uint32_t leafCount(uint32_t c) {
  return c & ((1u << kCountBits) - 1);
}

struct Tree {
  Array<Node4> nodes;     // root at 0; empty when there are no spheres
  Array<uint32_t> order;  // leaf order -> sphere index
  int depth = 0;          // Node4 levels
  size_t leaves = 0;
};

// out[i] = in[order[i]] for every i of order, in parallel (the backend's leaf-ordered copies).
void gather(const Array<uint32_t>& order, const SphereData* in, SphereData* out);
void gather(const Array<uint32_t>& order, const uint8_t* in, uint8_t* out);

// How a node moves its spheres to its two sides. Every way leaves the spheres in the same order,
// so the tree is the same (tested): Reference is std::partition, as the build was first written;
// Block finds the spheres to swap in blocks, without a branch per sphere; Parallel swaps them in
// parallel; Auto (the build's choice) is Parallel for nodes of 2^17 spheres and more while fewer
// nodes that big than threads are built at once (the root alone on 2 threads), else Block.
enum class Partition { Auto, Reference, Block, Parallel };

// Builds the tree over `spheres`. Throws std::runtime_error when there are too many spheres for
// the leaf encoding.
Tree buildTree(const std::vector<SphereData>& spheres, Partition partition = Partition::Auto);

}  // namespace tt::bvh
