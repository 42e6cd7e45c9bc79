#include "backends/thesis/bvh_build.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "backends/common/simd.h"
#include "backends/thesis/build_parallel.h"
#include "backends/thesis/bvh_binary.h"
#include "core/bounds.h"

namespace tt::bvh {

namespace {

constexpr int kBins = 16;
// Bins for a node of `count` spheres: 4, one more per 20 spheres, at most kBins (Embree's rule,
// 4 + 0.05 count). A small node's sweeps cost 6 nb half-areas whatever its size: with a bin per
// sphere up to 16 they were a third of the build, for no faster trees.
inline int binsFor(uint32_t count) {
  return int(std::min<uint32_t>(kBins, 4 + count / 20));
}
constexpr float kTraversalCost = 1.0f;  // relative to one sphere test (0.5, 2: no faster)
constexpr uint32_t kParallelBelow = 4096;
constexpr uint32_t kParallelBinning = 1u << 17;    // nodes this big bin their spheres in parallel
constexpr uint32_t kParallelPartition = 1u << 17;  // nodes this big partition in parallel

// A box as two 4-lane vectors (x, y, z, unused): the build's min/max run on SSE.
struct Box4 {
  simd::f4 lo, hi;  // left unset by default (bins are set up only as far as used): see empty()
  static Box4 empty() { return {simd::splat(kInf), simd::splat(-kInf)}; }
  void grow(const Box4& b) {
    lo = simd::min(lo, b.lo);
    hi = simd::max(hi, b.hi);
  }
  void grow(simd::f4 p) {
    lo = simd::min(lo, p);
    hi = simd::max(hi, p);
  }
  // Aabb::halfArea of a box that holds a sphere (hi >= lo), in its order of operations, without
  // making an Aabb (the SAH sweeps call it per bin: a third of the build). Lane w must not hold a
  // denormal (see PrimRef).
  float halfArea() const {
    alignas(16) float e[4];
    simd::store(e, hi - lo);
    return e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
  }
  Aabb box() const {
    alignas(16) float l[4], h[4];
    simd::store(l, lo);
    simd::store(h, hi);
    return {vec3(l[0], l[1], l[2]), vec3(h[0], h[1], h[2])};
  }
};

// The centroid boxes of a split's two sides, grown without a branch on the side (a partition's
// side is a coin toss at the top levels). min(lo, lo) is lo: the side not taken is unchanged.
struct SideBoxes {
  Box4 left = Box4::empty(), right = Box4::empty();
  void grow(bool l, simd::f4 c) {
    left.lo = simd::min(left.lo, simd::select(l, c, left.lo));
    left.hi = simd::max(left.hi, simd::select(l, c, left.hi));
    right.lo = simd::min(right.lo, simd::select(l, right.lo, c));
    right.hi = simd::max(right.hi, simd::select(l, right.hi, c));
  }
  void merge(const SideBoxes& o) {
    left.grow(o.left);
    right.grow(o.right);
  }
};

// Per axis and bin: the spheres' boxes and their count. Child boxes are unions of bins, and the
// children's centroid boxes are grown by the partition that visits every sphere anyway.
// Only the first nb bins are set up: a small node uses fewer bins (the per-node cost of 16
// bins x 3 axes dominated the build below ~16 spheres).
struct Bins {
  int nb;
  Box4 box[3][kBins];
  uint32_t count[3][kBins];
  explicit Bins(int bins) : nb(bins) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < nb; ++b) {
        box[a][b] = Box4::empty();
        count[a][b] = 0;
      }
  }
  void merge(const Bins& o) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < nb; ++b) {
        box[a][b].grow(o.box[a][b]);
        count[a][b] += o.count[a][b];
      }
  }
};

// One sphere as the build moves it: its box, the sphere's index in lo's fourth lane. The build
// partitions these 32-byte records in place (sequential memory), not indices into them (a cache
// miss per sphere per level: 90% of the 1M build before).
// The id's bits read as a float are a denormal (any id < 2^23): arithmetic on that lane took a
// microcode assist per add and multiply, ~75% of the 1M-sphere build, so the centroid clears it
// with a bitwise and first (x, y, z are unchanged: the same tree).
struct PrimRef {
  Box4 b;
  simd::f4 centroid() const { return (simd::zeroW(b.lo) + b.hi) * simd::splat(0.5f); }
  uint32_t id() const {
    alignas(16) float l[4];
    simd::store(l, b.lo);
    uint32_t i;
    std::memcpy(&i, &l[3], sizeof i);
    return i;
  }
};

class Builder {
 public:
  // (The arrays are left uninitialised: every record is written once, in parallel.)
  Builder(const std::vector<SphereData>& spheres, Array<uint32_t>& index, Partition partition)
      : index_(index),
        n_(uint32_t(spheres.size())),
        partition_(partition),
#ifdef TT_TSAN
        threads_(1),
#else
        threads_(uint32_t(std::max(1, tbb::this_task_arena::max_concurrency()))),
#endif
        refs_(unsetArray<PrimRef>(spheres.size())),
        nodes_(unsetArray<BNode>(2 * spheres.size())),
        flags_(unsetArray<uint8_t>(partition == Partition::Parallel ||
                                           spheres.size() >= kParallelPartition
                                       ? spheres.size()
                                       : 0)) {
    bounds_ = reduceChunks(
        0, n_, SideBoxes{},
        [&](uint32_t i0, uint32_t i1, SideBoxes& acc) {  // left: the boxes, right: the centroids
          for (uint32_t i = i0; i < i1; ++i) {
            const Aabb b = sphereBox(spheres[i].center, spheres[i].radius);
            float w;
            std::memcpy(&w, &i, sizeof w);
            PrimRef& r = refs_[i];
            r.b.lo = simd::set(b.lo.x, b.lo.y, b.lo.z, w);
            r.b.hi = simd::set(b.hi.x, b.hi.y, b.hi.z);
            acc.left.grow(r.b);
            acc.right.grow(r.centroid());
          }
        },
        [](SideBoxes& acc, const SideBoxes& o) { acc.merge(o); });
  }

  // The binary nodes (root at 0), owned by the caller.
  Array<BNode> build() {
    build(0, 0, 1, 0, n_, bounds_.left, bounds_.right);
    parallelRange(0, n_, [&](uint32_t i0, uint32_t i1) {
      for (uint32_t i = i0; i < i1; ++i) index_[i] = refs_[i].id();
    });
    // Freed before the caller's collapse allocates the 4-wide nodes: a lower peak RSS.
    Array<PrimRef>().swap(refs_);
    Array<uint8_t>().swap(flags_);
    return std::move(nodes_);
  }

 private:
  void boundsOf(uint32_t start, uint32_t count, Box4& box, Box4& cbox) const {
    box = Box4::empty();
    cbox = Box4::empty();
    for (uint32_t i = start; i < start + count; ++i) {
      box.grow(refs_[i].b);
      cbox.grow(refs_[i].centroid());
    }
  }

  void makeLeaf(BNode& n, uint32_t start, uint32_t count) {
    n.start = start;
    n.count = count;
    n.left = 0;
    n.n4 = 0;
    n.area = 0.0f;
  }

  // An inner node whose children are built: the Node4s its collapse makes.
  void setInner(uint32_t node) {
    uint32_t kids[4];
    const int nk = kidsOf(nodes_.data(), node, kids);
    uint32_t n4 = 1;
    for (int i = 0; i < nk; ++i) n4 += nodes_[kids[i]].n4;
    nodes_[node].n4 = n4;
  }

  struct Binner {
    alignas(16) float lo[4], scale[4];
    int nb;
    void bin(simd::f4 c, int out[4]) const {
      simd::binIndex(c, simd::load(lo), simd::load(scale), nb - 1, out);
    }
    int binOn(simd::f4 c, int axis) const {
      int b[4];
      bin(c, b);
      return b[axis];
    }
  };

  // The chosen split: a sphere goes left when its centroid's bin on `axis` is <= `bin`.
  struct Split {
    const Binner* bn;
    int axis, bin;
    bool left(simd::f4 c) const { return bn->binOn(c, axis) <= bin; }
  };

  void binRange(const Binner& bn, uint32_t i0, uint32_t i1, Bins& bins) const {
    for (uint32_t i = i0; i < i1; ++i) {
      const PrimRef& r = refs_[i];
      const simd::f4 c = r.centroid();
      int b[4];
      bn.bin(c, b);
      const Box4 box{simd::zeroW(r.b.lo), r.b.hi};  // no id in the bins' lane w
      for (int a = 0; a < 3; ++a) {
        bins.box[a][b[a]].grow(box);
        ++bins.count[a][b[a]];
      }
    }
  }

  // Moves the spheres of [start, start + count) that go left before the others, in the very
  // order std::partition leaves them: it swaps the j-th sphere from the left that belongs right
  // with the j-th from the right that belongs left, and the left side's size `mid` is known from
  // the bins, so both sides' misplaced spheres are found in blocks without a branch on the side
  // (BlockQuicksort's idea; a mispredicted branch per sphere was half of the partition) and
  // swapped pairwise. Grows the sides' centroid boxes.
  void partitionRange(uint32_t start, uint32_t count, uint32_t mid, const Split& sp,
                      SideBoxes& sb) {
    PrimRef* p = refs_.data() + start;
    constexpr uint32_t kBlock = 64;
    uint32_t lbuf[kBlock], rbuf[kBlock];
    uint32_t ln = 0, lk = 0, rn = 0, rk = 0;  // misplaced found in each side's block, and swapped
    uint32_t li = 0, ri = count;              // still to scan: [li, mid) upwards, [mid, ri) down
    for (;;) {
      while (lk == ln && li < mid) {
        ln = lk = 0;
        const uint32_t e = std::min(mid, li + kBlock);
        for (uint32_t i = li; i < e; ++i) {
          const simd::f4 c = p[i].centroid();
          const bool l = sp.left(c);
          sb.grow(l, c);
          lbuf[ln] = i;
          ln += !l;
        }
        li = e;
      }
      while (rk == rn && ri > mid) {
        rn = rk = 0;
        const uint32_t e = ri - mid > kBlock ? ri - kBlock : mid;
        for (uint32_t j = ri; j-- > e;) {
          const simd::f4 c = p[j].centroid();
          const bool l = sp.left(c);
          sb.grow(l, c);
          rbuf[rn] = j;
          rn += l;
        }
        ri = e;
      }
      const uint32_t m = std::min(ln - lk, rn - rk);
      if (m == 0) break;  // a side is done, and so the other (as many misplaced on each)
      for (uint32_t k = 0; k < m; ++k) std::swap(p[lbuf[lk + k]], p[rbuf[rk + k]]);
      lk += m;
      rk += m;
    }
  }

  // The partition as it was first written (Partition::Reference): std::partition, its predicate
  // growing the side's centroid box, a branch per sphere.
  void partitionReference(uint32_t start, uint32_t count, const Split& sp, SideBoxes& sb) {
    PrimRef* first = refs_.data() + start;
    std::partition(first, first + count, [&](const PrimRef& r) {
      const simd::f4 c = r.centroid();
      const bool left = sp.left(c);
      (left ? sb.left : sb.right).grow(c);
      return left;
    });
  }

  // The same pairs swapped in parallel: each chunk of a side marks its spheres' sides and counts
  // its misplaced ones; from the counts' prefix sums every left chunk finds the right-side
  // partner of its first misplaced sphere and swaps its pairs. Side boxes merged in chunk order.
  void partitionParallel(uint32_t start, uint32_t count, uint32_t mid, const Split& sp,
                         SideBoxes& sb) {
    PrimRef* p = refs_.data() + start;
    uint8_t* goesLeft = flags_.data() + start;
    const uint32_t nl = (mid + kGrain - 1) / kGrain, nr = (count - mid + kGrain - 1) / kGrain;
    // Left chunk c: [c * kGrain, ...) clipped at mid; right chunk r: down from count - r * kGrain.
    auto lo = [&](uint32_t c) {
      if (c < nl) return c * kGrain;
      const uint32_t down = (c - nl + 1) * kGrain;
      return count - mid > down ? count - down : mid;
    };
    auto hi = [&](uint32_t c) {
      return c < nl ? std::min(mid, (c + 1) * kGrain) : count - (c - nl) * kGrain;
    };
    std::vector<uint32_t> misplaced(nl + nr);
    std::vector<SideBoxes> boxes(nl + nr);
    parallelEach(nl + nr, [&](uint32_t c) {
      uint32_t m = 0;
      SideBoxes b;
      const bool leftSide = c < nl;
      for (uint32_t i = lo(c); i < hi(c); ++i) {
        const simd::f4 ct = p[i].centroid();
        const bool l = sp.left(ct);
        b.grow(l, ct);
        goesLeft[i] = l;
        m += l != leftSide;
      }
      misplaced[c] = m;
      boxes[c] = b;
    });
    for (const SideBoxes& b : boxes) sb.merge(b);
    std::vector<uint32_t> rankOfRight(nr + 1, 0);  // misplaced right of the chunks before
    for (uint32_t r = 0; r < nr; ++r) rankOfRight[r + 1] = rankOfRight[r] + misplaced[nl + r];
    std::vector<uint32_t> rankOfLeft(nl, 0);
    for (uint32_t c = 1; c < nl; ++c) rankOfLeft[c] = rankOfLeft[c - 1] + misplaced[c - 1];
    parallelEach(nl, [&](uint32_t c) {
      uint32_t todo = misplaced[c];
      if (todo == 0) return;
      const uint32_t rank = rankOfLeft[c];
      const uint32_t r = uint32_t(std::upper_bound(rankOfRight.begin(), rankOfRight.end(), rank) -
                                  rankOfRight.begin()) -
                         1;
      uint32_t j = hi(nl + r);  // one past the next right-side candidate, downwards
      for (uint32_t skip = rank - rankOfRight[r]; skip > 0; skip -= goesLeft[j]) --j;
      for (uint32_t i = lo(c); todo > 0; ++i) {
        if (goesLeft[i]) continue;
        do --j;
        while (!goesLeft[j]);
        std::swap(p[i], p[j]);
        --todo;
      }
    });
  }

  // Builds node `node` over [start, start + count). A subtree of c spheres has at most 2c - 1
  // nodes: the node's descendants get the indices from `free` on (its children at free and
  // free + 1, then the left child's descendants, then the right's), so the numbering needs no
  // shared counter (an atomic both threads bumped per node, on the cache line of the builder's
  // pointers) and is the same on any thread count.
  void build(int depth, uint32_t node, uint32_t free, uint32_t start, uint32_t count,
             const Box4& box4, const Box4& cbox4) {
    BNode& n = nodes_[node];
    const Aabb nbox = box4.box();
    n.setBox(nbox);
    if (count <= 1) return makeLeaf(n, start, count);
    const Aabb cbox = cbox4.box();

    // Bin the centroids along all three axes in one pass.
    Binner bn;
    const int nb = binsFor(count);
    bn.nb = nb;
    bool any = false;
    for (int a = 0; a < 3; ++a) {
      const float ext = cbox.hi[a] - cbox.lo[a];
      bn.lo[a] = cbox.lo[a];
      bn.scale[a] = ext > 0.0f ? float(nb) * 0.99999f / ext : 0.0f;
      any |= bn.scale[a] != 0.0f;
    }
    bn.lo[3] = bn.scale[3] = 0.0f;
    if (count == 2) return buildPair(depth, n, nbox, free, start, bn, any);
    Bins bins(nb);
    if (any) {
      if (count >= kParallelBinning) {
        bins = reduceChunks(
            start, start + count, Bins(nb),
            [&](uint32_t i0, uint32_t i1, Bins& acc) { binRange(bn, i0, i1, acc); },
            [](Bins& acc, const Bins& o) { acc.merge(o); });
      } else {
        binRange(bn, start, start + count, bins);
      }
    }
    float bestCost = kInf;
    int bestAxis = -1, bestBin = -1;
    for (int a = 0; a < 3; ++a) {
      if (bn.scale[a] == 0.0f) continue;
      float rightArea[kBins];
      uint32_t rightCount[kBins];
      Box4 acc = Box4::empty();
      uint32_t cnt = 0;
      for (int b = nb - 1; b > 0; --b) {
        acc.grow(bins.box[a][b]);
        cnt += bins.count[a][b];
        rightArea[b] = acc.halfArea();
        rightCount[b] = cnt;
      }
      acc = Box4::empty();
      cnt = 0;
      for (int b = 0; b < nb - 1; ++b) {  // split between bin b and b + 1
        acc.grow(bins.box[a][b]);
        cnt += bins.count[a][b];
        if (cnt == 0 || rightCount[b + 1] == 0) continue;
        const float cost =
            acc.halfArea() * float(cnt) + rightArea[b + 1] * float(rightCount[b + 1]);
        if (cost < bestCost) {
          bestCost = cost;
          bestAxis = a;
          bestBin = b;
        }
      }
    }
    const float area = nbox.halfArea();
    const float splitCost = kTraversalCost + (area > 0.0f ? bestCost / area : 0.0f);
    if (count <= kMaxLeaf && (bestAxis < 0 || splitCost >= float(count)))
      return makeLeaf(n, start, count);

    uint32_t mid = 0;
    Box4 lbox = Box4::empty(), lcbox = Box4::empty(), rbox = Box4::empty(), rcbox = Box4::empty();
    if (bestAxis >= 0) {  // both sides hold spheres (the sweep skips empty ones)
      for (int b = 0; b <= bestBin; ++b) mid += bins.count[bestAxis][b];
      const Split sp{&bn, bestAxis, bestBin};
      SideBoxes sb;
      switch (partition_) {
        case Partition::Reference:
          partitionReference(start, count, sp, sb);
          break;
        case Partition::Block:
          partitionRange(start, count, mid, sp, sb);
          break;
        case Partition::Parallel:
          partitionParallel(start, count, mid, sp, sb);
          break;
        case Partition::Auto:  // in parallel while fewer nodes this big than threads run at once
          if (count >= kParallelPartition && uint64_t(count) * threads_ > n_)
            partitionParallel(start, count, mid, sp, sb);
          else
            partitionRange(start, count, mid, sp, sb);
          break;
      }
      lcbox = sb.left;
      rcbox = sb.right;
      for (int b = 0; b < nb; ++b) (b <= bestBin ? lbox : rbox).grow(bins.box[bestAxis][b]);
    } else {  // every centroid in one place: split the range in half
      mid = count / 2;
      boundsOf(start, mid, lbox, lcbox);
      boundsOf(start + mid, count - mid, rbox, rcbox);
    }
    const uint32_t left = free, lfree = free + 2, rfree = free + 2 * mid;
    n.count = 0;
    n.start = 0;
    n.left = left;
    n.area = area;
    if (count >= kParallelBelow) {
      fork(
          depth, [=, this] { build(depth + 1, left, lfree, start, mid, lbox, lcbox); },
          [=, this] { build(depth + 1, left + 1, rfree, start + mid, count - mid, rbox, rcbox); });
    } else {
      build(depth + 1, left, lfree, start, mid, lbox, lcbox);
      build(depth + 1, left + 1, rfree, start + mid, count - mid, rbox, rcbox);
    }
    setInner(node);
  }

  // Two spheres (a third of the nodes: most leaves hold one sphere) get the answer of the bins and
  // sweeps below without them. Where the two spheres' bins differ on an axis, every split between
  // them costs area(p) * 1 + area(q) * 1, the same float on every axis (a sum commutes), so the
  // sweep keeps the first such axis and the lower sphere's bin; the partition puts that sphere
  // first. Same tree (the build's hash is unchanged).
  void buildPair(int depth, BNode& n, const Aabb& nbox, uint32_t free, uint32_t start,
                 const Binner& bn, bool any) {
    PrimRef* p = refs_.data() + start;
    const simd::f4 c[2] = {p[0].centroid(), p[1].centroid()};
    int bin[2][4];
    bn.bin(c[0], bin[0]);
    bn.bin(c[1], bin[1]);
    int axis = -1;
    for (int a = 0; any && a < 3 && axis < 0; ++a)
      if (bn.scale[a] != 0.0f && bin[0][a] != bin[1][a]) axis = a;
    const int low = axis >= 0 && bin[1][axis] < bin[0][axis] ? 1 : 0;
    const Box4 lbox{simd::zeroW(p[low].b.lo), p[low].b.hi};
    const Box4 rbox{simd::zeroW(p[1 - low].b.lo), p[1 - low].b.hi};
    const float cost = axis >= 0 ? lbox.halfArea() * 1.0f + rbox.halfArea() * 1.0f : kInf;
    if (!(cost < kInf)) axis = -1;  // the sweep's `cost < bestCost` fails for inf and NaN
    const float area = nbox.halfArea();
    const float splitCost = kTraversalCost + (area > 0.0f ? cost / area : 0.0f);
    if (axis < 0 || splitCost >= 2.0f) return makeLeaf(n, start, 2);
    if (low == 1) std::swap(p[0], p[1]);
    const uint32_t left = free;
    n.count = 0;
    n.start = 0;
    n.left = left;
    n.area = area;
    n.n4 = 1;  // two leaves
    build(depth + 1, left, free + 2, start, 1, lbox, Box4{c[low], c[low]});
    build(depth + 1, left + 1, free + 2, start + 1, 1, rbox, Box4{c[1 - low], c[1 - low]});
  }

  Array<uint32_t>& index_;
  uint32_t n_;
  Partition partition_;
  uint32_t threads_;  // Auto's parallel partition: the tree is the same either way (tested)
  Array<PrimRef> refs_;
  Array<BNode> nodes_;
  Array<uint8_t> flags_;  // partitionParallel's sides, by position
  SideBoxes bounds_;      // the root's box (left) and centroid box (right)
};

}  // namespace

template <class T>
static void gatherAll(const Array<uint32_t>& order, const T* in, T* out) {
  parallelRange(0, uint32_t(order.size()), [&](uint32_t i0, uint32_t i1) {
    for (uint32_t i = i0; i < i1; ++i) out[i] = in[order[i]];
  });
}

void gather(const Array<uint32_t>& order, const SphereData* in, SphereData* out) {
  gatherAll(order, in, out);
}

void gather(const Array<uint32_t>& order, const uint8_t* in, uint8_t* out) {
  gatherAll(order, in, out);
}

Tree buildTree(const std::vector<SphereData>& spheres, Partition partition) {
  Tree tree;
  const size_t n = spheres.size();
  if (n >= (size_t(1) << (31 - kCountBits)))
    throw std::runtime_error("bvh: too many spheres for the leaf encoding");
  if (n == 0) return tree;
  tree.order.resize(n);
  Builder builder(spheres, tree.order, partition);
  const Array<BNode> bin = builder.build();
  const uint32_t total = bin[0].count > 0 ? 1 : bin[0].n4;
  tree.nodes = unsetArray<Node4>(total);  // the collapse writes every field
  const CollapseResult r = collapse(bin.data(), tree.nodes.data());
  tree.depth = r.depth;
  tree.leaves = r.leaves;
  return tree;
}

}  // namespace tt::bvh
