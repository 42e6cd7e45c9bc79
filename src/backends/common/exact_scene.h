// The scene in double for the reference (backend and integrator): positions as exact as the
// scene knows them, and brute-force closest-hit and any-hit queries over every object with
// core/exact.h. A ray may name the object it leaves (`self`): that object's own surface is
// answered exactly (a plane never, a sphere only by the far end of its chord), so no origin
// offset is needed.
#pragma once

#include <cstdint>
#include <vector>

#include "core/exact.h"
#include "scene/scene.h"

namespace tt {

struct ExactHit {
  double t = exact::kNone;
  uint32_t object = UINT32_MAX;
};

class ExactScene {
 public:
  explicit ExactScene(const Scene& scene);

  // Closest hit in (tMin, tMax); false on a miss.
  bool closest(const dvec3& o, const dvec3& d, double tMin, double tMax, uint32_t self, ExactHit& hit) const;
  // Any shadow-casting object in (tMin, tMax).
  bool occluded(const dvec3& o, const dvec3& d, double tMin, double tMax, uint32_t self) const;

  struct Ball {
    dvec3 center;
    double radius;
  };
  struct Flat {
    dvec3 point, normal;
  };
  std::vector<Ball> spheres;
  std::vector<Flat> planes;
  std::vector<uint8_t> casts;  // per object id
  bool isPlane(uint32_t object) const { return object >= spheres.size(); }

 private:
  double hitOf(uint32_t object, const dvec3& o, const dvec3& d, double tMin, double tMax,
               uint32_t self) const;
};

}  // namespace tt
