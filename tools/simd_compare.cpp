// One kernel two ways (issue 20 item 3): the robust ray/sphere test on packets of 16 rays, the
// closest root per ray over every sphere, written with src/backends/common/simd.h's f16 (the
// lanes/lane_sphere.h functions the BVH packets use) and with Google Highway (static dispatch:
// the best target the -march allows). Both do the same IEEE operations per lane, so the closest
// roots agree bit for bit (checked). Built and run by tools/simd_compare.sh at several -march.
#include <hwy/highway.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "backends/common/lane_sphere.h"

namespace hn = hwy::HWY_NAMESPACE;

namespace {

constexpr int kRays = 16 * 256;  // 256 packets
constexpr int kSpheres = 64;

struct Data {
  alignas(64) float ox[kRays], oy[kRays], oz[kRays], dx[kRays], dy[kRays], dz[kRays];
  std::vector<float> cx, cy, cz, r;
};

void fill(Data& d) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < kRays; ++i) {
    d.ox[i] = 0.1f * u(rng), d.oy[i] = 0.1f * u(rng), d.oz[i] = -20.0f;
    const float x = 0.4f * u(rng), y = 0.4f * u(rng), z = 1.0f;
    const float s = 1.0f / std::sqrt(x * x + y * y + z * z);
    d.dx[i] = x * s, d.dy[i] = y * s, d.dz[i] = z * s;
  }
  for (int k = 0; k < kSpheres; ++k) {
    d.cx.push_back(8.0f * u(rng)), d.cy.push_back(8.0f * u(rng)), d.cz.push_back(10.0f * u(rng));
    d.r.push_back(0.5f + 0.5f * (u(rng) + 1.0f));
  }
}

// simd.h: f16 through lanes::sphereDisc / sphereRoots / rootT.
void closestF16(const Data& d, float* out) {
  using namespace tt::simd;
  for (int p = 0; p < kRays; p += 16) {
    const f16 ox = load16(d.ox + p), oy = load16(d.oy + p), oz = load16(d.oz + p);
    const f16 dx = load16(d.dx + p), dy = load16(d.dy + p), dz = load16(d.dz + p);
    const f16 tmin = splat16(1e-4f), tmax = splat16(tt::kInf);
    f16 best = splat16(tt::kInf);
    for (int k = 0; k < kSpheres; ++k) {
      const f16 fx = ox - splat16(d.cx[k]), fy = oy - splat16(d.cy[k]), fz = oz - splat16(d.cz[k]);
      const float r2 = d.r[k] * d.r[k];
      const f16 cc = ((fx * fx + fy * fy) + fz * fz) - splat16(r2);
      const tt::lanes::SphereDisc s =
          tt::lanes::sphereDisc(tt::SphereMethod::Robust, fx, fy, fz, cc, r2, dx, dy, dz);
      const f16 t =
          tt::lanes::rootT(tt::lanes::sphereRoots(tt::SphereMethod::Robust, s, cc), tmin, tmax);
      best = select(lessMask(t, best), t, best);
    }
    store16(out + p, best);
  }
}

// Highway: the same operations in its vectors of Lanes(d) floats, 16 / Lanes(d) at a time.
void closestHwy(const Data& D, float* out) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const size_t L = hn::Lanes(d);
  for (int p = 0; p < kRays; p += 16)
    for (size_t q = 0; q < 16; q += L) {
      const size_t i = size_t(p) + q;
      const V ox = hn::Load(d, D.ox + i), oy = hn::Load(d, D.oy + i), oz = hn::Load(d, D.oz + i);
      const V dx = hn::Load(d, D.dx + i), dy = hn::Load(d, D.dy + i), dz = hn::Load(d, D.dz + i);
      const V tmin = hn::Set(d, 1e-4f), tmax = hn::Set(d, tt::kInf), zero = hn::Zero(d);
      V best = hn::Set(d, tt::kInf);
      for (int k = 0; k < kSpheres; ++k) {
        const V fx = ox - hn::Set(d, D.cx[k]), fy = oy - hn::Set(d, D.cy[k]),
                fz = oz - hn::Set(d, D.cz[k]);
        const float r2 = D.r[k] * D.r[k];
        const V cc = ((fx * fx + fy * fy) + fz * fz) - hn::Set(d, r2);
        const V b = hn::Neg((fx * dx + fy * dy) + fz * dz);
        const V px = fx + b * dx, py = fy + b * dy, pz = fz + b * dz;
        const V disc = hn::Set(d, r2) - ((px * px + py * py) + pz * pz);
        const V root = hn::Sqrt(disc);
        const V qv = b + hn::CopySign(root, b);
        const auto qzero = hn::Eq(qv, zero);
        const V t0 = hn::IfThenElse(qzero, zero, cc / qv), t1 = hn::IfThenElse(qzero, zero, qv);
        const auto swap = hn::Gt(t0, t1);
        const V nearT = hn::IfThenElse(swap, t1, t0), farT = hn::IfThenElse(swap, t0, t1);
        const auto inNear = hn::And(hn::Gt(nearT, tmin), hn::Lt(nearT, tmax));
        const auto inFar = hn::And(hn::Gt(farT, tmin), hn::Lt(farT, tmax));
        const V t =
            hn::IfThenElse(inNear, nearT, hn::IfThenElse(inFar, farT, hn::Set(d, tt::kInf)));
        best = hn::IfThenElse(hn::Lt(t, best), t, best);
      }
      hn::Store(best, d, out + i);
    }
}

template <class F>
double medianNs(F f, const Data& d, float* out) {
  std::vector<double> ns;
  for (int round = 0; round < 31; ++round) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int rep = 0; rep < 20; ++rep) f(d, out);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ns.push_back(s * 1e9 / (20.0 * kRays * kSpheres));
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}

}  // namespace

int main() {
  static Data d;
  fill(d);
  static float a[kRays], b[kRays];
  const double f16ns = medianNs(closestF16, d, a), hwyns = medianNs(closestHwy, d, b);
  const bool same = std::memcmp(a, b, sizeof a) == 0;
  int hits = 0;
  for (float t : a) hits += t < tt::kInf;
  std::printf(
      "%-12s simd.h f16 %.3f ns/test  Highway (%s, %zu lanes) %.3f ns/test  Highway/f16 %.2f  "
      "same roots: %s (%d of %d rays hit)\n",
      TT_MARCH_NAME, f16ns, hwy::TargetName(HWY_STATIC_TARGET), hn::Lanes(hn::ScalableTag<float>()),
      hwyns, hwyns / f16ns, same ? "yes" : "NO", hits, kRays);
  return same ? 0 : 1;
}
