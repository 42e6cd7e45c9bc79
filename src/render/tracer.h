// Shared shading for every backend: the surface data of the closest hit is computed once here,
// from the plain Hit a backend returned.
#pragma once

#include <chrono>
#include <memory>
#include <vector>

#include "backends/table.h"
#include "render/lighting.h"
#include "render/renderer.h"
#include "render/shading.h"
#include "render/surfaces.h"

namespace tt {

// Whether a frame times its tiles and batched calls (the split of render --profile and the viewer).
inline bool timesSplit(const RenderOptions& s) {
  return s.timeSplit || s.profile;
}
// Seconds from t0 to now (the frame-time split of RenderStats).
inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

SurfacePoint surfaceAt(const Scene& scene, const Ray& ray, const Hit& hit);

// What every render thread shares for one frame (read only).
struct FrameShared {
  const Scene& scene;
  const Backend& backend;
  const FrameData& frame;  // the backend's per-frame data (beginFrame)
  const RenderOptions& settings;
  const LightReach& reach;
};

// What light `index` does at a point: adds only its ambient term, lights it without a shadow
// test, or needs a shadow ray towards l over distance d (nl = N·l).
enum class LightCase { AmbientOnly, Lit, NeedsShadowRay };
struct LightTerm {
  vec3 l;
  float d;
  float nl;
  LightCase k;
};

// A reusable array of bools, as the batch methods take them (grows, never shrinks).
struct Flags {
  bool* reserve(size_t n) {
    if (n > capacity) data = std::make_unique<bool[]>(n), capacity = n;
    return data.get();
  }
  bool operator[](size_t i) const { return data[i]; }
  std::unique_ptr<bool[]> data;
  size_t capacity = 0;
};

// The shadow rays of a batch of points, gathered light by light (so neighbouring rays head for
// one light) and answered by one Backend::occludedMany: per point and light the LightTerm and
// the index of its ray (-1: none), the rays and their answers.
struct ShadowBatch {
  std::vector<LightTerm> terms;
  std::vector<int> slot;
  std::vector<Ray> rays;
  Flags blocked;
  std::vector<int> lane;  // lanes (laneShadows): per ray, its light's and lane's state
};

// What a tile batch already knows about one point being shaded: its lights' terms and shadow
// answers (shadows == nullptr: trace them singly) and, for a primary point, the index of its
// reflection ray in the tile's reflection batch (reflection < 0: trace it singly).
struct PointAnswers {
  const ShadowBatch* shadows = nullptr;
  size_t first = 0;     // the point's row in shadows->terms / slot
  int reflection = -1;  // index into TileBatch::reflRays
};

// The batches of one tile of primary hits (shadow.batch, reflection.batch,
// reflection.shadowbatch): the surface points, their shadow rays, their reflection rays and
// hits, and the reflected points' shadow rays. Filled by Tracer::traceTile, read by shadeTile.
// With `lanes` (every batch that applies on), traceTile also shades the tile's primary and depth-1 reflected
// points in SoA lanes (render/shading.h) and shadeTile reads the pixel's colour.
struct TileBatch {
  bool shadows = false, reflections = false, reflectedShadows = false, lanes = false;
  std::vector<SurfacePoint> sp;
  ShadowBatch shadow;
  std::vector<int> reflSlot;  // per pixel: its reflection ray, -1 none
  std::vector<Ray> reflRays;
  std::vector<Hit> reflHits;
  Flags reflFound;
  std::vector<SurfacePoint> reflSp;
  ShadowBatch reflShadow;
  // lanes: the points in lanes, their lights' terms, the reflected points' colours and
  // per pixel its colour; `shaded` says whether this tile used them.
  struct Lanes {
    ShadePoints points, reflPoints;
    LightLanes terms, reflTerms;
    std::vector<Color> color;
    // per primary lane: whether it has a reflection ray, and the colour that ray brings back
    alignas(64) int32_t hasReflection[kMaxShadePoints];
    alignas(64) float rr[kMaxShadePoints], rg[kMaxShadePoints], rb[kMaxShadePoints];
  };
  std::unique_ptr<Lanes> lane;
  bool shaded = false;
  bool any() const { return shadows || reflections || lanes; }
};

// One per render thread: traces rays and shades hits, counting into its own stats.
class Tracer {
 public:
  explicit Tracer(const FrameShared& frame);

  Color trace(const Ray& ray, int depth, float travelled = 0.0f);
  // Primary rays of one tile through the backend's batch method (a primary-tile batch).
  void tracePrimary(const Ray* rays, Hit* hits, bool* found, int n);
  // The colour of a primary hit; `shadowed` says whether some light's shadow ray was blocked
  // (for skip pixels, §4.1.3).
  Color shadePrimary(const Ray& ray, const Hit& hit, bool found, bool& shadowed);
  // One primary ray: its colour and the object it hit (UINT32_MAX for none).
  Color tracePixel(const Ray& ray, uint32_t& object);

  // The tracer's own batch, reused tile after tile. Its flags (set from the settings by
  // batchFor in tracer.cpp) say which batches a tile may use, each giving the same rays,
  // counters and image as shading each pixel singly: shadow rays when caching and skip pixels
  // are off, reflection rays when reflections are on and skip pixels off, the reflected points'
  // shadow rays with both.
  TileBatch& tileBatch() { return batch_; }
  // Surface points of the tile's primary hits, then its shadow and/or reflection batches.
  void traceTile(const Ray* rays, const Hit* hits, const bool* found, int n, TileBatch& batch);
  // Pixel i of a traced tile batch.
  Color shadeTile(const TileBatch& batch, int i, const Ray& ray, const Hit& hit, bool found);
  RenderStats& stats() { return stats_; }
  // A tile's primary rays, hits and flags (renderTile), kept from tile to tile: every entry is
  // written before it is read (tileRays, intersectMany), so no tile pays their initialisation.
  struct TileRays {
    Ray rays[kMaxShadePoints];
    Hit hits[kMaxShadePoints];
    bool found[kMaxShadePoints];
  };
  TileRays& tileRays() { return *tileRays_; }

 private:
  Color shade(const Ray& ray, const SurfacePoint& sp, int depth, float travelled,
              const PointAnswers& answers, const TileBatch* tile, bool& blocked);
  Color reflectBatched(const TileBatch& tile, int k, int depth, float travelled);
  bool reflects(float reflection, int depth, float travelled) const;
  Color traceReflection(const Ray& ray, const SurfacePoint& sp, int depth, float travelled);
  void shadeTileLanes(const Ray* rays, const Hit* hits, const bool* found, int n, TileBatch& b);
  void laneShadows(const ShadePoints& pts, LightLanes& terms, ShadowBatch& batch, bool batched);
  void traceReflectionBatch(TileBatch& b);
  Color lights(const Ray& ray, const SurfacePoint& sp, const PointAnswers& answers, bool& blocked);
  Color lightContribution(size_t light, const Ray& ray, const SurfacePoint& sp,
                          const PointAnswers& answers, bool& blocked);
  LightCase lightCase(size_t light, const SurfacePoint& sp, vec3& l, float& d, float& nl) const;
  bool inShadow(size_t light, const SurfacePoint& sp, const vec3& toLight, float distance);
  bool batchedShadow(const PointAnswers& answers, size_t light);
  bool cachedOccluder(size_t light, const Ray& ray);
  void remember(size_t light, uint32_t object);
  void takeCounters();
  void gatherShadowRays(const SurfacePoint* sps, const bool* found, int n, ShadowBatch& out) const;
  void traceShadows(ShadowBatch& batch);
  void traceShadows(ShadowBatch& batch, size_t count);  // its rays [0, count)
  void traceTileReflections(const Ray* rays, const Hit* hits, const bool* found, int n,
                            TileBatch& b, bool reflectedShadows);
  void surfaceInto(const Ray& ray, const Hit& hit, SurfacePoint& sp) const;

  FrameShared f_;
  RenderStats stats_;
  TraceCounters counters_;
  std::vector<std::vector<uint32_t>> cache_;  // per light: recent occluders, most recent first
  TileBatch batch_;
  std::unique_ptr<TileRays> tileRays_ = std::make_unique<TileRays>();
};

}  // namespace tt
