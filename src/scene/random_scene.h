// Generated scenes for scaling runs (bench --scale, frame budgets) and tests.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "scene/scene.h"

namespace tt {

// How the spheres lie (issue 20: tune for the class of layout, not the instance):
//   field     N spheres (radius 2-5) scattered over a square field on a plane: bench --scale's
//             default, a mostly 2D layout seen from above;
//   cube      a dense 3D cube (radius 0.5-3, constant density as N grows) above a floor;
//   clusters  knots and clouds of very different density and size, sphere radii over three
//             decades, a few large spheres among them ("a teapot in a stadium").
enum class Layout { Field, Cube, Clusters };
const char* layoutName(Layout layout);
std::optional<Layout> parseLayout(const std::string& name);
const char* layoutNames();  // "field | cube | clusters"

// N random spheres in `layout`, L lights, the camera seeing them all; the same scene as
// tools/make_random_scene.py --layout NAME for the same seed (splitmix64 and the same double
// arithmetic in both).
Scene makeRandomScene(int spheres, int lights, uint64_t seed, Layout layout = Layout::Field);

}  // namespace tt
