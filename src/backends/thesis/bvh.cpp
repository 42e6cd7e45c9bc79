// The BVH backend and its traversals: closest hit, any hit, and 16-lane packets of both (the
// build is in bvh_build.cpp).
#include "backends/thesis/bvh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "backends/common/primary_frame.h"
#include "backends/common/primitives.h"
#include "backends/common/simd.h"
#include "backends/thesis/bvh_build.h"
#include "backends/thesis/lanes16.h"
#include "core/bounds.h"

namespace tt {

namespace {

using bvh::isLeaf;
using bvh::kEmpty;
using bvh::leafCount;
using bvh::leafStart;
using bvh::Node4;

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

// kHighFirst[m]: the set bits of a 4-bit mask, highest first (then zeros): the children a walk
// pushes without a branch per child (three stores always, the stack pointer moved by the count;
// the slots past it are overwritten later).
struct HighFirstTable {
  uint8_t v[16][4];
  constexpr HighFirstTable() : v{} {
    for (int m = 0; m < 16; ++m) {
      int j = 0;
      for (int c = 3; c >= 0; --c)
        if (m >> c & 1) v[m][j++] = uint8_t(c);
    }
  }
  constexpr const uint8_t* operator[](unsigned m) const { return v[m]; }
};
inline constexpr HighFirstTable kHighFirst{};

inline void addTests(TraceCounters* counters, uint64_t boxTests, uint64_t objectTests) {
  if (counters) counters->add({objectTests, boxTests});
}

// Asks for both cache lines of the node a child code names (nothing for a leaf): pushed children
// are fetched while the nearer ones are traversed (at 1M spheres the node loads were over half of
// the packet traversal's time). A hint only: the traversal and its answers are unchanged.
inline void prefetchNode(const bvh::Array<Node4>& nodes, uint32_t code) {
  if (isLeaf(code)) return;
  const char* p = reinterpret_cast<const char*>(&nodes[code]);
  __builtin_prefetch(p);
  __builtin_prefetch(p + 64);
}

// Adds `e` to the n children in `sorted`, kept by decreasing entry distance t: pushed in that
// order, the nearest child is popped first.
template <class Entry>
inline void insertFarToNear(Entry* sorted, int& n, const Entry& e) {
  int j = n++;
  while (j > 0 && sorted[j - 1].t < e.t) {
    sorted[j] = sorted[j - 1];
    --j;
  }
  sorted[j] = e;
}

class BvhBackend final : public StructureBackend {
 public:
  BvhBackend(const Scene& scene, const Options& options) : StructureBackend(scene, options) {
    const auto t0 = std::chrono::steady_clock::now();
    bvh::Tree tree = bvh::buildTree(prims_.spheres);
    // At most 3 entries pushed a level, and anyHitFrom's three stores always reach sp + 2.
    if (3 * tree.depth + 4 > kStackSize)
      throw std::runtime_error("bvh: tree too deep for the traversal stack");
    nodes_ = std::move(tree.nodes);
    stats_.depth = tree.depth;
    stats_.leaves = tree.leaves;
    ids_ = std::move(tree.order);
    spheres_.resize(ids_.size());
    casts_.resize(ids_.size());
    bvh::gather(ids_, prims_.spheres.data(), spheres_.data());
    bvh::gather(ids_, prims_.casts.data(), casts_.data());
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
  // children ordered by their nearest entry; per-lane origins). A leaf's sphere and then the planes
  // are tested on all lanes at once (lanes16.h: the scalar tests' operations, so the same hits).
  // (A primary tile under a per-frame option goes through the frame's structures.)
  void intersectBatch(const Ray* rays, Hit* hits, bool* found, int n,
                      TraceCounters* counters) const override {
    for (int base = 0; base < n; base += 16)
      packet16(rays + base, hits + base, found + base, std::min(16, n - base), counters);
  }

  // Shadow rays of a tile: packets of 16 (the batch is light by light, so a packet's rays head
  // for one light), any-hit per lane, a lane leaving the packet once blocked.
  void occludedMany(const Ray* rays, bool* blocked, int n, TraceCounters* counters) const override {
    for (int base = 0; base < n; base += 16)
      shadow16(rays + base, blocked + base, std::min(16, n - base), counters);
  }

  // A primary tile under §3.1: the same packets, the leaves' spheres tested on the frame's terms
  // (primary_frame.h, by object id; they hold for rays from the eye). The hits are those of the
  // per-ray tests, bit for bit. A packet whose rays do not all start at the eye is the tree's own
  // (the check on its lanes: ray by ray it was 7% of scene 1's instructions under §3.1, callgrind).
  // Under §5.3 alone the packets are the tree's own: no primary ray reaches the leaf of a sphere
  // outside the view, so testing culling's flags per leaf sphere removed no work.
  bool primaryPackets(const PrimaryFrame& frame, const Ray* rays, Hit* hits, bool* found, int n,
                      TraceCounters* counters) const override {
    if (frame.terms().empty()) {
      intersectBatch(rays, hits, found, n, counters);
      return true;
    }
    for (int base = 0; base < n; base += 16)
      packet16(rays + base, hits + base, found + base, std::min(16, n - base), counters,
               frame.terms().data(), &frame.view().eye);
    return true;
  }

  bool hasPrimaryPackets() const override { return true; }

  std::string name() const override { return "thesis-bvh"; }

  const BvhStats& stats() const { return stats_; }

 private:
  bool closest(const Ray& ray, Hit& best, TraceCounters* counters) const {
    if (nodes_.empty()) return false;
    uint64_t boxTests = 0, objectTests = 0;
    const bool found = closestFrom(ray, 0, best, boxTests, objectTests);
    addTests(counters, boxTests, objectTests);
    return found;
  }

  // The closest hit below the node (or leaf) `root` nearer than best.t, into best.
  bool closestFrom(const Ray& ray, uint32_t root, Hit& best, uint64_t& boxTests,
                   uint64_t& objectTests) const {
    const RayPre p = prepare(ray);
    const simd::f4 tmin = simd::splat(ray.tMin);
    struct Entry {
      uint32_t code;
      float t;
    };
    Entry stack[kStackSize];
    int sp = 0;
    bool found = false;
    uint32_t code = root;  // the node in hand: its nearest hit child goes on without the stack
    for (;;) {
      bool next = false;  // take the next entry from the stack
      if (isLeaf(code)) {
        const uint32_t s0 = leafStart(code), s1 = s0 + leafCount(code);
        objectTests += s1 - s0;
        for (uint32_t k = s0; k < s1; ++k) {
          const SphereData& s = spheres_[k];
          const float t = prims_.hitSphere(ids_[k], s, ray, ray.tMin, best.t);
          if (t < best.t) {
            best = Hit{t, ids_[k]};
            found = true;
          }
        }
        next = true;
      } else {
        const Node4& n = nodes_[code];
        alignas(16) float te[4];
        unsigned mask = slab(n, p, tmin, simd::splat(best.t), te);
        boxTests += 4;
        // The nearest hit child in hand, the others pushed in the node's order (no sort).
        next = mask == 0;
        if (mask) {
          int near = __builtin_ctz(mask);
          for (unsigned m = mask & (mask - 1); m; m &= m - 1) {
            const int i = __builtin_ctz(m);
            near = te[i] < te[near] ? i : near;
          }
          for (unsigned m = mask & ~(1u << near); m; m &= m - 1) {
            const int i = __builtin_ctz(m);
            stack[sp++] = Entry{n.child[i], te[i]};
          }
          code = n.child[near];
        }
      }
      while (next) {  // the nearest pushed entry still nearer than the best hit
        if (sp == 0) return found;
        const Entry e = stack[--sp];
        if (e.t > best.t) continue;
        code = e.code;
        next = false;
      }
    }
  }

  // A leaf sphere is tested lane by lane (the same function, so the same answers) when this few
  // lanes want it: one 16-lane test pays a full-width sqrt and division (incoherent packets of
  // big scenes reach leaves with a lane or two).
  static constexpr int kScalarLanes = 2;
  // An inner node reached by this few lanes is traversed ray by ray from there.
  static constexpr int kThinLanes = 4;

  // The leaf's spheres against the lanes in `mask`, one sphere on all lanes at a time (a precise
  // sphere lane by lane, in double), keeping each lane's closest hit in best/obj.
  void leafClosest(const Lanes16& L, const Ray* r, uint32_t code, unsigned mask, float* best,
                   uint32_t* obj, const SphereTerms* terms) const {
    using namespace simd;
    const uint32_t s0 = leafStart(code), s1 = s0 + leafCount(code);
    for (uint32_t k = s0; k < s1; ++k) {
      const SphereData& s = spheres_[k];
      if (__builtin_popcount(mask) <= kScalarLanes || prims_.isPrecise(ids_[k])) {
        for (unsigned lanes = mask; lanes; lanes &= lanes - 1) {
          const int i = __builtin_ctz(lanes);
          const float t = prims_.hitSphere(ids_[k], s, r[i], r[i].tMin, best[i]);
          if (t < best[i]) best[i] = t, obj[i] = ids_[k];
        }
        continue;
      }
      const f16 B = load16(best);
      const f16 t = terms ? lanes::sphereT(prims_.method, L, terms[ids_[k]], L.tmin, B)
                          : lanes::sphereT(prims_.method, L, s.center, s.radius, L.tmin, B);
      unsigned closer = lessMask(t, B) & mask;
      if (!closer) continue;
      store16(best, select(closer, t, B));
      for (; closer; closer &= closer - 1) obj[__builtin_ctz(closer)] = ids_[k];
    }
  }

  // The planes' closest hits below best (as intersectPlanes after the spheres), then the answers.
  void finishClosest(const Lanes16& L, int m, float* best, uint32_t* obj, Hit* hits, bool* found,
                     TraceCounters* counters) const {
    using namespace simd;
    const uint32_t base = uint32_t(prims_.spheres.size());
    for (uint32_t p = 0; p < prims_.planes.size(); ++p) {
      const f16 B = load16(best);
      const f16 t = lanes::planeT(L, prims_.planes[p].point, prims_.planes[p].normal, L.tmin, B);
      unsigned closer = lessMask(t, B);
      if (!closer) continue;
      store16(best, select(closer, t, B));
      for (; closer; closer &= closer - 1) obj[__builtin_ctz(closer)] = base + p;
    }
    if (counters) counters->objectTests += uint64_t(m) * prims_.planes.size();
    for (int i = 0; i < m; ++i) {
      found[i] = obj[i] != UINT32_MAX;
      if (found[i]) hits[i] = Hit{best[i], obj[i]};
    }
  }

  // With terms (§3.1's, for rays from `eye`) when every ray of the packet starts at eye.
  void packet16(const Ray* r, Hit* hits, bool* found, int m, TraceCounters* counters,
                const SphereTerms* terms = nullptr, const vec3* eye = nullptr) const {
    alignas(64) float best[16];
    uint32_t obj[16];
    std::fill(obj, obj + 16, UINT32_MAX);
    const Lanes16 packet(r, m, best);
    if (terms && !packet.allFrom(*eye)) terms = nullptr;
    if (!nodes_.empty()) {
      if (packet.sameSigns)
        closest16<true>(packet, r, m, best, obj, counters, terms);
      else
        closest16<false>(packet, r, m, best, obj, counters, terms);
    }
    finishClosest(packet, m, best, obj, hits, found, counters);
  }

  template <bool kSameSigns>
  void closest16(const Lanes16& packet, const Ray* r, int m, float* best, uint32_t* obj,
                 TraceCounters* counters, const SphereTerms* terms) const {
    using namespace simd;
    uint64_t boxTests = 0, objectTests = 0;
    struct Entry {
      uint32_t code;
      unsigned mask;
      float t;
    };
    Entry stack[kStackSize];
    int sp = 0;
    Entry e{0, m == 16 ? 0xFFFFu : (1u << m) - 1, -kInf};  // the node in hand
    for (;;) {
      const f16 B = load16(best);
      e.mask &= lessEqualMask(splat16(e.t), B);  // lanes that may still find a closer hit
      bool pop = true;                           // take the next entry from the stack
      if (!e.mask) {
      } else if (isLeaf(e.code)) {
        objectTests += uint64_t(leafCount(e.code)) * unsigned(__builtin_popcount(e.mask));
        leafClosest(packet, r, e.code, e.mask, best, obj, terms);
      } else if (__builtin_popcount(e.mask) <= kThinLanes) {
        // A thin packet: ray by ray from here. The per-ray test needs no frame terms for the
        // same hits (the terms are its own arithmetic).
        for (unsigned lanes = e.mask; lanes; lanes &= lanes - 1) {
          const int i = __builtin_ctz(lanes);
          Hit h{best[i], obj[i]};
          if (closestFrom(r[i], e.code, h, boxTests, objectTests)) best[i] = h.t, obj[i] = h.object;
        }
      } else {
        const Node4& n = nodes_[e.code];
        Entry kids[4];
        int nk = 0;
        for (int c = 0; c < 4 && n.child[c] != kEmpty; ++c) {
          f16 entry;
          const unsigned hit = packet.template slab<kSameSigns>(n, c, B, entry) & e.mask;
          if (!hit) continue;
          insertFarToNear(kids, nk, Entry{n.child[c], hit, minOf(hit, entry)});
        }
        boxTests += 4u * unsigned(__builtin_popcount(e.mask));
        for (int i = 0; i < nk - 1; ++i) {  // far to near; the nearest stays in hand
          prefetchNode(nodes_, kids[i].code);
          stack[sp++] = kids[i];
        }
        if (nk > 0) e = kids[nk - 1], pop = false;
      }
      if (pop) {
        if (sp == 0) break;
        e = stack[--sp];
      }
    }
    addTests(counters, boxTests, objectTests);
  }

  // The lanes in `mask` that a casting sphere of the leaf blocks (a precise sphere lane by lane).
  unsigned leafBlocked(const Lanes16& L, const Ray* r, uint32_t code, unsigned mask,
                       const simd::f16& tmax, uint64_t& objectTests) const {
    const uint32_t s0 = leafStart(code), s1 = s0 + leafCount(code);
    unsigned hit = 0;
    for (uint32_t k = s0; k < s1 && mask & ~hit; ++k) {
      if (!casts_[k]) continue;
      const SphereData& s = spheres_[k];
      const unsigned open = mask & ~hit;
      objectTests += unsigned(__builtin_popcount(open));
      if (__builtin_popcount(open) <= kScalarLanes || prims_.isPrecise(ids_[k])) {
        for (unsigned lanes = open; lanes; lanes &= lanes - 1) {
          const int i = __builtin_ctz(lanes);
          if (prims_.hitSphere(ids_[k], s, r[i], r[i].tMin, r[i].tMax) < kInf) hit |= 1u << i;
        }
        continue;
      }
      hit |= lanes::sphereHits(prims_.method, L, s.center, s.radius, L.tmin, tmax) & open;
    }
    return hit;
  }

  // The lanes of `all` a casting sphere blocks: any-hit traversal, a lane leaving once blocked.
  // Children are visited in the node's order, not sorted nearest entry first: the sort's
  // reductions and branches cost more than the blockers it found sooner (callgrind, the 1e5
  // cube at 320x240: 12% fewer instructions, 19% fewer mispredicted branches, 3% fewer L1
  // misses unsorted, box tests +1%). A packet thinned to kThinLanes lanes goes on ray by ray
  // from its node (a 16-lane slab test for a few lanes costs about eight 4-wide ones). The
  // blocked lanes are the same in any order: any casting sphere in (tMin, tMax) blocks.
  template <bool kSameSigns>
  unsigned blocked16(const Lanes16& packet, const Ray* r, unsigned all, const simd::f16& TMAX,
                     uint64_t& boxTests, uint64_t& objectTests) const {
    unsigned done = 0;
    struct Entry {
      uint32_t code;
      unsigned mask;
    };
    Entry stack[kStackSize];
    int sp = 0;
    Entry e{0, all};  // the node in hand
    for (;;) {
      e.mask &= ~done;
      bool pop = true;  // take the next entry from the stack
      if (!e.mask) {
      } else if (isLeaf(e.code)) {
        done |= leafBlocked(packet, r, e.code, e.mask, TMAX, objectTests);
        if (done == all) break;
      } else if (__builtin_popcount(e.mask) <= kThinLanes) {
        for (unsigned lanes = e.mask; lanes; lanes &= lanes - 1) {
          const int i = __builtin_ctz(lanes);
          uint32_t object;
          if (anyHitFrom(r[i], e.code, object, boxTests, objectTests)) done |= 1u << i;
        }
        if (done == all) break;
      } else {
        const Node4& n = nodes_[e.code];
        Entry kids[4];
        int nk = 0;
        for (int c = 0; c < 4; ++c) {
          if (n.child[c] == kEmpty) continue;
          simd::f16 entry;
          const unsigned hit = packet.template slab<kSameSigns>(n, c, TMAX, entry) & e.mask;
          if (hit) kids[nk++] = Entry{n.child[c], hit};  // in the node's order
        }
        boxTests += 4u * unsigned(__builtin_popcount(e.mask));
        for (int i = nk - 1; i > 0; --i) {  // the first child stays in hand
          prefetchNode(nodes_, kids[i].code);
          stack[sp++] = kids[i];
        }
        if (nk > 0) e = kids[0], pop = false;
      }
      if (pop) {
        if (sp == 0) break;
        e = stack[--sp];
      }
    }
    return done;
  }

  void shadow16(const Ray* r, bool* blocked, int m, TraceCounters* counters) const {
    using namespace simd;
    const unsigned all = m == 16 ? 0xFFFFu : (1u << m) - 1;
    unsigned done = 0;  // lanes found blocked
    uint64_t boxTests = 0, objectTests = 0;
    alignas(64) float tmax[16];
    const Lanes16 packet(r, m, tmax);
    const f16 TMAX = load16(tmax);
    if (!nodes_.empty()) {
      if (packet.sameSigns)
        done = blocked16<true>(packet, r, all, TMAX, boxTests, objectTests);
      else
        done = blocked16<false>(packet, r, all, TMAX, boxTests, objectTests);
    }
    // The casting planes, in order, for the lanes still open (occludedByPlanes per lane).
    const uint32_t base = uint32_t(prims_.spheres.size());
    for (uint32_t p = 0; p < prims_.planes.size() && done != all; ++p) {
      if (!prims_.casts[base + p]) continue;
      objectTests += unsigned(__builtin_popcount(all & ~done));
      const f16 t =
          lanes::planeT(packet, prims_.planes[p].point, prims_.planes[p].normal, packet.tmin, TMAX);
      done |= lessMask(t, splat16(kInf)) & all;
    }
    addTests(counters, boxTests, objectTests);
    for (int i = 0; i < m; ++i) blocked[i] = ((done >> i) & 1) != 0;
  }

  // Any casting sphere in (tMin, tMax); `object` names it.
  bool anyHit(const Ray& ray, uint32_t& object, TraceCounters* counters) const {
    if (nodes_.empty()) return false;
    uint64_t boxTests = 0, objectTests = 0;
    const bool hit = anyHitFrom(ray, 0, object, boxTests, objectTests);
    addTests(counters, boxTests, objectTests);
    return hit;
  }

  // The same below the node (or leaf) `root`.
  bool anyHitFrom(const Ray& ray, uint32_t root, uint32_t& object, uint64_t& boxTests,
                  uint64_t& objectTests) const {
    const RayPre p = prepare(ray);
    const simd::f4 tmin = simd::splat(ray.tMin), tmax = simd::splat(ray.tMax);
    uint32_t stack[kStackSize];
    int sp = 0;
    uint32_t code = root;  // the node in hand: its nearest hit child goes on without the stack
    for (;;) {
      if (isLeaf(code)) {
        const uint32_t s0 = leafStart(code), s1 = s0 + leafCount(code);
        for (uint32_t k = s0; k < s1; ++k) {
          if (!casts_[k]) continue;
          ++objectTests;
          if (prims_.hitSphere(ids_[k], spheres_[k], ray, ray.tMin, ray.tMax) < kInf) {
            object = ids_[k];
            return true;
          }
        }
        if (sp == 0) return false;
        code = stack[--sp];
        continue;
      }
      const Node4& n = nodes_[code];
      alignas(16) float te[4];
      unsigned mask = slab(n, p, tmin, tmax, te);
      boxTests += 4;
      if (!mask) {
        if (sp == 0) return false;
        code = stack[--sp];
        continue;
      }
      // The hit children in the node's order, the first in hand (any blocker answers; sorting
      // them nearest first mispredicted more than it saved: see blocked16), the others pushed
      // last first (kHighFirst: no branch per child; 13% fewer mispredicted branches on the cube).
      const unsigned rest = mask & (mask - 1);
      const uint8_t* push = kHighFirst[rest];
      stack[sp] = n.child[push[0]], stack[sp + 1] = n.child[push[1]];
      stack[sp + 2] = n.child[push[2]];
      sp += __builtin_popcount(rest);
      code = n.child[__builtin_ctz(mask)];
    }
  }

  bvh::Array<Node4> nodes_;
  bvh::Array<SphereData> spheres_;  // in leaf order
  bvh::Array<uint32_t> ids_;        // leaf order -> object id
  bvh::Array<uint8_t> casts_;       // leaf order -> casts shadows
  BvhStats stats_;
};

}  // namespace

std::unique_ptr<Backend> makeBvhBackend(const Scene& scene, const Options& options) {
  return std::make_unique<BvhBackend>(scene, options);
}

const BvhStats* bvhStatsOf(const Backend& backend) {
  const auto* b = dynamic_cast<const BvhBackend*>(&backend);
  return b ? &b->stats() : nullptr;
}

}  // namespace tt
