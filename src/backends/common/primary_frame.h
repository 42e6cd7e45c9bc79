// The thesis's per-frame primary-ray optimizations, shared by every hand-written structure:
// per-frame sphere terms (§3.1), view frustum culling with Bloom's cone pre-test (§5.3) and
// projective extents, plain or depth-sorted with early exit (§6.1). When any is on, a tile of
// primary rays is answered from the frame's visible set or screen rectangles (a screen-space
// structure of its own) whatever hierarchy the backend keeps for secondary rays; the hits are
// exactly those of Backend::intersect (smallest t, ties to the lowest object id).
#pragma once

#include <memory>
#include <vector>

#include "backends/backend.h"
#include "backends/common/extents.h"
#include "backends/common/primitives.h"

namespace tt {

struct PrimaryOptions {
  bool precompute = false;  // §3.1 primary.precompute
  bool cull = false;        // §5.3 viewfrustumculling.use
  bool cone = true;         // Bloom's cone pre-test (viewfrustumculling.cone)
  bool extents = false;     // §6.1 projectionextents.value
  bool sorted = false;      // §6.1 projectionextents.sorted
  explicit PrimaryOptions(const Config& config);
  bool any() const { return precompute || cull || extents; }
};

class PrimaryFrame final : public FrameData {
 public:
  PrimaryFrame(const Scene& scene, const Primitives& prims, const PrimaryOptions& opt,
               const FrameView& view);
  // Closest hits of one tile's primary rays; rays not from the eye go through `backend`.
  void intersectTile(const Backend& backend, const Ray* rays, Hit* hits, bool* found, int n,
                     TraceCounters* counters) const;

 private:
  bool test(const Ray& ray, uint32_t i, Hit& best) const;
  bool testTie(const Ray& ray, uint32_t i, Hit& best) const;
  bool visibleLoop(const Ray& ray, Hit& hit, TraceCounters* counters) const;
  void extentsTile(const Backend& backend, const Ray* rays, Hit* hits, bool* found, int n,
                   TraceCounters* counters) const;

  const Primitives& prims_;
  PrimaryOptions opt_;
  FrameView view_;
  std::vector<SphereTerms> terms_;
  std::vector<uint32_t> visible_;
  std::vector<ScreenRect> rects_;
};

// beginFrame for a hand-written structure: a PrimaryFrame when a per-frame option is on, else
// an empty frame (the structure answers primary rays itself).
std::unique_ptr<FrameData> beginPrimaryFrame(const Scene& scene, const Primitives& prims,
                                             const PrimaryOptions& opt, const FrameView& view);
// The PrimaryFrame of a primary-tile batch, nullptr for any other batch.
const PrimaryFrame* primaryFrameOf(const RayBatch& batch);

}  // namespace tt
