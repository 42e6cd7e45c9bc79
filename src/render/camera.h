// The camera contract (DESIGN.md): n = normalize(eye - target), u = normalize(up x n),
// v = n x u, looking along -n; pixel (x, y), row 0 at the top, samples its centre.
#pragma once

#include <cmath>

#include "core/math.h"
#include "scene/scene.h"

namespace tt {

class CameraFrame {
 public:
  CameraFrame(const Camera& cam, int width, int height)
      : eye_(cam.eye), width_(width), height_(height), near_(cam.nearPlane), far_(cam.farPlane) {
    n_ = glm::normalize(cam.eye - cam.target);
    u_ = glm::normalize(glm::cross(cam.up, n_));
    v_ = glm::cross(n_, u_);
    tanX_ = std::tan(glm::radians(cam.fovDegrees) * 0.5f);
    tanY_ = tanX_ * float(height) / float(width);
  }

  // Direction through the centre of pixel (x, y), not normalised.
  vec3 rawDirection(float x, float y) const {
    const float sx = (2.0f * (x + 0.5f) / float(width_) - 1.0f) * tanX_;
    const float sy = (1.0f - 2.0f * (y + 0.5f) / float(height_)) * tanY_;
    return -n_ + sx * u_ + sy * v_;
  }

  // The primary ray of a pixel, limited to [near, far] along the view axis.
  Ray primary(int x, int y) const { return rayAlong(rawDirection(float(x), float(y))); }

  Ray rayAlong(const vec3& raw) const {
    Ray r;
    r.org = eye_;
    r.dir = glm::normalize(raw);
    const float along = -glm::dot(r.dir, n_);  // cosine to the view axis, > 0 inside the view
    r.tMin = near_ / along;
    r.tMax = far_ / along;
    return r;
  }

  const vec3& eye() const { return eye_; }
  const vec3& u() const { return u_; }
  const vec3& v() const { return v_; }
  const vec3& n() const { return n_; }
  int width() const { return width_; }
  int height() const { return height_; }
  float tanX() const { return tanX_; }
  float tanY() const { return tanY_; }

 private:
  vec3 eye_, u_, v_, n_;
  int width_, height_;
  float near_, far_;
  float tanX_ = 0.0f, tanY_ = 0.0f;
};

}  // namespace tt
