#include "backends/common/extents.h"

#include <algorithm>
#include <cmath>

namespace tt {

// Projects a corner; false when it is at or behind the eye plane (no finite projection).
// `behind` is set when it is strictly behind, where no primary ray goes.
static bool projectCorner(const FrameView& view, const vec3& p, float& px, float& py, bool& behind) {
  const vec3 d = p - view.eye;
  const float z = -glm::dot(d, view.n);
  behind = z < 0.0f;
  if (z <= 1e-6f * glm::length(d)) return false;
  pixelOf(view, d, px, py);
  return true;
}

// Pixel bounds from float bounds, clamped in float first: a corner close to the eye plane
// projects far outside the image, beyond what an int holds.
static int pixelFloor(float v, int size) { return int(std::floor(std::clamp(v, -2.0f, float(size) + 1.0f))); }
static int pixelCeil(float v, int size) { return int(std::ceil(std::clamp(v, -2.0f, float(size) + 1.0f))); }

std::vector<ScreenRect> projectExtents(const Scene& scene, const FrameView& view) {
  std::vector<ScreenRect> out;
  out.reserve(scene.spheres.size());
  for (uint32_t i = 0; i < scene.spheres.size(); ++i) {
    const Sphere& s = scene.spheres[i];
    float lo[2] = {kInf, kInf}, hi[2] = {-kInf, -kInf};
    bool whole = false;
    int behind = 0;
    for (int c = 0; c < 8; ++c) {
      const vec3 corner = s.center + s.radius * vec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
      float px = 0.0f, py = 0.0f;
      bool back = false;
      if (!projectCorner(view, corner, px, py, back)) whole = true;
      behind += back;
      lo[0] = std::min(lo[0], px), hi[0] = std::max(hi[0], px);
      lo[1] = std::min(lo[1], py), hi[1] = std::max(hi[1], py);
    }
    if (behind == 8) continue;  // the whole box is behind the eye
    ScreenRect r{0, 0, view.width - 1, view.height - 1, 0.0f, i};
    // A lower bound on the t of any hit on the sphere, rounded down so float error in it
    // never makes the sorted early exit skip a sphere that is hit.
    const float len = glm::length(s.center - view.eye);
    r.depth = std::max(0.0f, len - s.radius - 1e-5f * (len + s.radius));
    if (!whole) {
      if (hi[0] < -1.0f || lo[0] > float(view.width) || hi[1] < -1.0f || lo[1] > float(view.height))
        continue;  // entirely off screen
      r.x0 = std::max(0, pixelFloor(lo[0], view.width) - 1);
      r.y0 = std::max(0, pixelFloor(lo[1], view.height) - 1);
      r.x1 = std::min(view.width - 1, pixelCeil(hi[0], view.width) + 1);
      r.y1 = std::min(view.height - 1, pixelCeil(hi[1], view.height) + 1);
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace tt
