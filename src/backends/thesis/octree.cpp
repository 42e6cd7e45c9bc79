#include "backends/thesis/octree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "backends/common/primary_frame.h"
#include "backends/common/primitives.h"
#include "backends/thesis/hierarchy.h"
#include "core/bounds.h"
#include "core/error.h"

namespace tt {

namespace {

struct OctNode {
  Aabb cell;
  vec3 mid{0.0f};
  std::array<int32_t, 8> child{-1, -1, -1, -1, -1, -1, -1, -1};  // octant bits: x | y<<1 | z<<2
  uint32_t firstItem = 0, itemCount = 0;
  bool leaf = true;
};

// A per-ray mailbox: the last sphere tested in each of 16 slots.
struct Mailbox {
  std::array<uint32_t, 16> id;
  Mailbox() { id.fill(UINT32_MAX); }
  // True if `i` was already tested by this ray; otherwise records it.
  bool seen(uint32_t i) {
    uint32_t& slot = id[i & 15u];
    if (slot == i) return true;
    slot = i;
    return false;
  }
};

class OctreeBackend final : public StructureBackend {
 public:
  OctreeBackend(const Scene& scene, const Options& options)
      : StructureBackend(scene, options) {
    maxDepth_ = options.structure.octreeDepth;
    leafSize_ = options.structure.octreeLeaf;
    if (prims_.spheres.empty()) return;
    Aabb root;
    for (const SphereData& s : prims_.spheres) root.extend(sphereBox(s.center, s.radius));
    const vec3 e = root.extent();
    // Cells are grown by pad when spheres are assigned, so a hit point computed with rounding
    // error near a cell face is always in a cell that lists its sphere.
    pad_ = 1e-4f * std::max({e.x, e.y, e.z, 1e-3f});
    std::vector<uint32_t> all(prims_.spheres.size());
    for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    nodes_.push_back(OctNode{});
    build(0, root.padded(pad_), all, 1);
  }

  bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters) const override {
    return prims_.closestPlanesFirst(ray, hit, counters, [&](const Ray& cut, Hit& best, TraceCounters& local) {
      bool found = false;
      if (nodes_.empty()) return found;
      const RayBoxQuery q(cut);
      float t0, t1;
      ++local.boundTests;
      if (intersectBox(q, nodes_[0].cell, cut.tMin, cut.tMax, t0, t1)) {
        Mailbox mail;
        closest(0, t0, t1, cut, q, best, found, mail, local);
      }
      return found;
    });
  }

  bool occluded(const Ray& ray, TraceCounters* counters) const override {
    uint32_t object;
    return occluder(ray, object, counters);
  }

  // Any hit with early exit; names the blocking sphere (UINT32_MAX for a plane).
  bool occluder(const Ray& ray, uint32_t& object, TraceCounters* counters) const override {
    object = UINT32_MAX;
    bool hit = false;
    TraceCounters local;
    if (!nodes_.empty()) {
      const RayBoxQuery q(ray);
      float t0, t1;
      ++local.boundTests;
      if (intersectBox(q, nodes_[0].cell, ray.tMin, ray.tMax, t0, t1)) {
        Mailbox mail;
        hit = any(0, t0, t1, ray, q, mail, object, local);
      }
    }
    if (counters) counters->add(local);
    return hit || prims_.occludedByPlanes(ray, counters);
  }

  std::string name() const override { return "thesis (hierarchy octree)"; }

 private:
  void build(uint32_t ni, const Aabb& cell, const std::vector<uint32_t>& ids, int depth) {
    nodes_[ni].cell = cell;
    nodes_[ni].mid = cell.center();
    if (int(ids.size()) <= leafSize_ || depth >= maxDepth_) {
      nodes_[ni].firstItem = uint32_t(items_.size());
      nodes_[ni].itemCount = uint32_t(ids.size());
      items_.insert(items_.end(), ids.begin(), ids.end());
      return;
    }
    nodes_[ni].leaf = false;
    const vec3 mid = cell.center();
    for (int o = 0; o < 8; ++o) {
      Aabb c;
      c.lo = vec3((o & 1) ? mid.x : cell.lo.x, (o & 2) ? mid.y : cell.lo.y, (o & 4) ? mid.z : cell.lo.z);
      c.hi = vec3((o & 1) ? cell.hi.x : mid.x, (o & 2) ? cell.hi.y : mid.y, (o & 4) ? cell.hi.z : mid.z);
      const Aabb grown = c.padded(pad_);
      std::vector<uint32_t> in;
      for (uint32_t i : ids)
        if (sphereOverlapsBox(prims_.spheres[i].center, prims_.spheres[i].radius, grown)) in.push_back(i);
      if (in.empty()) continue;
      const uint32_t ci = uint32_t(nodes_.size());
      nodes_.push_back(OctNode{});
      nodes_[ni].child[o] = int32_t(ci);
      build(ci, c, in, depth + 1);
    }
  }

  // The ray's interval [a, b] inside node ni cut at the split planes it crosses: up to four
  // segments in ray order, each with the octant it lies in. Returns the segment count.
  int segments(const OctNode& n, float a, float b, const Ray& ray, const RayBoxQuery& q,
               std::array<float, 5>& bound, std::array<int, 4>& octant) const {
    std::array<float, 3> cross;
    int m = 0;
    for (int k = 0; k < 3; ++k) {
      const float t = (n.mid[k] - ray.org[k]) * q.invDir[k];  // ±inf or NaN when parallel
      if (t > a && t < b) cross[m++] = t;
    }
    if (m > 1 && cross[1] < cross[0]) std::swap(cross[0], cross[1]);  // sort up to three
    if (m > 2 && cross[2] < cross[1]) {
      std::swap(cross[1], cross[2]);
      if (cross[1] < cross[0]) std::swap(cross[0], cross[1]);
    }
    bound[0] = a;
    for (int k = 0; k < m; ++k) bound[k + 1] = cross[k];
    bound[m + 1] = b;
    int count = 0;
    for (int k = 0; k <= m; ++k) {
      const float sa = bound[k], sb = bound[k + 1];
      if (sb <= sa && m > 0) continue;  // a zero-length piece between coincident crossings
      const vec3 p = ray.org + (0.5f * (sa + sb)) * ray.dir;
      bound[count] = sa;
      octant[count] = (p.x >= n.mid.x ? 1 : 0) | (p.y >= n.mid.y ? 2 : 0) | (p.z >= n.mid.z ? 4 : 0);
      ++count;
      bound[count] = sb;
    }
    return count;
  }

  void closest(uint32_t ni, float a, float b, const Ray& ray, const RayBoxQuery& q, Hit& best,
               bool& found, Mailbox& mail, TraceCounters& c) const {
    const OctNode& n = nodes_[ni];
    if (n.leaf) {
      for (uint32_t k = 0; k < n.itemCount; ++k) {
        const uint32_t i = items_[n.firstItem + k];
        if (mail.seen(i)) continue;
        ++c.objectTests;
        closestSphereTest(prims_, i, ray, best, found);
      }
      return;
    }
    std::array<float, 5> bound;
    std::array<int, 4> octant;
    const int count = segments(n, a, b, ray, q, bound, octant);
    for (int k = 0; k < count; ++k) {
      if (best.t < bound[k]) return;  // every later child starts beyond the closest hit
      const int32_t child = n.child[octant[k]];
      if (child < 0) continue;
      ++c.boundTests;
      closest(uint32_t(child), bound[k], bound[k + 1], ray, q, best, found, mail, c);
    }
  }

  bool any(uint32_t ni, float a, float b, const Ray& ray, const RayBoxQuery& q, Mailbox& mail,
           uint32_t& object, TraceCounters& c) const {
    const OctNode& n = nodes_[ni];
    if (n.leaf) {
      for (uint32_t k = 0; k < n.itemCount; ++k) {
        const uint32_t i = items_[n.firstItem + k];
        if (!prims_.casts[i] || mail.seen(i)) continue;
        ++c.objectTests;
        const SphereData& s = prims_.spheres[i];
        if (prims_.hitSphere(i, s, ray, ray.tMin, ray.tMax) < kInf) {
          object = i;
          return true;
        }
      }
      return false;
    }
    std::array<float, 5> bound;
    std::array<int, 4> octant;
    const int count = segments(n, a, b, ray, q, bound, octant);
    for (int k = 0; k < count; ++k) {
      const int32_t child = n.child[octant[k]];
      if (child < 0) continue;
      ++c.boundTests;
      if (any(uint32_t(child), bound[k], bound[k + 1], ray, q, mail, object, c)) return true;
    }
    return false;
  }

  int maxDepth_ = 3;
  int leafSize_ = 4;
  float pad_ = 0.0f;
  std::vector<OctNode> nodes_;   // nodes_[0] is the root
  std::vector<uint32_t> items_;  // leaf sphere lists
};

}  // namespace

std::unique_ptr<Backend> makeOctreeBackend(const Scene& scene, const Options& options) {
  return std::make_unique<OctreeBackend>(scene, options);
}

}  // namespace tt
