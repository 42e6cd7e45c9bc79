// Up to 16 rays as SIMD lanes (simd::f16), for the BVH's packet traversals: the 4-wide node's
// slab test, and the ray/sphere and ray/plane tests of core/intersect.h on every lane at once.
// The lane tests do the scalar functions' operations in the same order (glm::dot is
// (x + y) + z; the build has no FMA contraction), so each lane's answer is the scalar one's
// bit for bit: a packet path gives the single-ray path's hits.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "backends/common/lane_sphere.h"
#include "backends/common/simd_records.h"
#include "backends/thesis/bvh_build.h"
#include "core/bounds.h"
#include "core/intersect.h"
#include "core/math.h"

namespace tt {

// Ize 2013, "Robust BVH ray traversal": scaling the far distances by 1 + 2 gamma(3) makes the
// float slab test conservative (as intersectBox in core/bounds.h).
constexpr float kFarPad = 1.0f + 2.0f * gammaBound(3);

static_assert(sizeof(Ray) == 8 * sizeof(float) && offsetof(Ray, dir) == 3 * sizeof(float) &&
                  offsetof(Ray, tMin) == 6 * sizeof(float) &&
                  offsetof(Ray, tMax) == 7 * sizeof(float),
              "Lanes16 gathers a Ray as eight floats");

// Idle lanes (m < 16) repeat the last ray; callers mask them off.
struct Lanes16 {
  simd::f16 ox, oy, oz, dx, dy, dz, ix, iy, iz, tmin;
  unsigned negX = 0, negY = 0, negZ = 0;  // lanes whose reciprocal direction is negative
  // Every lane's reciprocal direction has the same signs (a coherent packet: one camera, a
  // light, a floor's reflections): the near and far box rows are the same for all lanes,
  // nearX..Z (0..2 = lo, 3..5 = hi), and slab<true> needs no per-lane select.
  bool sameSigns = false;
  int nearX = 0, nearY = 1, nearZ = 2;

  // Writes each lane's tMax to tmax (64-byte aligned, 16 floats). The lanes are gathered from
  // the rays (no scalar stores read back as vectors: a store-forwarding stall per load).
  Lanes16(const Ray* r, int m, float* tmax) {
    using namespace simd;
    f16 c[8];
    loadRecords16(&r->org.x, m, c);
    ox = c[0], oy = c[1], oz = c[2], dx = c[3], dy = c[4], dz = c[5], tmin = c[6];
    store16(tmax, c[7]);
    const f16 one = splat16(1.0f);  // IEEE division: 1/d per lane as the scalar 1.0f / d
    ix = one / dx, iy = one / dy, iz = one / dz;
    negX = signMask(ix), negY = signMask(iy), negZ = signMask(iz);
    auto uniform = [](unsigned bits) { return bits == 0 || bits == 0xFFFFu; };
    sameSigns = uniform(negX) && uniform(negY) && uniform(negZ);
    nearX = negX ? 3 : 0, nearY = negY ? 4 : 1, nearZ = negZ ? 5 : 2;
  }

  // Whether every lane's origin == o (vec3's ==: -0 equals 0, NaN equals nothing).
  bool allFrom(const vec3& o) const {
    using namespace simd;
    return (equalMask(ox, splat16(o.x)) & equalMask(oy, splat16(o.y)) &
            equalMask(oz, splat16(o.z))) == 0xFFFFu;
  }

  // The lanes whose ray enters child c of n before `far` (padded, Ize 2013), and their entries.
  // kSameSigns (only when sameSigns): the rows picked once for the packet, the same values as
  // the per-lane selects.
  // (Always inlined: with SSE's four quarters GCC called it, 11% of that path's instructions.)
  template <bool kSameSigns = false>
  [[gnu::always_inline]] unsigned slab(const bvh::Node4& n, int c, const simd::f16& far,
                                       simd::f16& entry) const {
    using namespace simd;
    f16 nx, ny, nz, fx, fy, fz;
    if constexpr (kSameSigns) {
      nx = (splat16(n.b[nearX][c]) - ox) * ix, fx = (splat16(n.b[(nearX + 3) % 6][c]) - ox) * ix;
      ny = (splat16(n.b[nearY][c]) - oy) * iy, fy = (splat16(n.b[(nearY + 3) % 6][c]) - oy) * iy;
      nz = (splat16(n.b[nearZ][c]) - oz) * iz, fz = (splat16(n.b[(nearZ + 3) % 6][c]) - oz) * iz;
    } else {
      const f16 t0x = (splat16(n.b[0][c]) - ox) * ix, t1x = (splat16(n.b[3][c]) - ox) * ix;
      const f16 t0y = (splat16(n.b[1][c]) - oy) * iy, t1y = (splat16(n.b[4][c]) - oy) * iy;
      const f16 t0z = (splat16(n.b[2][c]) - oz) * iz, t1z = (splat16(n.b[5][c]) - oz) * iz;
      nx = select(negX, t1x, t0x), fx = select(negX, t0x, t1x);
      ny = select(negY, t1y, t0y), fy = select(negY, t0y, t1y);
      nz = select(negZ, t1z, t0z), fz = select(negZ, t0z, t1z);
    }
    entry = maxNaNFirst(nx, maxNaNFirst(ny, maxNaNFirst(nz, tmin)));
    const f16 exit = minNaNFirst(fx, minNaNFirst(fy, minNaNFirst(fz, far))) * splat16(kFarPad);
    return lessEqualMask(entry, exit);
  }
};

namespace lanes {

// The two roots of each lane's ray with sphere (c, r) (lane_sphere.h's stages on the lanes'
// origins).
inline Roots sphereRoots(SphereMethod method, const Lanes16& L, const vec3& c, float r) {
  using namespace simd;
  const f16 fx = L.ox - splat16(c.x), fy = L.oy - splat16(c.y), fz = L.oz - splat16(c.z);
  const float r2 = r * r;
  const f16 cc = ((fx * fx + fy * fy) + fz * fz) - splat16(r2);  // sphereTerms' c
  return sphereRoots(method, sphereDisc(method, fx, fy, fz, cc, r2, L.dx, L.dy, L.dz), cc);
}

// Per lane: intersectSphere(method, o, d, c, r, tMin, tMax), bit for bit.
inline f16 sphereT(SphereMethod method, const Lanes16& L, const vec3& c, float r, const f16& tmin,
                   const f16& tmax) {
  return rootT(sphereRoots(method, L, c, r), tmin, tmax);
}

// Per lane: intersectSphere(method, k, d, tMin, tMax) for rays from the origin the per-frame terms
// k were made for (§3.1), bit for bit: the same stages on the terms' splats.
inline f16 sphereT(SphereMethod method, const Lanes16& L, const SphereTerms& k, const f16& tmin,
                   const f16& tmax) {
  using namespace simd;
  const f16 fx = splat16(k.f.x), fy = splat16(k.f.y), fz = splat16(k.f.z), cc = splat16(k.c);
  return rootT(sphereRoots(method, sphereDisc(method, fx, fy, fz, cc, k.r2, L.dx, L.dy, L.dz), cc),
               tmin, tmax);
}

// The lanes where intersectSphere(method, o, d, c, r, tMin, tMax) < kInf.
inline unsigned sphereHits(SphereMethod method, const Lanes16& L, const vec3& c, float r,
                           const f16& tmin, const f16& tmax) {
  const Roots k = sphereRoots(method, L, c, r);
  return inside(k.near, tmin, tmax) | inside(k.far, tmin, tmax);
}

// Per lane: intersectPlane(o, d, p, n, tMin, tMax), bit for bit.
inline f16 planeT(const Lanes16& L, const vec3& p, const vec3& n, const f16& tmin,
                  const f16& tmax) {
  using namespace simd;
  const f16 nx = splat16(n.x), ny = splat16(n.y), nz = splat16(n.z);
  const f16 denom = (nx * L.dx + ny * L.dy) + nz * L.dz;
  const f16 t =
      (((splat16(p.x) - L.ox) * nx + (splat16(p.y) - L.oy) * ny) + (splat16(p.z) - L.oz) * nz) /
      denom;
  const unsigned ok = ~equalMask(denom, splat16(0.0f)) & inside(t, tmin, tmax);
  return select(ok, t, splat16(kInf));
}

}  // namespace lanes
}  // namespace tt
