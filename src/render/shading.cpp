#include "render/shading.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>

#include "backends/common/simd_records.h"
#include "core/pow.h"

namespace tt {

bool receivesShadow(const Scene& scene, uint32_t object) {
  return scene.isPlane(object) ? scene.plane(object).receiveShadow
                               : scene.spheres[object].receiveShadow;
}

void LightLanes::resize(size_t lights) {
  const size_t n = lights * size_t(kMaxShadePoints);
  d.resize(n), lx.resize(n), ly.resize(n), lz.resize(n), nl.resize(n), state.resize(n);
}

namespace {

constexpr int kSphereFloats = sizeof(Sphere) / sizeof(float);
constexpr int kMaterialFloats = sizeof(Material) / sizeof(float);

// Lanes k0.. of a group of objects, not all one: each sphere lane's record (centre, radius,
// material, flags: its first 8 floats) and each lane's material terms by the record transposes of
// simd_records.h (whole-record loads, whole-lane stores), then the few plane lanes one by one
// (lanes above `spheres`). The same values as hitShape's and the material's.
void loadObjectLanes(const Scene& scene, bool shadows, const uint32_t* object, bool anyPlane,
                     int k0, HitLanes& L, ShadePoints& out) {
  static_assert(sizeof(Sphere) % sizeof(float) == 0 && sizeof(Material) % sizeof(float) == 0);
  static_assert(offsetof(Sphere, radius) == 12 && offsetof(Sphere, material) == 16);
  static_assert(offsetof(Sphere, receiveShadow) >= 20 && offsetof(Sphere, receiveShadow) < 24);
  static_assert(std::endian::native == std::endian::little);  // the flag's byte in its word
  // ambient, diffuse, specular, shininess, reflection: 11 floats in a row, inside the record
  static_assert(sizeof(Color) == 3 * sizeof(float));
  static_assert(offsetof(Material, diffuse) == offsetof(Material, ambient) + 12 &&
                offsetof(Material, specular) == offsetof(Material, ambient) + 24 &&
                offsetof(Material, shininess) == offsetof(Material, ambient) + 36 &&
                offsetof(Material, reflection) == offsetof(Material, ambient) + 40 &&
                offsetof(Material, reflection) + 4 <= sizeof(Material));
  constexpr int kReceiveShift = 8 * (offsetof(Sphere, receiveShadow) - 20);
  const uint32_t spheres = uint32_t(scene.spheres.size());
  alignas(64) int32_t off[kSurfaceLanes];
  for (int j = 0; j < kSurfaceLanes; ++j)  // (a plane lane reads sphere 0, then is rewritten)
    off[j] = object[j] < spheres ? int32_t(object[j]) * kSphereFloats : 0;
  simd::f16 c[8];
  if (spheres > 0) {
    simd::loadRecordsAt(&scene.spheres[0].center.x, off, c);
  } else {
    for (simd::f16& v : c) v = simd::splat16(0.0f);
  }
  simd::store16(L.cx, c[0]), simd::store16(L.cy, c[1]), simd::store16(L.cz, c[2]);
  simd::store16(L.r, c[3]);
  alignas(64) float materialBits[kSurfaceLanes], flagBits[kSurfaceLanes];
  simd::store16(materialBits, c[4]), simd::store16(flagBits, c[5]);
  const int32_t receive = int32_t(shadows);
  for (int j = 0; j < kSurfaceLanes; ++j) {
    L.qx[j] = L.qy[j] = L.qz[j] = 0.0f, L.plane[j] = 0;
    const uint32_t flags = std::bit_cast<uint32_t>(flagBits[j]);
    out.receive[k0 + j] = receive & int32_t((flags >> kReceiveShift) & 0xffu ? 1 : 0);
    off[j] = int32_t(std::bit_cast<uint32_t>(materialBits[j]));
  }
  if (anyPlane)
    for (int j = 0; j < kSurfaceLanes; ++j) {
      if (object[j] < spheres) continue;
      const HitShape sh = hitShape(scene, SphereMethod::Robust, object[j]);  // (a plane's)
      L.cx[j] = sh.cx, L.cy[j] = sh.cy, L.cz[j] = sh.cz, L.r[j] = sh.r;
      L.qx[j] = sh.qx, L.qy[j] = sh.qy, L.qz[j] = sh.qz, L.plane[j] = sh.plane;
      out.receive[k0 + j] = receive & int32_t(receivesShadow(scene, object[j]));
      off[j] = int32_t(scene.materialOf(object[j]));
    }
  for (int j = 0; j < kSurfaceLanes; ++j) off[j] *= kMaterialFloats;
  // ambient from its first float; diffuse, specular, shininess and reflection: 8 floats in a row
  const Material& m0 = scene.materials[0];
  simd::loadRecordsAt(&m0.ambient.r, off, c);
  simd::store16(out.ar + k0, c[0]), simd::store16(out.ag + k0, c[1]);
  simd::store16(out.ab + k0, c[2]);
  simd::loadRecordsAt(&m0.diffuse.r, off, c);
  simd::store16(out.dr + k0, c[0]), simd::store16(out.dg + k0, c[1]);
  simd::store16(out.db + k0, c[2]), simd::store16(out.sr + k0, c[3]);
  simd::store16(out.sg + k0, c[4]), simd::store16(out.sb + k0, c[5]);
  simd::store16(out.shininess + k0, c[6]), simd::store16(out.reflection + k0, c[7]);
}

}  // namespace

void loadShadePoints(const Scene& scene, const RenderOptions& s, const Ray* rays, const Hit* hits,
                     const bool* found, int n, ShadePoints& out) {
  assert(n <= kMaxShadePoints);
  // loadObjectLanes' float offsets are int32: 134M spheres and 107M materials at most, above what
  // the loaders and bench --scale make (2e6 and 1e8 spheres, a palette of materials).
  if (scene.spheres.size() > size_t(INT32_MAX / kSphereFloats) ||
      scene.materials.size() > size_t(INT32_MAX / kMaterialFloats)) [[unlikely]]
    throw std::length_error("shading lanes: more spheres or materials than int32 offsets reach");
  const bool lanes = s.offset == OffsetMethod::ErrorBound, shadows = s.shadows;
  int count = 0;  // the found points' rows, in order (without a branch per point)
  int i0 = 0;
  for (; i0 + 8 <= n; i0 += 8) {  // eight at a time where all eight were found (the common case)
    uint64_t eight;
    std::memcpy(&eight, found + i0, sizeof eight);
    if (eight == 0x0101010101010101ull) {
      for (int j = 0; j < 8; ++j) out.index[count + j] = i0 + j;
      count += 8;
      continue;
    }
    for (int i = i0; i < i0 + 8; ++i) out.index[count] = i, count += int(found[i]);
  }
  for (int i = i0; i < n; ++i) out.index[count] = i, count += int(found[i]);
  HitLanes L;  // every lane read is written first (the rays, t and shapes; padHitLanes)
  int single[kSurfaceLanes], singles = 0;  // lanes surfacePointInto fills (precise spheres)
  uint32_t last = UINT32_MAX;  // neighbouring points mostly hit one object: its lookups once
  struct {
    Color ambient, diffuse, specular;
    float shininess, reflection;
  } m{};  // the material's terms copied, so that the stores into `out` cannot alias them
  int32_t receive = 0;
  HitShape shape{};
  const auto lookup = [&](uint32_t object) {
    if (object == last) return;
    last = object;
    const Material& mat = scene.materials[scene.materialOf(object)];
    m = {mat.ambient, mat.diffuse, mat.specular, mat.shininess, mat.reflection};
    receive = shadows && receivesShadow(scene, object);
    shape = hitShape(scene, s.sphereMethod, object);
  };
  // Sixteen points at a time (lanes k0..k0 + 15; those past count are padding, rewritten below).
  for (int k0 = 0; k0 < count; k0 += kSurfaceLanes) {
    const int nk = std::min(kSurfaceLanes, count - k0);
    // the rows of lanes k0.., those past nk repeating the last (padding, rewritten below); most
    // often sixteen rows in a row (a run: whole-vector loads, no gathers or lane extracts)
    alignas(64) int index[kSurfaceLanes];
    const bool run = nk == kSurfaceLanes && out.index[k0 + nk - 1] - out.index[k0] == nk - 1;
    if (run)
      std::copy_n(out.index + k0, kSurfaceLanes, index);
    else
      for (int j = 0; j < kSurfaceLanes; ++j) index[j] = out.index[k0 + std::min(j, nk - 1)];
    uint32_t* __restrict object = out.object + k0;
    {  // the rays (addHitLane's values), transposed from whole-record loads
      static_assert(sizeof(Ray) == 8 * sizeof(float));
      simd::f16 c[8];
      if (run) {
        simd::loadRecords16(&rays[index[0]].org.x, c);
      } else {
        alignas(64) int32_t off[kSurfaceLanes];
        for (int j = 0; j < kSurfaceLanes; ++j) off[j] = 8 * index[j];
        simd::loadRecordsAt(&rays[0].org.x, off, c);
      }
      simd::store16(L.ox, c[0]), simd::store16(L.oy, c[1]), simd::store16(L.oz, c[2]);
      simd::store16(L.dx, c[3]), simd::store16(L.dy, c[4]), simd::store16(L.dz, c[5]);
    }
    // the hits, and the lanes' smallest and largest object (one object in every lane? any
    // plane?) from the same registers (reading object[] back at once stalls: the stores have not
    // left the core)
    uint32_t low = UINT32_MAX, high = 0;
    if (run) {
      const Hit* __restrict h = hits + index[0];
#pragma GCC unroll 1  // (a loop the vectorizer takes: unrolled, it stays 16 scalar steps)
      for (int j = 0; j < kSurfaceLanes; ++j) {
        const uint32_t o = h[j].object;
        L.t[j] = h[j].t, object[j] = o;
        low = o < low ? o : low, high = o > high ? o : high;
      }
    } else {
      for (int j = 0; j < kSurfaceLanes; ++j) {
        const Hit& h = hits[index[j]];
        L.t[j] = h.t, object[j] = h.object;
        low = h.object < low ? h.object : low, high = h.object > high ? h.object : high;
      }
    }
    const bool same = low == high;
    L.n = nk;
    singles = 0;
    if (same) {  // one object in every lane (the common case): its terms as whole-lane stores
      lookup(out.object[k0]);
      const auto fill = [](auto* a, auto v) { std::fill_n(a, kSurfaceLanes, v); };
      fill(out.receive + k0, receive);
      fill(out.ar + k0, m.ambient.r), fill(out.ag + k0, m.ambient.g),
          fill(out.ab + k0, m.ambient.b);
      fill(out.dr + k0, m.diffuse.r), fill(out.dg + k0, m.diffuse.g),
          fill(out.db + k0, m.diffuse.b);
      fill(out.sr + k0, m.specular.r), fill(out.sg + k0, m.specular.g);
      fill(out.sb + k0, m.specular.b);
      fill(out.shininess + k0, m.shininess), fill(out.reflection + k0, m.reflection);
      fill(L.cx, shape.cx), fill(L.cy, shape.cy), fill(L.cz, shape.cz), fill(L.r, shape.r);
      fill(L.qx, shape.qx), fill(L.qy, shape.qy), fill(L.qz, shape.qz);
      fill(L.plane, shape.plane);
      if (!shape.lanes || !lanes) [[unlikely]]
        for (int j = 0; j < nk; ++j) single[singles++] = j;
    } else {
      const uint32_t spheres = uint32_t(scene.spheres.size());
      loadObjectLanes(scene, shadows, object, high >= spheres, k0, L, out);
      if (!lanes)
        for (int j = 0; j < nk; ++j) single[singles++] = j;
      else if (s.sphereMethod == SphereMethod::Robust)
        for (int j = 0; j < nk; ++j)
          if (object[j] < spheres && testedInDouble(scene.spheres[object[j]], s.sphereMethod))
              [[unlikely]]
            single[singles++] = j;
    }
    if (lanes) {
      padHitLanes(L);
      surfaceLanes(L);
      std::copy_n(L.px, kSurfaceLanes, out.px + k0), std::copy_n(L.py, kSurfaceLanes, out.py + k0);
      std::copy_n(L.pz, kSurfaceLanes, out.pz + k0), std::copy_n(L.nx, kSurfaceLanes, out.nx + k0);
      std::copy_n(L.ny, kSurfaceLanes, out.ny + k0), std::copy_n(L.nz, kSurfaceLanes, out.nz + k0);
      std::copy_n(L.lx, kSurfaceLanes, out.ox + k0), std::copy_n(L.ly, kSurfaceLanes, out.oy + k0);
      std::copy_n(L.lz, kSurfaceLanes, out.oz + k0);
    }
    std::copy_n(L.dx, kSurfaceLanes, out.vx + k0), std::copy_n(L.dy, kSurfaceLanes, out.vy + k0);
    std::copy_n(L.dz, kSurfaceLanes, out.vz + k0);  // the ray directions (lanes past nk: padding)
    for (int jj = 0; jj < singles; ++jj) {
      const int k = k0 + single[jj], i = out.index[k];
      SurfacePoint sp;
      surfacePointInto(scene, s.sphereMethod, s.offset, s.offsetEpsilon, rays[i], hits[i], sp);
      out.px[k] = sp.p.x, out.py[k] = sp.p.y, out.pz[k] = sp.p.z;
      out.nx[k] = sp.normal.x, out.ny[k] = sp.normal.y, out.nz[k] = sp.normal.z;
      out.ox[k] = sp.leave.x, out.oy[k] = sp.leave.y, out.oz[k] = sp.leave.z;
    }
  }
  int k = count;
  out.n = count;
  out.padded = (count + kShadeLanes - 1) / kShadeLanes * kShadeLanes;
  for (; k < out.padded; ++k) {  // finite inputs, results dropped
    out.index[k] = -1, out.object[k] = 0, out.receive[k] = 0;
    out.px[k] = out.py[k] = out.pz[k] = out.nx[k] = out.ny[k] = out.nz[k] = 0.0f;
    out.vx[k] = out.vy[k] = out.vz[k] = 0.0f;
    out.ar[k] = out.ag[k] = out.ab[k] = out.dr[k] = out.dg[k] = out.db[k] = 0.0f;
    out.sr[k] = out.sg[k] = out.sb[k] = 0.0f;
    out.ox[k] = out.oy[k] = out.oz[k] = out.reflection[k] = 0.0f;
    out.shininess[k] = 1.0f;
  }
}

namespace {

static_assert(kLaneAmbientOnly == 0 && kLaneLit == 1 && kLaneNeedsShadowRay == 2);

// lightCase per lane for one light at (Lx, Ly, Lz) (restrict parameters: GCC honours them on a
// function's parameters, so the loop vectorizes without alias checks).
void lightCaseLanes(const ShadePoints& pts, int np, float Lx, float Ly, float Lz, float range,
                    const uint32_t* __restrict reaches, uint32_t bit, float* __restrict D,
                    float* __restrict LX, float* __restrict LY, float* __restrict LZ,
                    float* __restrict NL, int32_t* __restrict state) {
  for (int k = 0; k < np; ++k) {
    const float tx = Lx - pts.px[k], ty = Ly - pts.py[k], tz = Lz - pts.pz[k];
    const float d = std::sqrt(tx * tx + ty * ty + tz * tz);
    const float lx = tx / d, ly = ty / d, lz = tz / d;
    const float nl = pts.nx[k] * lx + pts.ny[k] * ly + pts.nz[k] * lz;
    const int32_t ambient = int32_t((reaches[k] & bit) == 0) | int32_t(d > range) |
                            int32_t(d == 0.0f) | int32_t(nl <= 0.0f);  // 32-bit lanes throughout
    D[k] = d, LX[k] = lx, LY[k] = ly, LZ[k] = lz, NL[k] = nl;
    // AmbientOnly (0), else NeedsShadowRay for a receiving object, else Lit (receive is 0 or 1),
    // as arithmetic: at -march=x86-64-v2 GCC kept the choice as a branch (no vectorized loop)
    state[k] = (1 - ambient) * (kLaneLit + pts.receive[k]);
  }
}

}  // namespace

void lightLanes(const Scene& scene, const RenderOptions& s, const LightReach& reach,
                const ShadePoints& pts, LightLanes& out) {
  const bool ranged = s.lightRangeChecking && reach.enabled();
  // Tracer::lights: out of range (or no light reaches the object) adds the ambient term only,
  // and so does a light with zero diffuse and specular (analysis: skipDarkLights). Which lights
  // reach lane k: bit l of reaches[k] (up to 32 lights), else bit 0 of it per light.
  alignas(64) uint32_t reaches[kMaxShadePoints];
  const int n = pts.n, np = pts.padded;
  const size_t nl = scene.lights.size();
  const bool masks = nl <= 32;
  if (masks) {
    if (ranged)
      for (int k = 0; k < n; ++k) reaches[k] = reach.mask(pts.object[k]);
    else
      std::fill_n(reaches, n, ~0u);
    for (int k = n; k < np; ++k) reaches[k] = 0;
  }
  for (size_t li = 0; li < nl; ++li) {
    const Light& light = scene.lights[li];
    const size_t base = li * size_t(kMaxShadePoints);
    const bool dark =
        s.skipDarkLights && light.diffuse == Color(0.0f) && light.specular == Color(0.0f);
    if (!masks) {
      for (int k = 0; k < n; ++k)
        reaches[k] = !ranged || (reach.anyLight(pts.object[k]) && reach.reaches(pts.object[k], li));
      for (int k = n; k < np; ++k) reaches[k] = 0;
    }
    const uint32_t bit = dark ? 0u : masks ? 1u << li : 1u;
    lightCaseLanes(pts, np, light.position.x, light.position.y, light.position.z, light.range,
                   reaches, bit, out.d.data() + base, out.lx.data() + base, out.ly.data() + base,
                   out.lz.data() + base, out.nl.data() + base, out.state.data() + base);
  }
}

void phongLanes(const Scene& scene, const LightLanes& terms, ShadePoints& pts) {
  alignas(64) float rvs[kMaxShadePoints], pw[kMaxShadePoints];
  [[maybe_unused]] const int n = pts.n;  // (the assert below)
  const int np = pts.padded;
  for (int k = 0; k < np; ++k) pts.cr[k] = pts.cg[k] = pts.cb[k] = 0.0f;  // Color c(0.0f)
  for (size_t li = 0; li < scene.lights.size(); ++li) {
    const Light& light = scene.lights[li];
    const size_t base = li * size_t(kMaxShadePoints);
    const float* __restrict D = terms.d.data() + base;
    const float* __restrict LX = terms.lx.data() + base;
    const float* __restrict LY = terms.ly.data() + base;
    const float* __restrict LZ = terms.lz.data() + base;
    const float* __restrict NL = terms.nl.data() + base;
    const int32_t* __restrict state = terms.state.data() + base;
    const float Lar = light.ambient.r, Lag = light.ambient.g, Lab = light.ambient.b;
    int32_t anyLit = 0;
    for (int k = 0; k < np; ++k) anyLit |= state[k];
    if (anyLit == 0) {  // the light adds only its ambient term at every lane of this batch
      for (int k = 0; k < np; ++k) {
        pts.cr[k] += Lar * pts.ar[k], pts.cg[k] += Lag * pts.ag[k], pts.cb[k] += Lab * pts.ab[k];
      }
      continue;
    }
    // lightContribution's r·v: r = reflect(-l, N), rv = max(0, r·(-v)).
    for (int k = 0; k < np; ++k) {
      const float mlx = -LX[k], mly = -LY[k], mlz = -LZ[k];
      const float dn = pts.nx[k] * mlx + pts.ny[k] * mly + pts.nz[k] * mlz;
      const float rx = mlx - pts.nx[k] * dn * 2.0f, ry = mly - pts.ny[k] * dn * 2.0f,
                  rz = mlz - pts.nz[k] * dn * 2.0f;
      const float rv = rx * -pts.vx[k] + ry * -pts.vy[k] + rz * -pts.vz[k];
      rvs[k] = 0.0f < rv ? rv : 0.0f;  // std::max(0.0f, rv)
    }
    // lightContribution's r·v^shininess at every lane (the same function, so the same bits); a
    // lane's value is used only where it is lit and rv > 0.
    for (int k = 0; k < np; ++k) pw[k] = powPositive(rvs[k], pts.shininess[k]);
    const float Ldr = light.diffuse.r, Ldg = light.diffuse.g, Ldb = light.diffuse.b;
    const float Lsr = light.specular.r, Lsg = light.specular.g, Lsb = light.specular.b;
    const float ac = light.attConstant, al = light.attLinear, aq = light.attQuadric;
    for (int k = 0; k < np; ++k) {
      assert(k >= n || state[k] != kLaneNeedsShadowRay);
      const float cr = Lar * pts.ar[k], cg = Lag * pts.ag[k], cb = Lab * pts.ab[k];
      const float d = D[k], nl = NL[k];
      const float att = 1.0f / (ac + al * d + aq * d * d);
      // Both sides of each choice computed, then selected without a branch (blend), so the
      // loop vectorizes; a lane's dropped side may be anything, even NaN.
      const bool spec = rvs[k] > 0.0f;
      const float specr = blend(spec, Lsr * pts.sr[k] * pw[k], 0.0f);
      const float specg = blend(spec, Lsg * pts.sg[k] * pw[k], 0.0f);
      const float specb = blend(spec, Lsb * pts.sb[k] * pw[k], 0.0f);
      const bool lit = state[k] == kLaneLit;
      pts.cr[k] += blend(lit, cr + att * (Ldr * pts.dr[k] * nl + specr), cr);
      pts.cg[k] += blend(lit, cg + att * (Ldg * pts.dg[k] * nl + specg), cg);
      pts.cb[k] += blend(lit, cb + att * (Ldb * pts.db[k] * nl + specb), cb);
    }
  }
}

void addReflectionLanes(const int32_t* __restrict has, const float* __restrict rr,
                        const float* __restrict rg, const float* __restrict rb, ShadePoints& pts) {
  for (int k = 0; k < pts.padded; ++k) {  // both sides computed, then selected (blend: no branch)
    const bool h = has[k] != 0;
    const float xr = pts.cr[k] + pts.reflection[k] * rr[k];
    const float xg = pts.cg[k] + pts.reflection[k] * rg[k];
    const float xb = pts.cb[k] + pts.reflection[k] * rb[k];
    pts.cr[k] = blend(h, xr, pts.cr[k]), pts.cg[k] = blend(h, xg, pts.cg[k]);
    pts.cb[k] = blend(h, xb, pts.cb[k]);
  }
}

void reflectLanes(const ShadePoints& pts, float* __restrict rx, float* __restrict ry,
                  float* __restrict rz) {
  for (int k = 0; k < pts.padded; ++k) {
    const float vx = pts.vx[k], vy = pts.vy[k], vz = pts.vz[k];
    const float nx = pts.nx[k], ny = pts.ny[k], nz = pts.nz[k];
    const float dn = nx * vx + ny * vy + nz * vz;  // glm::reflect(v, N) = v - N (N·v) 2
    const float tx = vx - nx * dn * 2.0f, ty = vy - ny * dn * 2.0f, tz = vz - nz * dn * 2.0f;
    const float s = 1.0f / std::sqrt(tx * tx + ty * ty + tz * tz);  // glm::normalize
    rx[k] = tx * s, ry[k] = ty * s, rz[k] = tz * s;
  }
}

}  // namespace tt
