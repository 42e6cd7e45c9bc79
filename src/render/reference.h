// The reference integrator (backend.name=reference): DESIGN.md's conventions computed in double
// (camera, intersection in long double, Phong shading, reflections), brute force over every
// object, no origin offsets (a secondary ray names the surface it leaves; ExactScene answers that
// surface exactly). Shares no float path with the Whitted tracer; the image is rounded to float
// once per pixel. Reads the settings that define the image (size, shading, shadows, reflection
// depth and distance, threads) and ignores the optimizations, lossless or lossy.
#pragma once

#include "core/image.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace tt {

Image renderReference(const Scene& scene, const Camera& camera, const RenderOptions& settings,
                      RenderStats* stats = nullptr);

}  // namespace tt
