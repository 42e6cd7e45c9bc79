#include "render/overlay.h"

#include "backends/common/extents.h"

namespace tt {

void drawExtents(const Scene& scene, const FrameView& view, Image& img) {
  for (const ScreenRect& r : projectExtents(scene, view)) {
    const uint32_t h = r.object * 2654435761u;
    const Color c(float((h >> 8) & 255) / 255.0f, float((h >> 16) & 255) / 255.0f, 1.0f);
    for (int x = r.x0; x <= r.x1; ++x) img.at(x, r.y0) = img.at(x, r.y1) = c;
    for (int y = r.y0; y <= r.y1; ++y) img.at(r.x0, y) = img.at(r.x1, y) = c;
  }
}

}  // namespace tt
