// Debug drawings over a rendered image (the thesis's figures 6.3.1): projective extents.
#pragma once

#include "backends/table.h"
#include "core/image.h"
#include "scene/scene.h"

namespace tt {

// Outlines every sphere's projective-extents rectangle in a colour per object.
void drawExtents(const Scene& scene, const FrameView& view, Image& img);

}  // namespace tt
