#include "backends/thesis/bvh_build.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <thread>

#ifndef TT_TSAN
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_group.h>
#endif

#include "backends/common/simd.h"
#include "core/bounds.h"

namespace tt::bvh {

namespace {

struct BNode {  // every field is set by the builder (no zeroing of the 2n-node array)
  Aabb box;
  uint32_t left, right;  // inner: children (node indices)
  uint32_t start, count;  // leaf when count > 0: range of the index array
};

constexpr int kBins = 16;
constexpr float kTraversalCost = 1.0f;  // relative to one sphere test (0.5, 2: no faster)
constexpr uint32_t kParallelBelow = 4096;
constexpr uint32_t kParallelBinning = 1u << 17;  // nodes this big bin their spheres in parallel
constexpr uint32_t kGrain = 1u << 14;            // spheres per task of a parallel loop

// The build's parallelism, as render/parallel.h does it: TBB, and in the ThreadSanitizer build
// (TT_TSAN; Debian's libtbb is not built with TSan) std::thread for the top forks and plain loops
// otherwise. Every result is the same on any thread count: loops write disjoint ranges, and
// reductions are min/max and integer sums.
template <class Fn>
void parallelRange(uint32_t begin, uint32_t end, Fn fn) {
#ifdef TT_TSAN
  fn(begin, end);
#else
  tbb::parallel_for(tbb::blocked_range<uint32_t>(begin, end, kGrain),
                    [&](const tbb::blocked_range<uint32_t>& r) { fn(r.begin(), r.end()); });
#endif
}

// a() and b() at once; `depth` (of the node that forks) bounds the threads of the TSan build.
template <class A, class B>
void fork(int depth, A a, B b) {
#ifdef TT_TSAN
  if (depth < 3) {
    std::thread t(a);
    b();
    t.join();
    return;
  }
  a();
  b();
#else
  (void)depth;
  tbb::task_group tg;
  tg.run(a);
  b();
  tg.wait();
#endif
}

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
  Builder(const std::vector<SphereData>& spheres, std::vector<uint32_t>& index)
      : index_(index),
        n_(uint32_t(spheres.size())),
        refs_(new PrimRef[spheres.size()]),
        nodes_(new BNode[2 * spheres.size()]) {
    parallelRange(0, n_, [&](uint32_t i0, uint32_t i1) {
      for (uint32_t i = i0; i < i1; ++i) {
        const Aabb b = sphereBox(spheres[i].center, spheres[i].radius);
        float w;
        std::memcpy(&w, &i, sizeof w);
        refs_[i].b.lo = simd::set(b.lo.x, b.lo.y, b.lo.z, w);
        refs_[i].b.hi = simd::set(b.hi.x, b.hi.y, b.hi.z);
      }
    });
  }

  // The binary nodes (root at 0), owned by the caller.
  std::unique_ptr<BNode[]> build() {
    next_ = 1;
    Box4 box = Box4::empty(), cbox = Box4::empty();
    boundsOf(0, n_, box, cbox);
    build(0, 0, 0, n_, box, cbox);
    parallelRange(0, n_, [&](uint32_t i0, uint32_t i1) {
      for (uint32_t i = i0; i < i1; ++i) index_[i] = refs_[i].id();
    });
    refs_.reset();  // before the caller's collapse allocates the 4-wide nodes: a lower peak RSS
    nodeCount = next_.load();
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
    n.left = n.right = 0;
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

  void build(int depth, uint32_t node, uint32_t start, uint32_t count, const Box4& box4,
             const Box4& cbox4) {
    BNode& n = nodes_[node];
    n.box = box4.box();
    if (count <= 1) return makeLeaf(n, start, count);
    const Aabb cbox = cbox4.box();

    // Bin the centroids along all three axes in one pass.
    Binner bn;
    const int nb = int(std::min<uint32_t>(kBins, std::max<uint32_t>(4, count)));
    bn.nb = nb;
    bool any = false;
    for (int a = 0; a < 3; ++a) {
      const float ext = cbox.hi[a] - cbox.lo[a];
      bn.lo[a] = cbox.lo[a];
      bn.scale[a] = ext > 0.0f ? float(nb) * 0.99999f / ext : 0.0f;
      any |= bn.scale[a] != 0.0f;
    }
    bn.lo[3] = bn.scale[3] = 0.0f;
    if (count == 2) return buildPair(depth, n, start, bn, any);
    Bins bins(nb);
    if (any) {
#ifndef TT_TSAN
      if (count >= kParallelBinning) {
        bins = tbb::parallel_reduce(
            tbb::blocked_range<uint32_t>(start, start + count, kGrain), Bins(nb),
            [&](const tbb::blocked_range<uint32_t>& r, Bins acc) {
              binRange(bn, r.begin(), r.end(), acc);
              return acc;
            },
            [](Bins x, const Bins& y) {
              x.merge(y);
              return x;
            });
      } else
#endif
      {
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
    const float area = n.box.halfArea();
    const float splitCost = kTraversalCost + (area > 0.0f ? bestCost / area : 0.0f);
    if (count <= kMaxLeaf && (bestAxis < 0 || splitCost >= float(count)))
      return makeLeaf(n, start, count);

    uint32_t mid = 0;
    Box4 lbox = Box4::empty(), lcbox = Box4::empty(), rbox = Box4::empty(), rcbox = Box4::empty();
    if (bestAxis >= 0) {
      PrimRef* first = refs_.get() + start;
      // The predicate also grows the side's centroid box (growing twice by one centroid, should
      // std::partition test an element twice, changes nothing).
      mid = uint32_t(std::partition(first, first + count,
                                    [&](const PrimRef& r) {
                                      const simd::f4 c = r.centroid();
                                      const bool left = bn.binOn(c, bestAxis) <= bestBin;
                                      (left ? lcbox : rcbox).grow(c);
                                      return left;
                                    }) -
                     first);
      for (int b = 0; b < nb; ++b) (b <= bestBin ? lbox : rbox).grow(bins.box[bestAxis][b]);
    }
    if (mid == 0 || mid == count) {  // every centroid in one place: split the range in half
      mid = count / 2;
      boundsOf(start, mid, lbox, lcbox);
      boundsOf(start + mid, count - mid, rbox, rcbox);
    }
    const uint32_t left = next_.fetch_add(2);
    n.count = 0;
    n.start = 0;
    n.left = left;
    n.right = left + 1;
    if (count >= kParallelBelow) {
      fork(
          depth, [=, this] { build(depth + 1, left, start, mid, lbox, lcbox); },
          [=, this] { build(depth + 1, left + 1, start + mid, count - mid, rbox, rcbox); });
    } else {
      build(depth + 1, left, start, mid, lbox, lcbox);
      build(depth + 1, left + 1, start + mid, count - mid, rbox, rcbox);
    }
  }

  // Two spheres (a third of the nodes: most leaves hold one sphere) get the answer of the bins and
  // sweeps below without them. Where the two spheres' bins differ on an axis, every split between
  // them costs area(p) * 1 + area(q) * 1, the same float on every axis (a sum commutes), so the
  // sweep keeps the first such axis and the lower sphere's bin; the partition puts that sphere
  // first. Same tree (the build's hash is unchanged).
  void buildPair(int depth, BNode& n, uint32_t start, const Binner& bn, bool any) {
    PrimRef* p = refs_.get() + start;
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
    const float area = n.box.halfArea();
    const float splitCost = kTraversalCost + (area > 0.0f ? cost / area : 0.0f);
    if (axis < 0 || splitCost >= 2.0f) return makeLeaf(n, start, 2);
    if (low == 1) std::swap(p[0], p[1]);
    const uint32_t left = next_.fetch_add(2);
    n.count = 0;
    n.start = 0;
    n.left = left;
    n.right = left + 1;
    build(depth + 1, left, start, 1, lbox, Box4{c[low], c[low]});
    build(depth + 1, left + 1, start + 1, 1, rbox, Box4{c[1 - low], c[1 - low]});
  }

  std::vector<uint32_t>& index_;
  uint32_t n_;
  std::unique_ptr<PrimRef[]> refs_;
  std::unique_ptr<BNode[]> nodes_;
 public:
  uint32_t nodeCount = 0;
 private:
  std::atomic<uint32_t> next_{0};
};

class Collapser {
 public:
  Collapser(const BNode* bin, std::vector<Node4>& out) : bin_(bin), out_(out) {}

  // Returns the index of the Node4 made from binary node b, and the depth below it.
  uint32_t collapse(uint32_t b, int depth) {
    maxDepth_ = std::max(maxDepth_, depth);
    uint32_t kids[4];
    int nk = 0;
    if (bin_[b].count > 0) {
      kids[nk++] = b;  // a root that is a leaf
    } else {
      kids[nk++] = bin_[b].left;
      kids[nk++] = bin_[b].right;
      while (nk < 4) {  // open the inner child with the largest surface
        int best = -1;
        float bestArea = -1.0f;
        for (int i = 0; i < nk; ++i)
          if (bin_[kids[i]].count == 0 && bin_[kids[i]].box.halfArea() > bestArea) {
            best = i;
            bestArea = bin_[kids[i]].box.halfArea();
          }
        if (best < 0) break;
        const uint32_t open = kids[best];
        kids[best] = bin_[open].left;
        kids[nk++] = bin_[open].right;
      }
    }
    const uint32_t self = uint32_t(out_.size());
    out_.emplace_back();
    uint32_t codes[4];
    for (int i = 0; i < nk; ++i) {
      const BNode& k = bin_[kids[i]];
      codes[i] = k.count > 0 ? leafCode(k.start, k.count) : collapse(kids[i], depth + 1);
      if (k.count > 0) ++leaves_;
    }
    Node4& n = out_[self];
    for (int i = 0; i < 4; ++i) {
      const Aabb box = i < nk ? bin_[kids[i]].box : Aabb{};  // empty: lo = +inf, hi = -inf
      n.b[0][i] = box.lo.x;
      n.b[1][i] = box.lo.y;
      n.b[2][i] = box.lo.z;
      n.b[3][i] = box.hi.x;
      n.b[4][i] = box.hi.y;
      n.b[5][i] = box.hi.z;
      n.child[i] = i < nk ? codes[i] : kEmpty;
    }
    return self;
  }
  int maxDepth() const { return maxDepth_; }
  size_t leaves() const { return leaves_; }

 private:
  const BNode* bin_;
  std::vector<Node4>& out_;
  int maxDepth_ = 0;
  size_t leaves_ = 0;
};

}  // namespace

Tree buildTree(const std::vector<SphereData>& spheres) {
  Tree tree;
  const size_t n = spheres.size();
  if (n >= (size_t(1) << (31 - kCountBits)))
    throw std::runtime_error("bvh: too many spheres for the leaf encoding");
  if (n == 0) return tree;
  tree.order.resize(n);
  Builder builder(spheres, tree.order);
  const std::unique_ptr<BNode[]> bin = builder.build();
  tree.nodes.reserve(builder.nodeCount / 2 + 1);
  Collapser c(bin.get(), tree.nodes);
  c.collapse(0, 1);
  tree.depth = c.maxDepth();
  tree.leaves = c.leaves();
  return tree;
}

}  // namespace tt::bvh
