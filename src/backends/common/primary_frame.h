// The thesis's per-frame primary-ray optimizations, shared by every hand-written structure:
// per-frame sphere terms (§3.1), view frustum culling with Bloom's cone pre-test (§5.3) and
// projective extents, plain or depth-sorted with early exit (§6.1), and binned per screen tile
// (projectionextents.binned: each 16x16-pixel bin lists the spheres whose rectangle overlaps it,
// and a row of 16 primary rays is tested in SIMD lanes against its bin's spheres, then the
// planes, on the per-frame terms; a lane is left out of a sphere nearer than the sphere's depth).
// When any is on, a tile of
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

// The frame options (scene/options.h) with what primary_frame asks of them.
struct PrimaryOptions : FrameOptions {
  explicit PrimaryOptions(const Options& options) : FrameOptions(options.frame) {}
  // projectionextents.binned 1 or auto: per screen tile, 16 rays in lanes.
  bool binnedOn() const { return binned != BinnedExtents::Off; }
  bool any() const { return precompute || cull || extents; }
  // projectionextents.binned=auto: the binned extents for a frame of `pixels` when the scene has
  // at most a sixteenth as many spheres, else the structure's own packets answer the primary
  // tiles. The bins' set-up is one thread's, per sphere and per bin a rectangle covers; it grows
  // faster than the primary rays' saving: 1e5 random spheres, 2 threads, set-up +4-22 ms against
  // primary -2-21 ms at 640x480, set-up +36-50 ms at 1280x720 (noisy, loaded machine).
  static bool binsPay(size_t spheres, size_t pixels) { return spheres <= pixels / 16; }
};

class PrimaryFrame final : public FrameData {
 public:
  PrimaryFrame(const Scene& scene, const Primitives& prims, const PrimaryOptions& opt,
               const FrameView& view);
  // Closest hits of one tile's primary rays; rays not from the eye go through `backend`.
  void intersectTile(const Backend& backend, const Ray* rays, Hit* hits, bool* found, int n,
                     TraceCounters* counters) const;
  // projectionextents.binned: up to 16 rays (m) from the eye within one bin, in SIMD lanes.
  // False (nothing written) when a ray is not from the eye or the rays span more than one bin
  // (intersectTile then answers them one by one).
  bool binnedPacket(const Ray* rays, Hit* hits, bool* found, int m, TraceCounters* counters) const;

  // For a structure that answers the primary tiles in its own packets (without extents): the
  // eye and the per-sphere terms (§3.1: empty unless primary.precompute). (Frustum culling needs
  // nothing of the frame there: a tree's traversal never reaches a sphere outside the view.)
  bool extentsOn() const { return opt_.extents; }
  bool binnedOn() const { return opt_.extents && opt_.binnedOn(); }
  const FrameView& view() const { return view_; }
  const std::vector<SphereTerms>& terms() const { return terms_; }

 private:
  bool test(const Ray& ray, uint32_t i, Hit& best) const;
  bool testTie(const Ray& ray, uint32_t i, Hit& best) const;
  bool visibleLoop(const Ray& ray, Hit& hit, TraceCounters* counters) const;
  void extentsTile(const Backend& backend, const Ray* rays, Hit* hits, bool* found, int n,
                   TraceCounters* counters) const;
  void binExtents();

  // One sphere of a screen bin (projectionextents.binned): its rectangle and its per-frame terms
  // for rays from the eye (§3.1), copied into every bin its rectangle overlaps.
  struct BinSphere {
    float fx, fy, fz, c, r2, depth;  // SphereTerms (f = eye - centre), ScreenRect::depth
    int32_t x0, y0, x1, y1;          // ScreenRect bounds
    uint32_t object;
    uint32_t precise;  // tested in double (Primitives::isPrecise): lane by lane
  };
  struct PlaneTerms {
    float nx, ny, nz, num;  // the normal, dot(point - eye, normal)
  };

  const Primitives& prims_;
  PrimaryOptions opt_;
  FrameView view_;
  std::vector<SphereTerms> terms_;
  std::vector<uint32_t> visible_;
  std::vector<ScreenRect> rects_;
  bool rectsSorted_ = false;  // rects_ by depth (projectionextents.sorted, not binned)
  // Bins of kBin x kBin pixels (the renderer's tiles), row-major, gridW_ x gridH_: bin b holds
  // bins_[binStart_[b] .. binStart_[b + 1]), in rects_ order (index or depth order).
  int gridW_ = 0, gridH_ = 0;
  std::vector<uint32_t> binStart_;
  std::vector<BinSphere> bins_;
  std::vector<PlaneTerms> planes_;
};

// What every hand-written structure shares: the primitives, and the per-frame primary-ray
// options. beginFrame makes a PrimaryFrame when one of them is on (else an empty frame), and a
// primary tile of such a frame is answered from it; every other batch goes to the structure's
// own intersectBatch (by default one intersect per ray).
class StructureBackend : public Backend {
 public:
  StructureBackend(const Scene& scene, const Options& options);
  std::unique_ptr<FrameData> beginFrame(const FrameView& view) const final;
  void intersectMany(const Ray* rays, Hit* hits, bool* found, int n, const RayBatch& batch,
                     TraceCounters* counters) const final;

 protected:
  virtual void intersectBatch(const Ray* rays, Hit* hits, bool* found, int n,
                              TraceCounters* counters) const;
  // A primary tile of a frame without extents, in the structure's own packets with the frame's
  // terms and culling; false (nothing written) leaves it to the frame's loop.
  virtual bool primaryPackets(const PrimaryFrame& /*frame*/, const Ray* /*rays*/, Hit* /*hits*/,
                              bool* /*found*/, int /*n*/, TraceCounters* /*counters*/) const {
    return false;
  }
  // Whether primaryPackets answers (the structure traces 16-ray packets): then §6.1's extents
  // run binned in lanes too (projectionextents.binned 0 acts as auto), not ray by ray.
  virtual bool hasPrimaryPackets() const { return false; }

  const Scene& scene_;
  Primitives prims_;

 private:
  PrimaryOptions primary_;
};

}  // namespace tt
