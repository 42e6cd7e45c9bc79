// View frustum culling for primary rays (thesis §5.3): six planes, and Bloom's cone around the
// frustum as a cheaper first test.
#pragma once

#include "core/view.h"

namespace tt {

class Frustum {
 public:
  explicit Frustum(const FrameView& view);
  // True when no primary ray of the frame can hit the sphere: coneCulls is Bloom's cheap
  // pre-test (a cone around the frustum), planesCull the exact six-plane test.
  bool coneCulls(const vec3& c, float r) const;
  bool planesCull(const vec3& c, float r) const;

 private:
  vec3 eye_, axis_;
  float cosA_, sinA_;
  vec3 normal_[6];
  float offset_[6];  // plane: dot(normal, p) + offset >= 0 inside
};

}  // namespace tt
