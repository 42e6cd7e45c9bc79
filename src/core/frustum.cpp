#include "core/frustum.h"

#include <cmath>

namespace tt {

// Spheres are grown by this relative margin so float rounding never culls a visible one.
static constexpr float kPad = 1e-4f;

Frustum::Frustum(const FrameView& view) : eye_(view.eye), axis_(-view.n) {
  const float tanA = std::sqrt(view.tanX * view.tanX + view.tanY * view.tanY);
  cosA_ = 1.0f / std::sqrt(1.0f + tanA * tanA);
  sinA_ = tanA * cosA_;
  const vec3 edges[4] = {axis_ + view.tanX * view.u, axis_ - view.tanX * view.u,
                         axis_ + view.tanY * view.v, axis_ - view.tanY * view.v};
  const vec3 along[4] = {view.v, view.v, view.u, view.u};
  for (int i = 0; i < 4; ++i) {
    vec3 nrm = glm::normalize(glm::cross(edges[i], along[i]));
    if (glm::dot(nrm, axis_) < 0.0f) nrm = -nrm;  // inward
    normal_[i] = nrm;
    offset_[i] = -glm::dot(nrm, eye_);
  }
  normal_[4] = axis_;  // near
  offset_[4] = -glm::dot(axis_, eye_ + view.nearPlane * axis_);
  normal_[5] = -axis_;  // far
  offset_[5] = glm::dot(axis_, eye_ + view.farPlane * axis_);
}

bool Frustum::coneCulls(const vec3& c, float r) const {
  const vec3 d = c - eye_;
  const float axial = glm::dot(d, axis_);
  const float radial = glm::length(d - axial * axis_);
  const float pad = r + kPad * (r + glm::length(d));
  // Behind the apex the nearest point of the cone is the apex itself.
  const float dist = axial * cosA_ + radial * sinA_ < 0.0f ? glm::length(d)
                                                           : radial * cosA_ - axial * sinA_;
  return dist > pad;
}

bool Frustum::planesCull(const vec3& c, float r) const {
  const float pad = r + kPad * (r + glm::length(c - eye_));
  for (int i = 0; i < 6; ++i)
    if (glm::dot(normal_[i], c) + offset_[i] < -pad) return true;
  return false;
}

}  // namespace tt
