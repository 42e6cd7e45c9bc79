/* twintrace's plugin ABI: an out-of-tree traversal backend is a shared library exporting one C
 * function, twintrace_backend(), that returns a tt_backend_api. Only plain C data crosses the
 * boundary (rays, hits, spheres by value), so a plugin built against this header keeps loading
 * after twintrace's internals change; a change to these structs bumps TT_PLUGIN_ABI and the
 * host refuses a plugin built for another (naming the file and both versions).
 *
 * The host keeps the planes and the shading: a plugin answers closest-hit and any-hit queries on
 * the scene's spheres only, and may call the host's own ray/sphere test (tt_scene.hit_sphere) so
 * that its hits equal the built-in backends' bit for bit. Installed as include/twintrace/plugin.h;
 * twintrace/backend.hpp wraps it for C++. Load one with --backend plugin:PATH.so. */
#ifndef TWINTRACE_PLUGIN_H
#define TWINTRACE_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TT_PLUGIN_ABI 1u

/* Capabilities a plugin may declare (tt_backend_api.capabilities). */
#define TT_CAP_PACKETS 1u /* intersect_many / occluded_many answer batches itself */

typedef struct tt_ray {
  float org[3];
  float dir[3]; /* unit length */
  float tmin, tmax; /* a hit counts only with tmin < t < tmax */
} tt_ray;

typedef struct tt_hit {
  float t;
  uint32_t sphere; /* index into tt_scene.spheres */
} tt_hit;

typedef struct tt_sphere {
  float center[3];
  float radius;
  uint32_t casts_shadow; /* 0: occluded() must look through it */
} tt_sphere;

typedef struct tt_scene {
  const tt_sphere* spheres;
  uint32_t sphere_count;
  /* The host's ray/sphere test for sphere `index` (the formula intersect.method names, in double
   * for the few spheres the host keeps exact): t in (tmin, tmax), or +infinity for a miss. */
  float (*hit_sphere)(const void* host, uint32_t index, const tt_ray* ray, float tmin, float tmax);
  const void* host; /* pass to hit_sphere */
} tt_scene;

typedef struct tt_backend_api {
  uint32_t abi;         /* TT_PLUGIN_ABI */
  uint32_t struct_size; /* sizeof(tt_backend_api) */
  const char* name;     /* e.g. "grid": what --backend and reports call it */
  const char* help;     /* one line */
  uint32_t capabilities;
  /* Builds the structure for `scene` (the data stays valid until destroy). On failure returns
   * NULL and writes a message of at most error_size bytes. */
  void* (*create)(const tt_scene* scene, char* error, size_t error_size);
  void (*destroy)(void* backend);
  /* Closest hit with tmin < t < tmax: 1 and *hit filled, or 0 and *hit untouched. Called from
   * many threads at once on one backend: keep no mutable state in it. */
  int (*intersect)(const void* backend, const tt_ray* ray, tt_hit* hit);
  /* Any hit of a shadow-casting sphere with tmin < t < tmax: 1 or 0. */
  int (*occluded)(const void* backend, const tt_ray* ray);
  /* Optional (NULL: the host calls the single-ray functions): n rays at once, the same answers. */
  void (*intersect_many)(const void* backend, const tt_ray* rays, tt_hit* hits, uint8_t* found, uint32_t n);
  void (*occluded_many)(const void* backend, const tt_ray* rays, uint8_t* blocked, uint32_t n);
} tt_backend_api;

/* What a plugin exports. */
typedef const tt_backend_api* (*tt_backend_entry_fn)(void);
#define TT_PLUGIN_ENTRY "twintrace_backend"

#ifdef __cplusplus
}
#endif

#endif
