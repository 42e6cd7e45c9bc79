#include "backends/thesis/hierarchy.h"

#include "backends/common/primary_frame.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/bounds.h"
#include "core/error.h"

namespace tt {

namespace {

// A node while building: a pointer tree, flattened afterwards.
struct BuildNode {
  bool bounded = true;
  BoundKind kind = BoundKind::Aabb;
  std::vector<uint32_t> spheres;    // tested at this node
  std::vector<BuildNode> children;  // bounded sub-nodes
};

// Flattened node: children are contiguous in nodes_, sphere ids contiguous in items_.
struct Node {
  Aabb box;           // when kind == Aabb
  BoundSphere bsphere;  // when kind == Sphere
  BoundKind kind = BoundKind::Aabb;
  bool bounded = true;    // the root is not
  bool anyCaster = false;  // some sphere below casts shadows: occluded() may skip the node
  uint32_t firstChild = 0, childCount = 0;
  uint32_t firstItem = 0, itemCount = 0;
};

void collectSpheres(const BuildNode& n, std::vector<uint32_t>& out) {
  out.insert(out.end(), n.spheres.begin(), n.spheres.end());
  for (const BuildNode& c : n.children) collectSpheres(c, out);
}

Aabb boxOf(const std::vector<SphereData>& spheres, const std::vector<uint32_t>& ids) {
  Aabb b;
  for (uint32_t i : ids) b.extend(sphereBox(spheres[i].center, spheres[i].radius));
  return b;
}

// Smallest of two candidate centres (box centre, mean centre); radius to the farthest surface.
BoundSphere sphereOf(const std::vector<SphereData>& spheres, const std::vector<uint32_t>& ids) {
  Aabb box;
  vec3 mean(0.0f);
  for (uint32_t i : ids) {
    box.extend(spheres[i].center - vec3(spheres[i].radius));
    box.extend(spheres[i].center + vec3(spheres[i].radius));
    mean += spheres[i].center;
  }
  mean /= float(ids.size());
  BoundSphere best;
  best.radius = kInf;
  for (const vec3& c : {box.center(), mean}) {
    float r = 0.0f;
    for (uint32_t i : ids) r = std::max(r, glm::length(spheres[i].center - c) + spheres[i].radius);
    if (r < best.radius) best = BoundSphere{c, r};
  }
  best.radius = padRadius(best.center, best.radius);
  return best;
}

BuildNode fromGroup(const Scene& scene, uint32_t g) {
  const Group& group = scene.groups[g];
  BuildNode n;
  n.kind = group.bound;
  n.spheres = group.spheres;
  for (uint32_t c : group.groups) {
    BuildNode child = fromGroup(scene, c);
    std::vector<uint32_t> below;
    collectSpheres(child, below);
    if (!below.empty()) n.children.push_back(std::move(child));  // an empty group bounds nothing
  }
  return n;
}

// Top-down median split (see hierarchy.h).
BuildNode splitMedian(const std::vector<SphereData>& spheres, std::vector<uint32_t> ids,
                      BoundKind kind, size_t leaf) {
  BuildNode n;
  n.kind = kind;
  if (ids.size() <= leaf) {
    n.spheres = std::move(ids);
    return n;
  }
  Aabb centres;
  for (uint32_t i : ids) centres.extend(spheres[i].center);
  const vec3 e = centres.extent();
  const int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
  const size_t mid = ids.size() / 2;
  std::nth_element(ids.begin(), ids.begin() + mid, ids.end(), [&](uint32_t a, uint32_t b) {
    const float ca = spheres[a].center[axis], cb = spheres[b].center[axis];
    return ca < cb || (ca == cb && a < b);
  });
  std::vector<uint32_t> left(ids.begin(), ids.begin() + mid), right(ids.begin() + mid, ids.end());
  n.children.push_back(splitMedian(spheres, std::move(left), kind, leaf));
  n.children.push_back(splitMedian(spheres, std::move(right), kind, leaf));
  return n;
}

class HierarchyBackend final : public StructureBackend {
 public:
  HierarchyBackend(const Scene& scene, const Options& options, std::string_view type)
      : StructureBackend(scene, options), type_(type) {
    BuildNode root;
    root.bounded = false;
    if (type == "scene") {
      std::vector<uint8_t> inGroup(scene.spheres.size(), 0);
      for (const Group& g : scene.groups)
        for (uint32_t s : g.spheres) inGroup.at(s) = 1;
      for (uint32_t i = 0; i < scene.spheres.size(); ++i)
        if (!inGroup[i]) root.spheres.push_back(i);
      for (uint32_t g : scene.rootGroups) {
        BuildNode child = fromGroup(scene, g);
        std::vector<uint32_t> below;
        collectSpheres(child, below);
        if (!below.empty()) root.children.push_back(std::move(child));
      }
    } else if (type == "spheres" || type == "aabb") {
      const int leaf = options.structure.leaf;
      std::vector<uint32_t> all(scene.spheres.size());
      for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
      if (!all.empty())
        root.children.push_back(splitMedian(prims_.spheres, std::move(all),
                                            type == "spheres" ? BoundKind::Sphere : BoundKind::Aabb,
                                            size_t(leaf)));
    } else {
      throw InputError("hierarchy.type: expected scene, spheres or aabb here, got '" +
                       std::string(type) + "'");
    }
    nodes_.resize(1);
    flatten(root, 0);
  }

  bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters) const override {
    return prims_.closestPlanesFirst(ray, hit, counters, [&](const Ray& cut, Hit& best, TraceCounters& local) {
      bool found = false;
      closest(0, cut, RayBoxQuery(cut), best, found, local);
      return found;
    });
  }

  bool occluded(const Ray& ray, TraceCounters* counters) const override {
    uint32_t object;
    return occluder(ray, object, counters);
  }

  // Any hit with early exit; names the blocking sphere (UINT32_MAX for a plane).
  bool occluder(const Ray& ray, uint32_t& object, TraceCounters* counters) const override {
    const RayBoxQuery q(ray);
    TraceCounters local;
    object = UINT32_MAX;
    const bool hit = any(0, ray, q, object, local);
    if (counters) counters->add(local);
    return hit || prims_.occludedByPlanes(ray, counters);
  }

  std::string name() const override { return "thesis (hierarchy " + type_ + ")"; }

 private:
  uint32_t flatten(const BuildNode& b, uint32_t slot) {
    std::vector<uint32_t> all;
    collectSpheres(b, all);
    Node n;
    n.bounded = b.bounded;
    n.kind = b.kind;
    if (b.bounded && !all.empty()) {
      if (b.kind == BoundKind::Aabb) n.box = boxOf(prims_.spheres, all);
      else n.bsphere = sphereOf(prims_.spheres, all);
    }
    for (uint32_t i : all) n.anyCaster = n.anyCaster || prims_.casts[i];
    n.firstItem = uint32_t(items_.size());
    n.itemCount = uint32_t(b.spheres.size());
    items_.insert(items_.end(), b.spheres.begin(), b.spheres.end());
    n.firstChild = uint32_t(nodes_.size());
    n.childCount = uint32_t(b.children.size());
    nodes_.resize(nodes_.size() + b.children.size());
    nodes_[slot] = n;
    for (uint32_t k = 0; k < n.childCount; ++k) flatten(b.children[k], n.firstChild + k);
    return slot;
  }

  // The bound test of a node: one boundTests count. An empty group is never entered.
  bool enter(const Node& n, const Ray& ray, const RayBoxQuery& q, float tMax, float& tEnter,
             TraceCounters& c) const {
    ++c.boundTests;
    if (n.kind == BoundKind::Aabb) {
      float tExit;
      return intersectBox(q, n.box, ray.tMin, tMax, tEnter, tExit);
    }
    return intersectBoundSphere(ray, n.bsphere, ray.tMin, tMax, tEnter);
  }

  void closest(uint32_t ni, const Ray& ray, const RayBoxQuery& q, Hit& best, bool& found,
               TraceCounters& c) const {
    const Node& n = nodes_[ni];
    for (uint32_t k = 0; k < n.itemCount; ++k) closestSphereTest(prims_, items_[n.firstItem + k], ray, best, found);
    c.objectTests += n.itemCount;
    constexpr uint32_t kOrdered = 16;  // wider nodes are visited in file order
    if (n.childCount <= kOrdered) {
      std::pair<float, uint32_t> order[kOrdered];
      uint32_t m = 0;
      for (uint32_t k = 0; k < n.childCount; ++k) {
        float te;
        if (enter(nodes_[n.firstChild + k], ray, q, best.t, te, c)) order[m++] = {te, n.firstChild + k};
      }
      for (uint32_t k = 1; k < m; ++k)  // insertion sort: a handful of children
        for (uint32_t j = k; j > 0 && order[j].first < order[j - 1].first; --j) std::swap(order[j], order[j - 1]);
      for (uint32_t k = 0; k < m; ++k) {
        if (order[k].first > best.t) break;  // entered beyond the closest hit (ties still tested)
        closest(order[k].second, ray, q, best, found, c);
      }
    } else {
      for (uint32_t k = 0; k < n.childCount; ++k) {
        float te;
        if (enter(nodes_[n.firstChild + k], ray, q, best.t, te, c)) closest(n.firstChild + k, ray, q, best, found, c);
      }
    }
  }

  bool any(uint32_t ni, const Ray& ray, const RayBoxQuery& q, uint32_t& object, TraceCounters& c) const {
    const Node& n = nodes_[ni];
    for (uint32_t k = 0; k < n.itemCount; ++k) {
      const uint32_t i = items_[n.firstItem + k];
      if (!prims_.casts[i]) continue;
      ++c.objectTests;
      const SphereData& s = prims_.spheres[i];
      if (prims_.hitSphere(i, s, ray, ray.tMin, ray.tMax) < kInf) {
        object = i;
        return true;
      }
    }
    for (uint32_t k = 0; k < n.childCount; ++k) {
      const Node& child = nodes_[n.firstChild + k];
      if (!child.anyCaster) continue;  // nothing below can shadow: not even its bound is tested
      float te;
      if (enter(child, ray, q, ray.tMax, te, c) && any(n.firstChild + k, ray, q, object, c)) return true;
    }
    return false;
  }

  std::string type_;
  std::vector<Node> nodes_;      // nodes_[0] is the unbounded root
  std::vector<uint32_t> items_;  // sphere ids, per node contiguous
};

}  // namespace

std::unique_ptr<Backend> makeHierarchyBackend(const Scene& scene, const Options& options,
                                              std::string_view type) {
  return std::make_unique<HierarchyBackend>(scene, options, type);
}

}  // namespace tt
