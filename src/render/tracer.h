// Shared shading for every backend: the surface data of the closest hit is computed once here,
// from the plain Hit a backend returned.
#pragma once

#include <memory>
#include <vector>

#include "backends/backend.h"
#include "render/lighting.h"
#include "render/renderer.h"

namespace tt {

struct SurfacePoint {
  vec3 p;       // hit point
  vec3 normal;  // unit, facing the incoming ray (planes are two-sided; inside spheres flip)
  vec3 leave;   // where shadow and reflection rays start (the offset origin), set by the tracer
  uint32_t object;
  const Material* material;
};

SurfacePoint surfaceAt(const Scene& scene, const Ray& ray, const Hit& hit);

// What every render thread shares for one frame (read only).
struct FrameShared {
  const Scene& scene;
  const Backend& backend;
  const RenderSettings& settings;
  const LightReach& reach;
};

// One per render thread: traces rays and shades hits, counting into its own stats.
class Tracer {
 public:
  explicit Tracer(const FrameShared& frame);

  Color trace(const Ray& ray, int depth, float travelled = 0.0f);
  // Primary rays of one tile through the backend's coherent path, then their shading.
  void tracePrimary(const Ray* rays, Hit* hits, bool* found, int n);
  Color shadePrimary(const Ray& ray, const Hit& hit, bool found);
  // One primary ray: its colour and the object it hit (UINT32_MAX for none).
  Color tracePixel(const Ray& ray, uint32_t& object);
  // Batched shadow rays (shadow.batch, used when shadow caching and skip pixels are off): the
  // shadow rays of a tile's primary hits, gathered light by light and traced with one
  // Backend::occludedMany call, then each pixel shaded with those answers. Same rays, same
  // counters, same image as shadePrimary.
  // Batched reflection rays (reflection.batch): the reflection rays of a tile's primary hits
  // traced with one Backend::intersectMany call, their hits then shaded in the pixel's turn.
  // Same rays, same shading order, same image as shade() tracing them one by one.
  bool batchesShadows() const;
  bool batchesReflections() const;
  // Batched shadow rays of the reflected points (reflection.shadowbatch, with both batches on):
  // the shadow rays of the depth-1 hits of the reflection batch, one more occludedMany per tile.
  bool batchesReflectedShadows() const;
  bool batchesTile() const { return batchesShadows() || batchesReflections(); }
  // Surface points of the tile's primary hits, then its shadow and/or reflection batches.
  void traceTile(const Ray* rays, const Hit* hits, const bool* found, int n);
  Color shadeBatched(int i, const Ray& ray, const Hit& hit, bool found);
  // Whether the last shadePrimary found its point shadowed from some light (for skip pixels).
  bool lastPrimaryShadowed() const { return shadowed_; }
  RenderStats& stats() { return stats_; }

 private:
  Color shade(const Ray& ray, const SurfacePoint& sp, int depth, float travelled);
  Color lights(const Ray& ray, const SurfacePoint& sp);
  Color lightContribution(size_t light, const Ray& ray, const SurfacePoint& sp);
  enum class LightCase { AmbientOnly, Lit, NeedsShadowRay };
  LightCase lightCase(size_t light, const SurfacePoint& sp, vec3& l, float& d, float& nl) const;
  // lightCase's answer for one point and light, kept by the tile's gather for the shading.
  struct LightTerm {
    vec3 l;
    float d;
    float nl;
    LightCase k;
  };
  bool inShadow(size_t light, const SurfacePoint& sp, const vec3& toLight, float distance);
  bool cachedOccluder(size_t light, const Ray& ray);
  void remember(size_t light, uint32_t object);
  void takeCounters();
  void gatherShadowRays(const SurfacePoint* sps, const bool* found, int n, std::vector<int>& slot,
                        std::vector<LightTerm>& terms, std::vector<Ray>& rays) const;
  void traceTileShadows(const bool* found, int n);
  void traceTileReflections(const Ray* rays, const Hit* hits, const bool* found, int n);
  SurfacePoint surface(const Ray& ray, const Hit& hit) const;
  void surfaceInto(const Ray& ray, const Hit& hit, SurfacePoint& sp) const;

  FrameShared f_;
  RenderStats stats_;
  TraceCounters counters_;
  bool shadowed_ = false;  // the last primary point was shadowed from some light
  bool blocked_ = false;   // a shadow ray of the point being shaded was blocked
  // The tile being shaded with batched shadow rays: surface points, per pixel and light the
  // index of its shadow ray (-1: none), the rays and their answers.
  std::vector<SurfacePoint> tileSp_;
  std::vector<int> slot_;
  std::vector<Ray> batchRays_;
  std::unique_ptr<bool[]> batchBlocked_;
  size_t batchCapacity_ = 0;
  const int* pixelSlots_ = nullptr;  // slot row of the point being shaded; null: trace singly
  const bool* pixelBlocked_ = nullptr;  // the answers pixelSlots_ indexes
  const LightTerm* pixelTerms_ = nullptr;  // with pixelSlots_: lightCase per light, precomputed
  std::vector<LightTerm> terms_;           // per pixel and light (where lights() asks)
  // The tile's reflection batch: per pixel the index of its reflection ray (-1: none), the rays,
  // their hits, and the slot of the pixel being shaded (-2: not batched, trace singly).
  std::vector<int> reflSlot_;
  std::vector<Ray> reflRays_;
  std::vector<Hit> reflHits_;
  std::unique_ptr<bool[]> reflFound_;
  size_t reflCapacity_ = 0;
  int pixelRefl_ = -2;
  // The reflected points' surfaces and their shadow batch (slots per point and light, as slot_).
  std::vector<SurfacePoint> reflSp_;
  std::vector<int> reflShadowSlot_;
  std::vector<LightTerm> reflTerms_;
  std::vector<Ray> reflShadowRays_;
  std::unique_ptr<bool[]> reflBlocked_;
  size_t reflBlockedCapacity_ = 0;
  std::vector<std::vector<uint32_t>> cache_;  // per light: recent occluders, most recent first
};

}  // namespace tt
