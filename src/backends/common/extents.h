// Projective extents (thesis §6.1): each sphere's bounding box projected once per frame to a
// screen rectangle of pixels; a primary ray through a pixel outside the rectangle cannot hit it.
#pragma once

#include <cstdint>
#include <vector>

#include "backends/backend.h"
#include "scene/scene.h"

namespace tt {

struct ScreenRect {
  int x0, y0, x1, y1;  // inclusive pixel bounds, clamped to the image
  float depth;         // |centre - eye| - radius: no hit on the sphere is nearer (sorted variant)
  uint32_t object;
};

// Rectangles of the spheres that are at least partly on screen (a sphere reaching behind the
// eye plane gets the whole screen), padded by a pixel against rounding.
std::vector<ScreenRect> projectExtents(const Scene& scene, const FrameView& view);

// The pixel whose centre the unit direction d (from the eye) passes through, as floats.
inline void pixelOf(const FrameView& view, const vec3& d, float& px, float& py) {
  const float z = -glm::dot(d, view.n);
  px = (glm::dot(d, view.u) / (z * view.tanX) + 1.0f) * 0.5f * float(view.width) - 0.5f;
  py = (1.0f - glm::dot(d, view.v) / (z * view.tanY)) * 0.5f * float(view.height) - 0.5f;
}

}  // namespace tt
