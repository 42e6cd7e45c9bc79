#include <algorithm>

#include "backends/thesis/build_parallel.h"
#include "backends/thesis/bvh_binary.h"

namespace tt::bvh {

int kidsOf(const BNode* bin, uint32_t b, uint32_t kids[4]) {
  if (bin[b].count > 0) {
    kids[0] = b;
    return 1;
  }
  int nk = 0;
  kids[nk++] = bin[b].left;
  kids[nk++] = bin[b].left + 1;
  while (nk < 4) {
    int best = -1;
    float bestArea = -1.0f;
    for (int i = 0; i < nk; ++i)
      if (bin[kids[i]].count == 0 && bin[kids[i]].area > bestArea) {
        best = i;
        bestArea = bin[kids[i]].area;
      }
    if (best < 0) break;
    const uint32_t open = kids[best];
    kids[best] = bin[open].left;
    kids[nk++] = bin[open].left + 1;
  }
  return nk;
}

namespace {

constexpr uint32_t kParallelCollapse = 1024;  // collapsed subtrees this big (Node4s) fork

// The 4-wide nodes, in the depth-first order (a node, then its children's subtrees in turn) of
// a sequential collapse: the binary nodes' Node4 counts (n4) place every subtree before it is
// made, so subtrees are made in parallel.
class Collapser {
 public:
  Collapser(const BNode* bin, Node4* out) : bin_(bin), out_(out) {}

  using Result = CollapseResult;

  // Makes the Node4 of binary node b at out[self] and its subtrees after it; `level` counts
  // the forks above (it bounds the TSan build's threads).
  Result collapse(uint32_t b, uint32_t self, int level) const {
    uint32_t kids[4];
    const int nk = kidsOf(bin_, b, kids);
    uint32_t codes[4];
    Result r;
    uint32_t next = self + 1;
    for (int i = 0; i < nk; ++i) {
      const BNode& k = bin_[kids[i]];
      if (k.count > 0) {
        codes[i] = leafCode(k.start, k.count);
        ++r.leaves;
      } else {
        codes[i] = next;
        next += k.n4;
      }
    }
    Node4& n = out_[self];
    for (int i = 0; i < 4; ++i) {
      for (int a = 0; a < 3; ++a) {  // an empty child: lo = +inf, hi = -inf
        n.b[a][i] = i < nk ? bin_[kids[i]].lo[a] : kInf;
        n.b[3 + a][i] = i < nk ? bin_[kids[i]].hi[a] : -kInf;
      }
      n.child[i] = i < nk ? codes[i] : kEmpty;
    }
    Result below[4];
    auto kid = [&](int i) {
      if (!isLeaf(codes[i])) below[i] = collapse(kids[i], codes[i], level + 1);
    };
    if (next - self >= kParallelCollapse && nk > 1) {
      fork(
          level,
          [&] {
            for (int i = 0; i < nk / 2; ++i) kid(i);
          },
          [&] {
            for (int i = nk / 2; i < nk; ++i) kid(i);
          });
    } else {
      for (int i = 0; i < nk; ++i) kid(i);
    }
    int deepest = 0;
    for (int i = 0; i < nk; ++i) {
      deepest = std::max(deepest, below[i].depth);
      r.leaves += below[i].leaves;
    }
    r.depth = 1 + deepest;
    return r;
  }

 private:
  const BNode* bin_;
  Node4* out_;
};

}  // namespace

CollapseResult collapse(const BNode* bin, Node4* out) {
  return Collapser(bin, out).collapse(0, 0, 0);
}

}  // namespace tt::bvh
