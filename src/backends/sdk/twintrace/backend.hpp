// A C++ helper over twintrace's plugin ABI (plugin.h): derive from twintrace::Backend, answer
// intersect and occluded, and export it with TWINTRACE_BACKEND:
//
//   class Grid final : public twintrace::Backend {
//    public:
//     explicit Grid(const tt_scene& scene) : Backend(scene) { ... }   // may throw
//     bool intersect(const tt_ray& ray, tt_hit& hit) const override { ... }
//     bool occluded(const tt_ray& ray) const override { ... }
//     // optional: intersectMany / occludedMany for batches (default: one ray at a time)
//   };
//   TWINTRACE_BACKEND(Grid, "grid", "a uniform grid walked by 3D-DDA")
//
// A constructor that throws becomes the error message the host prints (naming the plugin file),
// never a crash. intersect and occluded are called from many threads at once on one object:
// keep no mutable state in it. Header-only; installed as include/twintrace/backend.hpp.
#ifndef TWINTRACE_BACKEND_HPP
#define TWINTRACE_BACKEND_HPP

#include <cstdio>
#include <exception>

#include "twintrace/plugin.h"

namespace twintrace {

class Backend {
 public:
  explicit Backend(const tt_scene& scene) : scene_(scene) {}
  virtual ~Backend() = default;
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  // Closest sphere hit with ray.tmin < t < ray.tmax: true and `hit` filled, or false.
  virtual bool intersect(const tt_ray& ray, tt_hit& hit) const = 0;
  // Any shadow-casting sphere hit with ray.tmin < t < ray.tmax.
  virtual bool occluded(const tt_ray& ray) const = 0;
  // n rays at once (the host's tiles and shadow batches), the same answers as one at a time:
  // override them to trace packets or streams.
  virtual void intersectMany(const tt_ray* rays, tt_hit* hits, uint8_t* found, uint32_t n) const {
    for (uint32_t i = 0; i < n; ++i) found[i] = intersect(rays[i], hits[i]) ? 1 : 0;
  }
  virtual void occludedMany(const tt_ray* rays, uint8_t* blocked, uint32_t n) const {
    for (uint32_t i = 0; i < n; ++i) blocked[i] = occluded(rays[i]) ? 1 : 0;
  }

  uint32_t sphereCount() const { return scene_.sphere_count; }
  const tt_sphere& sphere(uint32_t i) const { return scene_.spheres[i]; }
  // The host's ray/sphere test: t in (tmin, tmax), or +infinity for a miss.
  float hitSphere(uint32_t i, const tt_ray& ray, float tmin, float tmax) const {
    return scene_.hit_sphere(scene_.host, i, &ray, tmin, tmax);
  }

 private:
  tt_scene scene_;
};

namespace detail {

inline void writeError(char* error, size_t size, const char* what) {
  if (error && size > 0) std::snprintf(error, size, "%s", what);
}

// The C functions of tt_backend_api for the class B.
template <class B>
struct Exports {
  static void* create(const tt_scene* scene, char* error, size_t size) noexcept {
    try {
      return static_cast<Backend*>(new B(*scene));
    } catch (const std::exception& e) {
      writeError(error, size, e.what());
    } catch (...) {
      writeError(error, size, "the constructor threw an exception that is not a std::exception");
    }
    return nullptr;
  }
  static void destroy(void* b) noexcept { delete static_cast<Backend*>(b); }
  // noexcept: an exception here ends the process with std::terminate (a bug in the plugin).
  static int intersect(const void* b, const tt_ray* ray, tt_hit* hit) noexcept {
    return static_cast<const Backend*>(b)->intersect(*ray, *hit) ? 1 : 0;
  }
  static int occluded(const void* b, const tt_ray* ray) noexcept {
    return static_cast<const Backend*>(b)->occluded(*ray) ? 1 : 0;
  }
  static void intersectMany(const void* b, const tt_ray* rays, tt_hit* hits, uint8_t* found,
                            uint32_t n) noexcept {
    static_cast<const Backend*>(b)->intersectMany(rays, hits, found, n);
  }
  static void occludedMany(const void* b, const tt_ray* rays, uint8_t* blocked, uint32_t n) noexcept {
    static_cast<const Backend*>(b)->occludedMany(rays, blocked, n);
  }
  static tt_backend_api api(const char* name, const char* help) {
    return tt_backend_api{TT_PLUGIN_ABI,
                          sizeof(tt_backend_api),
                          name,
                          help,
                          0u,
                          create,
                          destroy,
                          intersect,
                          occluded,
                          intersectMany,
                          occludedMany};
  }
};

}  // namespace detail

}  // namespace twintrace

// Exports twintrace_backend() for the class CLASS under NAME with one line of HELP.
#define TWINTRACE_BACKEND(CLASS, NAME, HELP)                                                 \
  extern "C" __attribute__((visibility("default"))) const tt_backend_api* twintrace_backend( \
      void) {                                                                                \
    static const tt_backend_api api = ::twintrace::detail::Exports<CLASS>::api(NAME, HELP);  \
    return &api;                                                                             \
  }

#endif
