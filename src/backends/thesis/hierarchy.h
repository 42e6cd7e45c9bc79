// Bounding-volume hierarchies of the hand-written backend (thesis §5.1), selected by
// hierarchy.type:
//   scene    the authored <group bound="sphere|aabb"> tree of the scene file, each group bounded
//            as the file says; spheres in no group are tested flat, beside the root groups.
//   spheres  a tree built from the flat sphere list with a bounding sphere per node;
//   aabb     the same tree with an axis-aligned box per node.
// Build rule for spheres/aabb: top-down median split. A node's spheres are split at the median
// centre along the longest axis of their centres' extent until a node holds at most
// hierarchy.leaf spheres (default 4); one bounded top node encloses the whole tree. A bounding
// sphere is centred on the box centre of its spheres (or their mean centre, whichever gives the
// smaller radius); its radius reaches the farthest sphere surface.
// Traversal: depth first; at each node its spheres are tested, then every child's bound
// (one boundTests count each), and the children whose bound the ray enters before the current
// closest hit are visited nearest entry first. Planes are tested beside, first: the nearest
// plane hit bounds the sphere traversal (a sphere at exactly that t still wins, as in the flat
// loop). occluded() tests spheres first, so it can name the blocking sphere (shadow caching).
// The result is exactly the flat backend's: the closest t, ties to the lowest object id.
#pragma once

#include <cmath>
#include <memory>
#include <string_view>

#include "backends/backend.h"
#include "backends/common/primitives.h"

namespace tt {

// One closest-hit sphere test for a traversal that visits spheres out of id order: the same
// intersectSphere as every backend, keeping the flat loop's answer (smallest t, ties to the
// lowest id). The flat loop's answer is the lexicographic minimum of (t_i, i) where t_i is the
// sphere's hit in (tMin, tMax), so any order that keeps that minimum gives the same hit.
inline void closestSphereTest(const Primitives& prims, uint32_t i, const Ray& ray, Hit& best,
                              bool& found) {
  const SphereData& s = prims.spheres[i];
  const float limit = found ? std::nextafter(best.t, kInf) : ray.tMax;  // let a tie through
  const float t = prims.hitSphere(i, s, ray, ray.tMin, limit);
  if (t < best.t || (t == best.t && t < kInf && i < best.object)) {
    best = Hit{t, i};
    found = true;
  }
}

// type: "scene", "spheres" or "aabb". Throws InputError on anything else.
std::unique_ptr<Backend> makeHierarchyBackend(const Scene& scene, const Options& options,
                                              std::string_view type);

}  // namespace tt
