// The camera contract (DESIGN.md): n = normalize(eye - target), u = normalize(up x n),
// v = n x u, looking along -n; pixel (x, y), row 0 at the top, samples its centre.
#pragma once

#include <algorithm>
#include <cmath>

#include "backends/common/simd_records.h"
#include "backends/table.h"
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
    du_ = dvec3(u_), dv_ = dvec3(v_), dn_ = dvec3(n_);
  }

  // Direction through the centre of pixel (x, y), not normalised. Computed in double and rounded
  // once, so the step form below (§3.2), which adds double steps, rounds to the same floats.
  vec3 rawDirection(float x, float y) const { return vec3(rawDirectionD(x, y)); }
  dvec3 rawDirectionD(double x, double y) const {
    return -dn_ + screenX(x) * du_ + screenY(y) * dv_;
  }
  // The pixel centre's screen coordinates in [-tanX, tanX] and [-tanY, tanY] (y up).
  double screenX(double x) const { return (2.0 * (x + 0.5) / width_ - 1.0) * double(tanX_); }
  double screenY(double y) const { return (1.0 - 2.0 * (y + 0.5) / height_) * double(tanY_); }

  // rawDirection of the pixels [x0, x1) x [y0, y1) (x1 - x0 <= 16), row by row, into SoA rx,
  // ry, rz: the same double operations per pixel, each column's and row's term computed once.
  void rawDirections(int x0, int y0, int x1, int y1, float* rx, float* ry, float* rz) const {
    double sx[16];
    const int w = x1 - x0;
    for (int i = 0; i < w; ++i) sx[i] = screenX(double(x0 + i));
    for (int y = y0, k = 0; y < y1; ++y) {
      const double sy = screenY(double(y));
      for (int i = 0; i < w; ++i, ++k) {
        rx[k] = float((-dn_.x + sx[i] * du_.x) + sy * dv_.x);
        ry[k] = float((-dn_.y + sx[i] * du_.y) + sy * dv_.y);
        rz[k] = float((-dn_.z + sx[i] * du_.z) + sy * dv_.z);
      }
    }
  }

  // The primary ray of a pixel, limited to [near, far] along the view axis.
  Ray primary(int x, int y) const { return rayAlong(rawDirection(float(x), float(y))); }

  Ray rayAlong(const vec3& raw) const {
    Ray r;
    rayAlong(raw, r);
    return r;
  }
  // The same ray written in place (a tile's ray array: no Ray built on the stack and copied,
  // whose wide load would wait on the narrow stores that built it).
  void rayAlong(const vec3& raw, Ray& r) const {
    r.org = eye_;
    r.dir = glm::normalize(raw);
    const float along = -glm::dot(r.dir, n_);  // cosine to the view axis, > 0 inside the view
    r.tMin = near_ / along;
    r.tMax = far_ / along;
  }

  // rayAlong for n raw directions in SoA (rx, ry, rz), in lanes: the same floats per ray.
  void raysAlong(const float* __restrict rx, const float* __restrict ry, const float* __restrict rz,
                 int n, Ray* __restrict out) const {
    constexpr int kLanes = 16;
    alignas(64) float dx[kLanes], dy[kLanes], dz[kLanes], t0[kLanes], t1[kLanes];
    for (int first = 0; first < n; first += kLanes) {
      const int m = std::min(kLanes, n - first);
      const float *x = rx + first, *y = ry + first, *z = rz + first;
      for (int k = 0; k < kLanes; ++k) {  // past m: reads within the caller's padded arrays
        const float s = 1.0f / std::sqrt(x[k] * x[k] + y[k] * y[k] + z[k] * z[k]);
        dx[k] = x[k] * s, dy[k] = y[k] * s, dz[k] = z[k] * s;  // glm::normalize
        const float along = -(dx[k] * n_.x + dy[k] * n_.y + dz[k] * n_.z);
        t0[k] = near_ / along, t1[k] = far_ / along;
      }
      if (m == kLanes) {  // sixteen whole rays, transposed (not one float at a time)
        static_assert(sizeof(Ray) == 8 * sizeof(float));
        const simd::f16 c[8] = {simd::splat16(eye_.x), simd::splat16(eye_.y), simd::splat16(eye_.z),
                                simd::load16(dx),      simd::load16(dy),      simd::load16(dz),
                                simd::load16(t0),      simd::load16(t1)};
        simd::storeRecords16(c, &out[first].org.x);
        continue;
      }
      for (int k = 0; k < m; ++k) {
        Ray& r = out[first + k];
        r.org = eye_;
        r.dir = vec3(dx[k], dy[k], dz[k]);
        r.tMin = t0[k];
        r.tMax = t1[k];
      }
    }
  }

  FrameView view() const {
    return FrameView{eye_, u_, v_, n_, tanX_, tanY_, near_, far_, width_, height_};
  }
  // Thesis §3.2: the unnormalised direction of pixel (0, 0) and the steps one pixel right and
  // one row down; rawDirection(x, y) = topLeft + x * rightStep + y * downStep (in double).
  dvec3 topLeft() const { return rawDirectionD(0.0, 0.0); }
  dvec3 rightStep() const { return du_ * (2.0 * double(tanX_) / width_); }
  dvec3 downStep() const { return dv_ * (-2.0 * double(tanY_) / height_); }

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
  dvec3 du_, dv_, dn_;
  int width_, height_;
  float near_, far_;
  float tanX_ = 0.0f, tanY_ = 0.0f;
};

// `home` with its eye turned about the up axis through the target by `angle` radians (Rodrigues):
// the moving camera of `bench --camera orbit` and `view --benchmark --path orbit`.
inline Camera orbitCamera(const Camera& home, float angle) {
  const vec3 axis = glm::normalize(home.up), v = home.eye - home.target;
  const float c = std::cos(angle), s = std::sin(angle);
  Camera cam = home;
  cam.eye = home.target + v * c + glm::cross(axis, v) * s + axis * (glm::dot(axis, v) * (1.0f - c));
  return cam;
}

}  // namespace tt
