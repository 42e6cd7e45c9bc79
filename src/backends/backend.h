// The seam: every traversal backend answers closest-hit and any-hit queries on the same scene,
// and returns plain hit data. Shading is shared code (render/).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/math.h"
#include "core/view.h"
#include "scene/config.h"
#include "scene/scene.h"

namespace tt {

// Per-thread counters a backend adds to (plain integers, no atomics: one per render thread).
struct TraceCounters {
  uint64_t objectTests = 0;  // ray/object intersection tests (hand-written backends only)
  uint64_t boundTests = 0;   // ray/bounding-volume tests
  void add(const TraceCounters& o) {
    objectTests += o.objectTests;
    boundTests += o.boundTests;
  }
};

// Per-frame facts a backend reports after beginFrame (for --stats and --explain).
struct FrameReport {
  uint64_t culledObjects = 0;  // objects left out of the primary-ray set (frustum culling)
};

class Backend {
 public:
  virtual ~Backend() = default;
  // Closest hit with t in (ray.tMin, ray.tMax). Returns false and leaves `hit` alone on a miss.
  virtual bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters = nullptr) const = 0;
  // Any hit in (ray.tMin, ray.tMax).
  virtual bool occluded(const Ray& ray, TraceCounters* counters = nullptr) const = 0;
  virtual std::string name() const = 0;

  // Any hit like occluded(), also naming a blocking object when the backend knows it cheaply
  // (for shadow caching, thesis §4.1.2); object = UINT32_MAX when it does not.
  virtual bool occluder(const Ray& ray, uint32_t& object, TraceCounters* counters = nullptr) const {
    object = UINT32_MAX;
    return occluded(ray, counters);
  }

  // Any-hit answers for a batch of `n` rays (the shadow rays of one tile's primary hit points):
  // blocked[i] = occluded(rays[i]). Backends override it with packets or streams; the answers
  // must be exactly those of occluded().
  virtual void occludedMany(const Ray* rays, bool* blocked, int n,
                            TraceCounters* counters = nullptr) const {
    for (int i = 0; i < n; ++i) blocked[i] = occluded(rays[i], counters);
  }

  // Closest hits for a batch of `n` rays with their own origins (the reflection rays of one
  // tile's primary hits): found[i] = intersect(rays[i], hits[i]). Backends override it with
  // packets or streams; the hits must be exactly those of intersect().
  virtual void intersectMany(const Ray* rays, Hit* hits, bool* found, int n,
                             TraceCounters* counters = nullptr) const {
    for (int i = 0; i < n; ++i) found[i] = intersect(rays[i], hits[i], counters);
  }

  // Coherent path for primary rays: closest hits of `n` rays that share an origin (one tile of
  // primary rays). found[i] says whether hits[i] is set. The default traces them one by one.
  virtual void intersectPrimary(const Ray* rays, Hit* hits, bool* found, int n,
                                TraceCounters* counters = nullptr) const {
    for (int i = 0; i < n; ++i) found[i] = intersect(rays[i], hits[i], counters);
  }
  // Called once per frame before any ray: the place for per-frame terms (thesis §3.1), the
  // frustum's primary-ray set (§5.3) and projective extents (§6.1). Not called concurrently
  // with queries. Every primary ray of the frame starts at view.eye.
  virtual FrameReport beginFrame(const FrameView& view) {
    (void)view;
    return {};
  }
};

// The backends the factory knows, in the order --help prints them.
const std::vector<std::string>& backendNames();

// Builds a backend for `scene`. Throws InputError on an unknown name.
std::unique_ptr<Backend> makeBackend(std::string_view name, const Scene& scene,
                                     const Config& config);

}  // namespace tt
