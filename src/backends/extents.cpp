#include "backends/extents.h"

#include <algorithm>
#include <cmath>

namespace tt {

static bool projectCorner(const FrameView& view, const vec3& p, float& px, float& py) {
  const vec3 d = p - view.eye;
  const float z = -glm::dot(d, view.n);
  if (z <= 1e-6f * glm::length(d)) return false;  // at or behind the eye plane
  pixelOf(view, d, px, py);
  return true;
}

std::vector<ScreenRect> projectExtents(const Scene& scene, const FrameView& view) {
  std::vector<ScreenRect> out;
  out.reserve(scene.spheres.size());
  for (uint32_t i = 0; i < scene.spheres.size(); ++i) {
    const Sphere& s = scene.spheres[i];
    float lo[2] = {kInf, kInf}, hi[2] = {-kInf, -kInf};
    bool whole = false;
    for (int c = 0; c < 8 && !whole; ++c) {
      const vec3 corner = s.center + s.radius * vec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
      float px = 0.0f, py = 0.0f;
      if (!projectCorner(view, corner, px, py)) whole = true;
      lo[0] = std::min(lo[0], px), hi[0] = std::max(hi[0], px);
      lo[1] = std::min(lo[1], py), hi[1] = std::max(hi[1], py);
    }
    ScreenRect r{0, 0, view.width - 1, view.height - 1, 0.0f, i};
    r.depth = std::max(0.0f, glm::length(s.center - view.eye) - s.radius);
    if (!whole) {
      if (hi[0] < -1.0f || lo[0] > float(view.width) || hi[1] < -1.0f || lo[1] > float(view.height))
        continue;  // entirely off screen
      r.x0 = std::max(0, int(std::floor(lo[0])) - 1);
      r.y0 = std::max(0, int(std::floor(lo[1])) - 1);
      r.x1 = std::min(view.width - 1, int(std::ceil(hi[0])) + 1);
      r.y1 = std::min(view.height - 1, int(std::ceil(hi[1])) + 1);
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace tt
