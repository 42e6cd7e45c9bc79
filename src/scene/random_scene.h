// Generated scenes for scaling runs (bench --scale, frame budgets) and tests.
#pragma once

#include <cstdint>

#include "scene/scene.h"

namespace tt {

// N random spheres (radius 2-5) over a plane, L lights, the camera seeing the whole field; the
// same layout as tools/make_random_scene.py for the same seed (splitmix64 in both).
Scene makeRandomScene(int spheres, int lights, uint64_t seed);

}  // namespace tt
