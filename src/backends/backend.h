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

// What a backend prepares for one frame: the thesis's per-frame primary-ray terms (§3.1), the
// frustum's visible set (§5.3), projective extents (§6.1). Made by Backend::beginFrame, read only
// while the frame renders, so the backend itself never changes after it is built. Backends derive
// their own; the base carries the report.
class FrameData {
 public:
  virtual ~FrameData() = default;
  FrameReport report;
};

// What the rays of one batch have in common, so a backend may choose packets, streams or the
// frame's primary-ray structures. The answers never depend on it.
struct RayBatch {
  enum class Kind {
    Incoherent,   // own origins and directions (reflection rays of a tile)
    PrimaryTile,  // one tile's primary rays: origin view.eye, neighbouring pixels
  };
  Kind kind = Kind::Incoherent;
  const FrameData* frame = nullptr;  // the frame being rendered (PrimaryTile)
};

// A backend is built once per scene and is immutable afterwards (every method is const and may
// be called from any number of render threads at once).
class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;

  // Closest hit with t in (ray.tMin, ray.tMax). Returns false and leaves `hit` alone on a miss.
  virtual bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters = nullptr) const = 0;
  // Any hit in (ray.tMin, ray.tMax).
  virtual bool occluded(const Ray& ray, TraceCounters* counters = nullptr) const = 0;

  // Any hit like occluded(), also naming a blocking object when the backend knows it cheaply
  // (for shadow caching, thesis §4.1.2); object = UINT32_MAX when it does not.
  virtual bool occluder(const Ray& ray, uint32_t& object, TraceCounters* counters = nullptr) const {
    object = UINT32_MAX;
    return occluded(ray, counters);
  }

  // Closest hits of a batch of `n` rays: found[i] = intersect(rays[i], hits[i]), exactly (the
  // batch's kind only lets the backend choose how). Backends override it with packets, streams
  // or, for a primary tile, the frame's per-frame structures.
  virtual void intersectMany(const Ray* rays, Hit* hits, bool* found, int n, const RayBatch& batch,
                             TraceCounters* counters = nullptr) const {
    (void)batch;
    for (int i = 0; i < n; ++i) found[i] = intersect(rays[i], hits[i], counters);
  }

  // Any-hit answers for a batch of `n` rays (the shadow rays of one tile's hit points, light by
  // light): blocked[i] = occluded(rays[i]), exactly.
  virtual void occludedMany(const Ray* rays, bool* blocked, int n,
                            TraceCounters* counters = nullptr) const {
    for (int i = 0; i < n; ++i) blocked[i] = occluded(rays[i], counters);
  }

  // Prepares one frame seen from `view` (every primary ray of it starts at view.eye). The result
  // is passed back in RayBatch::frame; frames may be prepared while another renders.
  virtual std::unique_ptr<FrameData> beginFrame(const FrameView& view) const {
    (void)view;
    return std::make_unique<FrameData>();
  }
};

}  // namespace tt
