// The camera of one frame, as plain data: what per-frame optimizations need (thesis §3.1, §5.3,
// §6.1). Primary ray of pixel (x, y): eye + t * normalize(-n + sx*u + sy*v), with
// sx = (2(x+0.5)/width - 1) tanX, sy = (1 - 2(y+0.5)/height) tanY.
#pragma once

#include "core/math.h"

namespace tt {

struct FrameView {
  vec3 eye, u, v, n;
  float tanX = 1.0f, tanY = 1.0f;
  float nearPlane = 0.0f, farPlane = kInf;
  int width = 1, height = 1;
};

}  // namespace tt
