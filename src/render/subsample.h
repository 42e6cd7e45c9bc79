// Adaptive sub-sampling (thesis §6.2): trace the corners of N x N squares; a square whose
// corners hit one object and differ by at most the threshold is filled (bilinear or flat), else
// it is split in four (or, in Ludwig's variant, traced whole).
#pragma once

#include "core/image.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/tracer.h"

namespace tt {

// Renders the square tile [x0, x0+size) x [y0, y0+size) (clipped to the image); size is a
// multiple of settings.sampling.size. Deterministic: depends only on the tile.
void subsampleTile(Tracer& tracer, const CameraFrame& cam, const RenderOptions& settings,
                   Image& img, int x0, int y0, int size);

}  // namespace tt
