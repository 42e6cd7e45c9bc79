#include "backends/thesis/bvh.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_group.h>

#include "backends/common/primary_frame.h"
#include "backends/common/primitives.h"
#include "backends/thesis/simd.h"

namespace tt {

namespace {

// ---------------------------------------------------------------------------------------------
// Build: binary binned-SAH tree over sphere boxes, then collapsed into 4-wide nodes.

struct Box {
  vec3 lo{kInf}, hi{-kInf};
  void grow(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  void grow(const vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  float halfArea() const {
    const vec3 e = hi - lo;
    if (e.x < 0.0f || e.y < 0.0f || e.z < 0.0f) return 0.0f;
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};

// The sphere's box, pushed outward by a few ulps of its coordinates so that a hit the sphere
// test reports at a tangent point is never culled by the rounding of the box itself.
Box sphereBox(const SphereData& s) {
  const float mag = std::max({std::fabs(s.center.x), std::fabs(s.center.y), std::fabs(s.center.z)});
  const float e = s.radius + 4e-7f * (mag + s.radius);
  return {s.center - e, s.center + e};
}

struct BNode {  // every field is set by the builder (no zeroing of the 2n-node array)
  Box box;
  uint32_t left, right;  // inner: children (node indices)
  uint32_t start, count;  // leaf when count > 0: range of the index array
};

constexpr int kBins = 16;
constexpr uint32_t kMaxLeaf = 4;        // a leaf holds at most this many spheres (1, 2: no faster)
constexpr float kTraversalCost = 1.0f;  // relative to one sphere test (0.5, 2: no faster)
constexpr uint32_t kParallelBelow = 4096;
constexpr uint32_t kParallelBinning = 1u << 17;  // nodes this big bin their spheres in parallel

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
  Box box() const {
    alignas(16) float l[4], h[4];
    simd::store(l, lo);
    simd::store(h, hi);
    return {vec3(l[0], l[1], l[2]), vec3(h[0], h[1], h[2])};
  }
};

// Per axis and bin: the spheres' boxes, their centroids' box and their count. Child bounds are
// unions of bins, so no node walks its spheres again for its own box.
// Only the first nb bins are set up: a small node uses fewer bins (the per-node cost of 16
// bins x 3 axes dominated the build below ~16 spheres).
struct Bins {
  int nb;
  Box4 box[3][kBins], cbox[3][kBins];
  uint32_t count[3][kBins];
  explicit Bins(int bins) : nb(bins) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < nb; ++b) {
        box[a][b] = Box4::empty();
        cbox[a][b] = Box4::empty();
        count[a][b] = 0;
      }
  }
  void merge(const Bins& o) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < nb; ++b) {
        box[a][b].grow(o.box[a][b]);
        cbox[a][b].grow(o.cbox[a][b]);
        count[a][b] += o.count[a][b];
      }
  }
};

// One sphere as the build moves it: its box, the sphere's index in lo's fourth lane. The build
// partitions these 32-byte records in place (sequential memory), not indices into them (a cache
// miss per sphere per level: 90% of the 1M build before).
struct PrimRef {
  Box4 b;
  simd::f4 centroid() const { return (b.lo + b.hi) * simd::splat(0.5f); }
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
  Builder(const std::vector<SphereData>& spheres, std::vector<uint32_t>& index)
      : index_(index), refs_(spheres.size()), nodes_(new BNode[2 * spheres.size()]) {
    for (size_t i = 0; i < spheres.size(); ++i) {
      const Box b = sphereBox(spheres[i]);
      float w;
      const uint32_t id = uint32_t(i);
      std::memcpy(&w, &id, sizeof w);
      refs_[i].b.lo = simd::set(b.lo.x, b.lo.y, b.lo.z, w);
      refs_[i].b.hi = simd::set(b.hi.x, b.hi.y, b.hi.z);
    }
  }

  // The binary nodes (root at 0), owned by the caller.
  std::unique_ptr<BNode[]> build() {
    next_ = 1;
    Box4 box = Box4::empty(), cbox = Box4::empty();
    boundsOf(0, uint32_t(index_.size()), box, cbox);
    build(0, 0, uint32_t(index_.size()), box, cbox);
    for (size_t i = 0; i < refs_.size(); ++i) index_[i] = refs_[i].id();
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
      for (int a = 0; a < 3; ++a) {
        bins.box[a][b[a]].grow(r.b);
        bins.cbox[a][b[a]].grow(c);
        ++bins.count[a][b[a]];
      }
    }
  }

  void build(uint32_t node, uint32_t start, uint32_t count, const Box4& box4, const Box4& cbox4) {
    BNode& n = nodes_[node];
    n.box = box4.box();
    if (count <= 1) return makeLeaf(n, start, count);
    const Box cbox = cbox4.box();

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
    Bins bins(nb);
    if (any) {
      if (count >= kParallelBinning) {
        bins = tbb::parallel_reduce(
            tbb::blocked_range<uint32_t>(start, start + count, 1u << 14), Bins(nb),
            [&](const tbb::blocked_range<uint32_t>& r, Bins acc) {
              binRange(bn, r.begin(), r.end(), acc);
              return acc;
            },
            [](Bins x, const Bins& y) {
              x.merge(y);
              return x;
            });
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
        rightArea[b] = acc.box().halfArea();
        rightCount[b] = cnt;
      }
      acc = Box4::empty();
      cnt = 0;
      for (int b = 0; b < nb - 1; ++b) {  // split between bin b and b + 1
        acc.grow(bins.box[a][b]);
        cnt += bins.count[a][b];
        if (cnt == 0 || rightCount[b + 1] == 0) continue;
        const float cost = acc.box().halfArea() * float(cnt) + rightArea[b + 1] * float(rightCount[b + 1]);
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
      PrimRef* first = refs_.data() + start;
      mid = uint32_t(std::partition(first, first + count,
                                    [&](const PrimRef& r) {
                                      return bn.binOn(r.centroid(), bestAxis) <= bestBin;
                                    }) -
                     first);
      for (int b = 0; b < nb; ++b) {
        (b <= bestBin ? lbox : rbox).grow(bins.box[bestAxis][b]);
        (b <= bestBin ? lcbox : rcbox).grow(bins.cbox[bestAxis][b]);
      }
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
      tbb::task_group tg;
      tg.run([=, this] { build(left, start, mid, lbox, lcbox); });
      build(left + 1, start + mid, count - mid, rbox, rcbox);
      tg.wait();
    } else {
      build(left, start, mid, lbox, lcbox);
      build(left + 1, start + mid, count - mid, rbox, rcbox);
    }
  }

  std::vector<uint32_t>& index_;
  std::vector<PrimRef> refs_;
  std::unique_ptr<BNode[]> nodes_;
 public:
  uint32_t nodeCount = 0;
 private:
  std::atomic<uint32_t> next_{0};
};

// 4-wide node: the boxes of four children as rows lo.x, lo.y, lo.z, hi.x, hi.y, hi.z.
struct alignas(64) Node4 {
  float b[6][4];
  uint32_t child[4];
};

constexpr uint32_t kEmpty = 0xFFFFFFFFu;
constexpr uint32_t kLeafBit = 0x80000000u;
constexpr uint32_t kCountBits = 3;  // count 1..kMaxLeaf in the low bits of a leaf code
inline bool isLeaf(uint32_t c) { return (c & kLeafBit) != 0; }
inline uint32_t leafCode(uint32_t start, uint32_t count) {
  return kLeafBit | (start << kCountBits) | count;
}
inline uint32_t leafStart(uint32_t c) { return (c & ~kLeafBit) >> kCountBits; }
inline uint32_t leafCount(uint32_t c) { return c & ((1u << kCountBits) - 1); }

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
      const Box box = i < nk ? bin_[kids[i]].box : Box{};  // empty: lo = +inf, hi = -inf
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

// ---------------------------------------------------------------------------------------------
// Traversal.

// Per-ray terms of the slab test. 1/d is +-inf for a zero component (IEEE), and the near plane
// of each axis is picked by the sign of 1/d, so -0 counts as negative and no min/max per axis is
// needed.
struct RayPre {
  simd::f4 ox, oy, oz, ix, iy, iz;
  int nx, ny, nz;  // rows of the near planes (0..2 = lo, 3..5 = hi)
  int fx, fy, fz;  // rows of the far planes
};

inline RayPre prepare(const Ray& r) {
  RayPre p;
  const vec3 inv(1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z);
  p.ox = simd::splat(r.org.x);
  p.oy = simd::splat(r.org.y);
  p.oz = simd::splat(r.org.z);
  p.ix = simd::splat(inv.x);
  p.iy = simd::splat(inv.y);
  p.iz = simd::splat(inv.z);
  p.nx = std::signbit(inv.x) ? 3 : 0;
  p.ny = std::signbit(inv.y) ? 4 : 1;
  p.nz = std::signbit(inv.z) ? 5 : 2;
  p.fx = (p.nx + 3) % 6;
  p.fy = (p.ny + 3) % 6;
  p.fz = (p.nz + 3) % 6;
  return p;
}

// Ize 2013, "Robust BVH ray traversal": scaling the far distances by 1 + 2 gamma(3) makes the
// float slab test conservative.
constexpr float kFarPad = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);

// Mask of the children whose box the ray's interval (tmin, tmax) reaches; entry distances in te.
inline unsigned slab(const Node4& n, const RayPre& p, simd::f4 tmin, simd::f4 tmax, float* te) {
  using namespace simd;
  const f4 nx = (load(n.b[p.nx]) - p.ox) * p.ix;
  const f4 ny = (load(n.b[p.ny]) - p.oy) * p.iy;
  const f4 nz = (load(n.b[p.nz]) - p.oz) * p.iz;
  const f4 fx = (load(n.b[p.fx]) - p.ox) * p.ix;
  const f4 fy = (load(n.b[p.fy]) - p.oy) * p.iy;
  const f4 fz = (load(n.b[p.fz]) - p.oz) * p.iz;
  const f4 entry = maxNaNFirst(nx, maxNaNFirst(ny, maxNaNFirst(nz, tmin)));
  const f4 exit = minNaNFirst(fx, minNaNFirst(fy, minNaNFirst(fz, tmax))) * splat(kFarPad);
  store(te, entry);
  return lessEqualMask(entry, exit);
}

constexpr int kStackSize = 256;

// Up to 16 rays as SIMD lanes for the 4-wide node's slab test, shared by the closest-hit and
// the any-hit packet traversals. Idle lanes (m < 16) repeat the last ray; callers mask them off.
struct Lanes16 {
  simd::f16 ox, oy, oz, ix, iy, iz, tmin;
  unsigned negX = 0, negY = 0, negZ = 0;  // lanes whose reciprocal direction is negative

  // Writes each lane's tMax to tmax (64-byte aligned, 16 floats).
  Lanes16(const Ray* r, int m, float* tmax) {
    alignas(64) float o[3][16], inv[3][16], t0[16];
    for (int i = 0; i < 16; ++i) {
      const Ray& ray = r[std::min(i, m - 1)];
      for (int a = 0; a < 3; ++a) {
        o[a][i] = ray.org[a];
        inv[a][i] = 1.0f / ray.dir[a];
      }
      negX |= unsigned(std::signbit(inv[0][i])) << i;
      negY |= unsigned(std::signbit(inv[1][i])) << i;
      negZ |= unsigned(std::signbit(inv[2][i])) << i;
      t0[i] = ray.tMin;
      tmax[i] = ray.tMax;
    }
    ox = simd::load16(o[0]), oy = simd::load16(o[1]), oz = simd::load16(o[2]);
    ix = simd::load16(inv[0]), iy = simd::load16(inv[1]), iz = simd::load16(inv[2]);
    tmin = simd::load16(t0);
  }

  // The lanes whose ray enters child c of n before `far` (padded, Ize 2013), and their entries.
  unsigned slab(const Node4& n, int c, const simd::f16& far, simd::f16& entry) const {
    using namespace simd;
    const f16 t0x = (splat16(n.b[0][c]) - ox) * ix, t1x = (splat16(n.b[3][c]) - ox) * ix;
    const f16 t0y = (splat16(n.b[1][c]) - oy) * iy, t1y = (splat16(n.b[4][c]) - oy) * iy;
    const f16 t0z = (splat16(n.b[2][c]) - oz) * iz, t1z = (splat16(n.b[5][c]) - oz) * iz;
    entry = maxNaNFirst(select(negX, t1x, t0x),
                        maxNaNFirst(select(negY, t1y, t0y), maxNaNFirst(select(negZ, t1z, t0z), tmin)));
    const f16 exit = minNaNFirst(select(negX, t0x, t1x),
                                 minNaNFirst(select(negY, t0y, t1y), minNaNFirst(select(negZ, t0z, t1z), far))) *
                     splat16(kFarPad);
    return lessEqualMask(entry, exit);
  }
};

class BvhBackend final : public Backend {
 public:
  BvhBackend(const Scene& scene, const Config& config)
      : prims_(scene, config), scene_(scene), primary_(config) {
    const auto t0 = std::chrono::steady_clock::now();
    const size_t n = prims_.spheres.size();
    if (n >= (size_t(1) << (31 - kCountBits)))
      throw std::runtime_error("bvh: too many spheres for the leaf encoding");
    if (n > 0) {
      std::vector<uint32_t> index(n);
      for (uint32_t i = 0; i < n; ++i) index[i] = i;
      Builder builder(prims_.spheres, index);
      const std::unique_ptr<BNode[]> bin = builder.build();
      nodes_.reserve(builder.nodeCount / 2 + 1);
      Collapser c(bin.get(), nodes_);
      c.collapse(0, 1);
      stats_.depth = c.maxDepth();
      stats_.leaves = c.leaves();
      if (3 * stats_.depth + 4 > kStackSize)
        throw std::runtime_error("bvh: tree too deep for the traversal stack");
      spheres_.resize(n);
      ids_.resize(n);
      casts_.resize(n);
      for (size_t i = 0; i < n; ++i) {
        spheres_[i] = prims_.spheres[index[i]];
        ids_[i] = index[i];
        casts_[i] = prims_.casts[index[i]];
      }
    }
    stats_.buildSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats_.nodes = nodes_.size();
    stats_.bytes = nodes_.size() * sizeof(Node4) + spheres_.size() * sizeof(SphereData) +
                   ids_.size() * sizeof(uint32_t) + casts_.size();
  }

  bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters) const override {
    Hit best;
    best.t = ray.tMax;
    bool found = closest(ray, best, counters);
    found |= prims_.intersectPlanes(ray, best, counters);
    if (found) hit = best;
    return found;
  }

  bool occluded(const Ray& ray, TraceCounters* counters) const override {
    uint32_t object;
    return anyHit(ray, object, counters) || prims_.occludedByPlanes(ray, counters);
  }

  bool occluder(const Ray& ray, uint32_t& object, TraceCounters* counters) const override {
    if (anyHit(ray, object, counters)) return true;
    object = UINT32_MAX;
    return prims_.occludedByPlanes(ray, counters);
  }

  // Primary tiles and reflection rays alike: packets of 16 consecutive rays, one ray per SIMD
  // lane, traversed together (each node's boxes tested against the packet's active lanes;
  // children ordered by their nearest entry; per-lane origins). Leaves call intersectSphere per
  // active lane. A primary tile under a per-frame option goes through the frame's structures.
  void intersectMany(const Ray* rays, Hit* hits, bool* found, int n, const RayBatch& batch,
                     TraceCounters* counters) const override {
    if (const PrimaryFrame* frame = primaryFrameOf(batch))
      return frame->intersectTile(*this, rays, hits, found, n, counters);
    for (int base = 0; base < n; base += 16)
      packet16(rays + base, hits + base, found + base, std::min(16, n - base), counters);
  }

  std::unique_ptr<FrameData> beginFrame(const FrameView& view) const override {
    return beginPrimaryFrame(scene_, prims_, primary_, view);
  }

  // Shadow rays of a tile: packets of 16 (the batch is light by light, so a packet's rays head
  // for one light), any-hit per lane, a lane leaving the packet once blocked.
  void occludedMany(const Ray* rays, bool* blocked, int n, TraceCounters* counters) const override {
    for (int base = 0; base < n; base += 16)
      shadow16(rays + base, blocked + base, std::min(16, n - base), counters);
  }

  std::string name() const override { return "thesis-bvh"; }

  const BvhStats& stats() const { return stats_; }

 private:
  bool closest(const Ray& ray, Hit& best, TraceCounters* counters) const {
    if (nodes_.empty()) return false;
    const RayPre p = prepare(ray);
    const simd::f4 tmin = simd::splat(ray.tMin);
    struct Entry {
      uint32_t code;
      float t;
    };
    Entry stack[kStackSize];
    int sp = 0;
    stack[sp++] = {0, ray.tMin};
    bool found = false;
    uint64_t boxTests = 0, objectTests = 0;
    while (sp > 0) {
      const Entry e = stack[--sp];
      if (e.t > best.t) continue;
      if (isLeaf(e.code)) {
        const uint32_t s0 = leafStart(e.code), s1 = s0 + leafCount(e.code);
        objectTests += s1 - s0;
        for (uint32_t k = s0; k < s1; ++k) {
          const SphereData& s = spheres_[k];
          const float t = intersectSphere(prims_.method, ray.org, ray.dir, s.center, s.radius,
                                          ray.tMin, best.t);
          if (t < best.t) {
            best = Hit{t, ids_[k]};
            found = true;
          }
        }
        continue;
      }
      const Node4& n = nodes_[e.code];
      alignas(16) float te[4];
      unsigned mask = slab(n, p, tmin, simd::splat(best.t), te);
      boxTests += 4;
      // Push the hit children far to near so the nearest is popped first.
      Entry hits[4];
      int nh = 0;
      while (mask) {
        const int i = __builtin_ctz(mask);
        mask &= mask - 1;
        Entry c{n.child[i], te[i]};
        int j = nh++;
        while (j > 0 && hits[j - 1].t < c.t) {  // keep hits sorted by decreasing t
          hits[j] = hits[j - 1];
          --j;
        }
        hits[j] = c;
      }
      for (int i = 0; i < nh; ++i) stack[sp++] = hits[i];
    }
    if (counters) {
      counters->boundTests += boxTests;
      counters->objectTests += objectTests;
    }
    return found;
  }

  void packet16(const Ray* r, Hit* hits, bool* found, int m, TraceCounters* counters) const {
    using namespace simd;
    alignas(64) float best[16];
    uint32_t obj[16];
    std::fill(obj, obj + 16, UINT32_MAX);
    const Lanes16 packet(r, m, best);
    uint64_t boxTests = 0, objectTests = 0;
    if (!nodes_.empty()) {
      struct Entry {
        uint32_t code;
        unsigned mask;
        float t;
      };
      Entry stack[kStackSize];
      int sp = 0;
      stack[sp++] = {0, m == 16 ? 0xFFFFu : (1u << m) - 1, -kInf};
      while (sp > 0) {
        Entry e = stack[--sp];
        const f16 B = load16(best);
        e.mask &= lessEqualMask(splat16(e.t), B);  // lanes that may still find a closer hit
        if (!e.mask) continue;
        if (isLeaf(e.code)) {
          const uint32_t s0 = leafStart(e.code), s1 = s0 + leafCount(e.code);
          objectTests += uint64_t(s1 - s0) * unsigned(__builtin_popcount(e.mask));
          for (uint32_t k = s0; k < s1; ++k) {
            const SphereData& s = spheres_[k];
            for (unsigned lanes = e.mask; lanes; lanes &= lanes - 1) {
              const int i = __builtin_ctz(lanes);
              const Ray& ray = r[i];
              const float t = intersectSphere(prims_.method, ray.org, ray.dir, s.center, s.radius,
                                              ray.tMin, best[i]);
              if (t < best[i]) {
                best[i] = t;
                obj[i] = ids_[k];
              }
            }
          }
          continue;
        }
        const Node4& n = nodes_[e.code];
        Entry kids[4];
        int nk = 0;
        for (int c = 0; c < 4 && n.child[c] != kEmpty; ++c) {
          f16 entry;
          const unsigned hit = packet.slab(n, c, B, entry) & e.mask;
          if (!hit) continue;
          Entry k{n.child[c], hit, minOf(hit, entry)};
          int j = nk++;
          while (j > 0 && kids[j - 1].t < k.t) {  // sorted by decreasing entry
            kids[j] = kids[j - 1];
            --j;
          }
          kids[j] = k;
        }
        boxTests += 4u * unsigned(__builtin_popcount(e.mask));
        for (int i = 0; i < nk; ++i) stack[sp++] = kids[i];
      }
    }
    if (counters) {
      counters->boundTests += boxTests;
      counters->objectTests += objectTests;
    }
    for (int i = 0; i < m; ++i) {
      Hit h{best[i], obj[i]};
      bool f = obj[i] != UINT32_MAX;
      f |= prims_.intersectPlanes(r[i], h, counters);
      found[i] = f;
      if (f) hits[i] = h;
    }
  }

  void shadow16(const Ray* r, bool* blocked, int m, TraceCounters* counters) const {
    using namespace simd;
    const unsigned all = m == 16 ? 0xFFFFu : (1u << m) - 1;
    unsigned done = 0;  // lanes found blocked
    uint64_t boxTests = 0, objectTests = 0;
    if (!nodes_.empty()) {
      alignas(64) float tmax[16];
      const Lanes16 packet(r, m, tmax);
      const f16 TMAX = load16(tmax);
      struct Entry {
        uint32_t code;
        unsigned mask;
      };
      Entry stack[kStackSize];
      int sp = 0;
      stack[sp++] = {0, all};
      while (sp > 0) {
        Entry e = stack[--sp];
        e.mask &= ~done;
        if (!e.mask) continue;
        if (isLeaf(e.code)) {
          const uint32_t s0 = leafStart(e.code), s1 = s0 + leafCount(e.code);
          for (uint32_t k = s0; k < s1; ++k) {
            if (!casts_[k]) continue;
            const SphereData& s = spheres_[k];
            for (unsigned lanes = e.mask & ~done; lanes; lanes &= lanes - 1) {
              const int i = __builtin_ctz(lanes);
              ++objectTests;
              if (intersectSphere(prims_.method, r[i].org, r[i].dir, s.center, s.radius,
                                  r[i].tMin, r[i].tMax) < kInf)
                done |= 1u << i;
            }
          }
          if ((done & all) == all) break;
          continue;
        }
        const Node4& n = nodes_[e.code];
        for (int c = 3; c >= 0; --c) {
          if (n.child[c] == kEmpty) continue;
          f16 entry;
          const unsigned hit = packet.slab(n, c, TMAX, entry) & e.mask;
          if (hit) stack[sp++] = {n.child[c], hit};
        }
        boxTests += 4u * unsigned(__builtin_popcount(e.mask));
      }
    }
    if (counters) {
      counters->boundTests += boxTests;
      counters->objectTests += objectTests;
    }
    for (int i = 0; i < m; ++i)
      blocked[i] = ((done >> i) & 1) != 0 || prims_.occludedByPlanes(r[i], counters);
  }

  // Any casting sphere in (tMin, tMax); `object` names it.
  bool anyHit(const Ray& ray, uint32_t& object, TraceCounters* counters) const {
    if (nodes_.empty()) return false;
    const RayPre p = prepare(ray);
    const simd::f4 tmin = simd::splat(ray.tMin), tmax = simd::splat(ray.tMax);
    uint32_t stack[kStackSize];
    int sp = 0;
    stack[sp++] = 0;
    uint64_t boxTests = 0, objectTests = 0;
    bool hit = false;
    while (sp > 0 && !hit) {
      const uint32_t code = stack[--sp];
      if (isLeaf(code)) {
        const uint32_t s0 = leafStart(code), s1 = s0 + leafCount(code);
        for (uint32_t k = s0; k < s1; ++k) {
          if (!casts_[k]) continue;
          ++objectTests;
          const SphereData& s = spheres_[k];
          if (intersectSphere(prims_.method, ray.org, ray.dir, s.center, s.radius, ray.tMin,
                              ray.tMax) < kInf) {
            object = ids_[k];
            hit = true;
            break;
          }
        }
        continue;
      }
      const Node4& n = nodes_[code];
      alignas(16) float te[4];
      unsigned mask = slab(n, p, tmin, tmax, te);
      boxTests += 4;
      // Near children first, so a blocker near the origin ends the search sooner (on 100k random
      // spheres most shadow rays are unblocked and the box-test count barely changes).
      uint32_t kids[4];
      float kt[4];
      int nk = 0;
      while (mask) {
        const int i = __builtin_ctz(mask);
        mask &= mask - 1;
        int j = nk++;
        while (j > 0 && kt[j - 1] < te[i]) {
          kids[j] = kids[j - 1];
          kt[j] = kt[j - 1];
          --j;
        }
        kids[j] = n.child[i];
        kt[j] = te[i];
      }
      for (int i = 0; i < nk; ++i) stack[sp++] = kids[i];
    }
    if (counters) {
      counters->boundTests += boxTests;
      counters->objectTests += objectTests;
    }
    return hit;
  }

  Primitives prims_;
  const Scene& scene_;
  PrimaryOptions primary_;
  std::vector<Node4> nodes_;
  std::vector<SphereData> spheres_;  // in leaf order
  std::vector<uint32_t> ids_;        // leaf order -> object id
  std::vector<uint8_t> casts_;       // leaf order -> casts shadows
  BvhStats stats_;
};

}  // namespace

std::unique_ptr<Backend> makeBvhBackend(const Scene& scene, const Config& config) {
  return std::make_unique<BvhBackend>(scene, config);
}

const BvhStats* bvhStatsOf(const Backend& backend) {
  const auto* b = dynamic_cast<const BvhBackend*>(&backend);
  return b ? &b->stats() : nullptr;
}

}  // namespace tt
