#include "studies/stress.h"

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "backends/sphere_probe.h"
#include "core/intersect.h"
#include "core/offset.h"
#include "metrics/image_metrics.h"
#include "render/camera.h"
#include "render/pipeline.h"
#include "scene/loader.h"
#include "util/interrupt.h"

namespace tt {

namespace {

using ld = long double;
constexpr ld kInfL = std::numeric_limits<ld>::infinity();

// ---------------------------------------------------------------------------------------------
// Cases: one or two spheres and a batch of rays against them (a batch shares its spheres so the
// Embree probe builds one scene per batch).

struct SphereF {
  vec3 c;
  float r;
};

constexpr int kRaysPerBatch = 64;

// A plane regime's floor (issue 12), and a sphere resting on it (rest.r > 0) whose contact the
// offset must not push shadow rays into.
struct PlaneF {
  vec3 p, n;
  SphereF rest{vec3(0.0f), 0.0f};
};

struct Batch {
  SphereF s[2];
  int n = 1;  // spheres; 0 in a plane regime
  PlaneF plane;
  vec3 o[kRaysPerBatch];
  vec3 d[kRaysPerBatch];
};

using Rng = std::mt19937_64;

double uni(Rng& g, double lo, double hi) {
  return lo + (hi - lo) * std::uniform_real_distribution<double>(0.0, 1.0)(g);
}
double logUni(Rng& g, double lo, double hi) { return std::pow(10.0, uni(g, std::log10(lo), std::log10(hi))); }
dvec3 unitVec(Rng& g) {
  const double z = uni(g, -1.0, 1.0), phi = uni(g, 0.0, 2.0 * M_PI), s = std::sqrt(1.0 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}
dvec3 perpendicular(Rng& g, const dvec3& axis) {
  for (;;) {
    const dvec3 p = glm::cross(axis, unitVec(g));
    const double l = glm::length(p);
    if (l > 1e-3) return p / l;
  }
}
vec3 fdir(const dvec3& d) { return glm::normalize(vec3(d)); }

// A ray from o towards a point at impact parameter b*r from the centre (across the line of sight).
vec3 aim(Rng& g, const vec3& o, const SphereF& s, double bLo, double bHi) {
  const dvec3 od(o), cd(s.c);
  const dvec3 axis = glm::normalize(cd - od);
  const dvec3 target = cd + uni(g, bLo, bHi) * double(s.r) * perpendicular(g, axis);
  return fdir(target - od);
}

// One sphere at distance `dist` from a ray origin at `o`, rays with impact parameter [bLo, bHi]r.
void aimedBatch(Rng& g, Batch& b, const vec3& o, float r, double dist, double bLo, double bHi) {
  b.n = 1;
  b.s[0] = {vec3(dvec3(o) + dist * unitVec(g)), r};
  for (int i = 0; i < kRaysPerBatch; ++i) {
    b.o[i] = o;
    b.d[i] = aim(g, o, b.s[0], bLo, bHi);
  }
}

struct Regime {
  const char* name;
  const char* description;
  void (*make)(Rng&, Batch&);
};

// The floor y = 0 seen from `height` above (x, z up to 1e3 off 0), rays down at d.y in -[lo, hi].
void floorBatch(Rng& g, Batch& b, double height, double lo, double hi) {
  b.n = 0;
  b.plane = {vec3(0.0f), vec3(0.0f, 1.0f, 0.0f), {vec3(0.0f), 0.0f}};
  for (int i = 0; i < kRaysPerBatch; ++i) {
    b.o[i] = vec3(float(uni(g, -1e3, 1e3)), float(height), float(uni(g, -1e3, 1e3)));
    b.d[i] = fdir({uni(g, -1.0, 1.0), -logUni(g, lo, hi), uni(g, -1.0, 1.0)});
  }
}

const Regime kRegimes[] = {
    {"unit", "r=1 at 10, ray origin at 0",
     [](Rng& g, Batch& b) { aimedBatch(g, b, vec3(0.0f), 1.0f, 10.0, 0.0, 1.2); }},
    {"tiny", "r=1e-4 at 1",
     [](Rng& g, Batch& b) { aimedBatch(g, b, vec3(0.0f), 1e-4f, 1.0, 0.0, 1.2); }},
    {"far-1e5", "r=1, sphere and eye 1e5 from the origin, 5 apart",
     [](Rng& g, Batch& b) {
       aimedBatch(g, b, vec3(1e5 * unitVec(g)), 1.0f, 5.0, 0.0, 1.2);
     }},
    {"distant-1e7", "r=100 at 1e7 from the eye",
     [](Rng& g, Batch& b) { aimedBatch(g, b, vec3(0.0f), 100.0f, 1e7, 0.0, 1.2); }},
    {"scales", "r in 1e-4..1e6 (log), distance 2r..1e3r capped at 1e7, eye up to 1e3 off 0",
     [](Rng& g, Batch& b) {
       const double r = logUni(g, 1e-4, 1e6);
       const double dist = std::min(r * logUni(g, 2.0, 1e3), 1e7);
       aimedBatch(g, b, vec3(logUni(g, 1e-3, 1e3) * unitVec(g)), float(r), dist, 0.0, 1.2);
     }},
    {"huge-floor", "r=1e6 floor, eye 0.1..100 above it, rays down to the horizon",
     [](Rng& g, Batch& b) {
       b.n = 1;
       b.s[0] = {vec3(0.0f, -1e6f, 0.0f), 1e6f};
       for (int i = 0; i < kRaysPerBatch; ++i) {
         b.o[i] = vec3(float(uni(g, -1e3, 1e3)), float(logUni(g, 0.1, 100.0)), float(uni(g, -1e3, 1e3)));
         b.d[i] = fdir({uni(g, -1.0, 1.0), -logUni(g, 1e-3, 1.0), uni(g, -1.0, 1.0)});
       }
     }},
    {"grazing", "r=1 at 10, impact parameter (1 +- 1e-3) r",
     [](Rng& g, Batch& b) { aimedBatch(g, b, vec3(0.0f), 1.0f, 10.0, 1.0 - 1e-3, 1.0 + 1e-3); }},
    {"tangent", "r=1 at 10, impact parameter (1 +- 1e-6) r",
     [](Rng& g, Batch& b) { aimedBatch(g, b, vec3(0.0f), 1.0f, 10.0, 1.0 - 1e-6, 1.0 + 1e-6); }},
    {"inside", "origin inside, r in 1e-4..1e6 (log), centre up to 10r from 0",
     [](Rng& g, Batch& b) {
       const double r = logUni(g, 1e-4, 1e6);
       b.n = 1;
       b.s[0] = {vec3(r * uni(g, 0.0, 10.0) * unitVec(g)), float(r)};
       for (int i = 0; i < kRaysPerBatch; ++i) {
         b.o[i] = vec3(dvec3(b.s[0].c) + 0.999 * r * std::cbrt(uni(g, 0.0, 1.0)) * unitVec(g));
         b.d[i] = fdir(unitVec(g));
       }
     }},
    {"coincident", "two r=1 spheres at 10, centres 1e-5 apart, radii within 1e-5",
     [](Rng& g, Batch& b) {
       aimedBatch(g, b, vec3(0.0f), 1.0f, 10.0, 0.0, 1.1);
       b.n = 2;
       b.s[1] = {vec3(dvec3(b.s[0].c) + 1e-5 * unitVec(g)), float(1.0 + uni(g, -1e-5, 1e-5))};
     }},
    {"plane-far", "floor 1..1e6 below the eye, rays down at any angle",
     [](Rng& g, Batch& b) { floorBatch(g, b, logUni(g, 1.0, 1e6), 1e-2, 1.0); }},
    {"plane-grazing", "floor 0.1..100 below the eye, rays 1e-5..1e-2 below the horizon",
     [](Rng& g, Batch& b) { floorBatch(g, b, logUni(g, 0.1, 100.0), 1e-5, 1e-2); }},
    {"plane-tilted", "plane with a random normal through a point 1e3..1e5 from 0, eye 1..1e4 off it",
     [](Rng& g, Batch& b) {
       const dvec3 n = unitVec(g), c = logUni(g, 1e3, 1e5) * unitVec(g);
       b.n = 0;
       b.plane = {vec3(c), glm::normalize(vec3(n)), {vec3(0.0f), 0.0f}};
       const dvec3 o = c + logUni(g, 1.0, 1e4) * n + uni(g, -1e2, 1e2) * perpendicular(g, n);
       for (int i = 0; i < kRaysPerBatch; ++i) {
         b.o[i] = vec3(o);
         b.d[i] = fdir(c + uni(g, 0.0, 1e3) * perpendicular(g, n) - o);
       }
     }},
    {"plane-contact", "r=1 sphere resting on a floor up to 1e3 from 0, floor hits within 0.3 of the contact",
     [](Rng& g, Batch& b) {
       const dvec3 shift(uni(g, -1e3, 1e3), uni(g, -1e3, 1e3), uni(g, -1e3, 1e3));
       b.n = 0;
       b.plane = {vec3(shift), vec3(0.0f, 1.0f, 0.0f), {vec3(shift + dvec3(0.0, 1.0, 0.0)), 1.0f}};
       const dvec3 o = shift + dvec3(uni(g, -10.0, 10.0), uni(g, 2.0, 10.0), -10.0);
       for (int i = 0; i < kRaysPerBatch; ++i) {
         b.o[i] = vec3(o);
         const dvec3 at = shift + uni(g, 0.0, 0.3) * perpendicular(g, dvec3(0.0, 1.0, 0.0));
         b.d[i] = fdir(at - o);
       }
     }},
    {"touching", "two r=1 spheres touching at (0,0,10), rays at the contact +-1e-2",
     [](Rng& g, Batch& b) {
       b.n = 2;
       b.s[0] = {vec3(-1.0f, 0.0f, 10.0f), 1.0f};
       b.s[1] = {vec3(1.0f, 0.0f, 10.0f), 1.0f};
       for (int i = 0; i < kRaysPerBatch; ++i) {
         b.o[i] = vec3(unitVec(g) * 0.5);
         const dvec3 t(uni(g, -1e-2, 1e-2), uni(g, -1e-2, 1e-2), 10.0);
         b.d[i] = fdir(t - dvec3(b.o[i]));
       }
     }},
};

// ---------------------------------------------------------------------------------------------
// The reference: the exact float inputs in long double, d not assumed unit.

struct RefHit {
  ld t = kInfL;
  int sphere = -1;
  bool ambiguous = false;  // within the rounding of the float inputs: either answer is right
};

// Nearest root in (tMin, inf) of the exact float inputs; `margin` is the distance of the ray's
// line from the surface (r - |perp|) or, for an origin inside, of the origin (r - |f|).
ld refSphere(const vec3& o, const vec3& d, const SphereF& s, ld tMin, ld* margin = nullptr) {
  const ld fx = ld(o.x) - s.c.x, fy = ld(o.y) - s.c.y, fz = ld(o.z) - s.c.z;
  const ld dx = d.x, dy = d.y, dz = d.z, r = s.r;
  const ld a = dx * dx + dy * dy + dz * dz;
  const ld b = -(fx * dx + fy * dy + fz * dz);
  const ld cx = fy * dz - fz * dy, cy = fz * dx - fx * dz, cz = fx * dy - fy * dx;
  const ld perp2 = (cx * cx + cy * cy + cz * cz) / a;
  const ld ff = fx * fx + fy * fy + fz * fz;
  if (margin) *margin = std::min(std::fabs(r - std::sqrt(perp2)), std::fabs(r - std::sqrt(ff)));
  const ld disc = a * (r * r - perp2);
  if (disc < 0) return kInfL;
  const ld q = b + std::copysign(std::sqrt(disc), b);
  const ld cterm = ff - r * r;
  ld t0 = q == 0 ? 0 : cterm / q, t1 = q / a;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > tMin) return t0;
  if (t1 > tMin) return t1;
  return kInfL;
}

ld maxAbs(const vec3& v) { return std::max({std::fabs(ld(v.x)), std::fabs(ld(v.y)), std::fabs(ld(v.z))}); }

RefHit refNearest(const Batch& b, int i) {
  RefHit h;
  ld tk[2] = {kInfL, kInfL};
  // A few float roundings of the inputs' magnitude: below that the inputs cannot tell.
  constexpr ld kU = 4.0L / 16777216.0L;
  ld scale = 0;
  for (int k = 0; k < b.n; ++k) {
    ld margin = 0;
    tk[k] = refSphere(b.o[i], b.d[i], b.s[k], 0, &margin);
    const ld tScale = tk[k] < kInfL ? tk[k] : glm::length(dvec3(b.s[k].c) - dvec3(b.o[i]));
    const ld sk = kU * (maxAbs(b.o[i]) + maxAbs(b.s[k].c) + b.s[k].r + tScale);
    scale = std::max(scale, sk);
    if (margin < sk) h.ambiguous = true;
    if (tk[k] < h.t) h.t = tk[k], h.sphere = k;
  }
  if (b.n == 2 && tk[0] < kInfL && tk[1] < kInfL && std::fabs(tk[0] - tk[1]) < scale) h.ambiguous = true;
  return h;
}

struct FloatHit {
  float t = kInf;
  int sphere = -1;
};

// ---------------------------------------------------------------------------------------------
// Accumulators

struct FormulaAcc {
  uint64_t rays = 0, falseHits = 0, falseMisses = 0, wrongObject = 0, ambiguous = 0;
  std::vector<float> errors;
  void merge(FormulaAcc& o) {
    rays += o.rays;
    falseHits += o.falseHits;
    falseMisses += o.falseMisses;
    wrongObject += o.wrongObject;
    ambiguous += o.ambiguous;
    errors.insert(errors.end(), o.errors.begin(), o.errors.end());
  }
};

struct OffsetAcc {
  uint64_t rays = 0, selfHits = 0, lost = 0;
  std::vector<float> offsets;
  void merge(OffsetAcc& o) {
    rays += o.rays;
    selfHits += o.selfHits;
    lost += o.lost;
    offsets.insert(offsets.end(), o.offsets.begin(), o.offsets.end());
  }
};

constexpr int kNumFormulas = 3, kNumOffsets = 4;
constexpr float kEpsilon = 1e-3f;  // offset.epsilon's default

struct Acc {
  FormulaAcc f[kNumFormulas];
  OffsetAcc off[kNumOffsets];
  void merge(Acc& o) {
    for (int i = 0; i < kNumFormulas; ++i) f[i].merge(o.f[i]);
    for (int i = 0; i < kNumOffsets; ++i) off[i].merge(o.off[i]);
  }
};

void score(FormulaAcc& acc, const FloatHit& h, const RefHit& ref) {
  ++acc.rays;
  const bool fh = h.t < kInf, rh = ref.t < kInfL;
  if (ref.ambiguous) {
    ++acc.ambiguous;
    if (fh && rh) acc.errors.push_back(float(std::fabs((ld(h.t) - ref.t) / ref.t)));
    return;
  }
  if (fh && !rh) ++acc.falseHits;
  if (!fh && rh) ++acc.falseMisses;
  if (fh && rh) {
    if (h.sphere != ref.sphere) ++acc.wrongObject;
    acc.errors.push_back(float(std::fabs((ld(h.t) - ref.t) / ref.t)));
  }
}

vec3 hemisphere(Rng& g, const vec3& n) {
  const dvec3 u = unitVec(g);
  return fdir(glm::dot(u, dvec3(n)) < 0.0 ? -u : u);
}

// One secondary ray from the robust hit (p on sphere s, facing normal n, `inside` when the
// primary ray came from inside) with each offset method.
void secondary(Acc& acc, const SphereF& s, const vec3& p, const vec3& n, bool inside,
               const vec3& dir) {
  const double chord = 2.0 * double(s.r) * double(glm::dot(n, dir));
  const double scale = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z), 1e-30f});
  for (int m = 0; m < kNumOffsets; ++m) {
    // Exactly what the renderer does for a sphere hit (offset.h).
    const OffsetMethod methods[kNumOffsets] = {OffsetMethod::None, OffsetMethod::Epsilon,
                                               OffsetMethod::IntegerUlp, OffsetMethod::ErrorBound};
    const vec3 org = offsetHitOrigin(methods[m], p, n, kEpsilon, s.c, s.r);
    const float t = intersectSphere(org, dir, s.c, s.r, 0.0f, kInf);
    OffsetAcc& a = acc.off[m];
    ++a.rays;
    a.offsets.push_back(float(double(glm::length(dvec3(org) - dvec3(p))) / scale));
    if (!inside) {
      if (t < kInf) ++a.selfHits;
    } else if (t < 0.5 * chord) {
      ++a.selfHits;
    } else if (t == kInf || t > 2.0 * chord + 1e-6 * double(s.r)) {
      ++a.lost;
    }
  }
}

FloatHit nearestFloat(const Batch& b, int i, SphereMethod m) {
  FloatHit h;
  for (int k = 0; k < b.n; ++k) {
    const float t = intersectSphere(m, b.o[i], b.d[i], b.s[k].c, b.s[k].r, 0.0f, kInf);
    if (t < h.t) h = {t, k};
  }
  return h;
}

// The Embree probe holds one scene per sphere; two-sphere batches take the nearer.
struct EmbreeProbes {
  EmbreeSphereProbe p[2];
};

// One secondary ray from the float hit of `ray` at t on the batch's plane (n facing the ray),
// with each offset method: a self-hit is the plane seen again; lost, a ray that the sphere
// resting on the floor blocks from p (long double) but not from the offset origin (light leaking
// under the sphere at its contact).
void planeSecondary(Acc& acc, const Batch& b, const Ray& ray, float t, const vec3& n, const vec3& dir) {
  const vec3 p = ray.org + t * ray.dir;
  const double scale = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z), 1e-30f});
  const OffsetMethod methods[kNumOffsets] = {OffsetMethod::None, OffsetMethod::Epsilon,
                                             OffsetMethod::IntegerUlp, OffsetMethod::ErrorBound};
  const SphereF& rest = b.plane.rest;
  const bool blocked = rest.r > 0.0f && refSphere(p, dir, rest, 0) < kInfL;
  for (int m = 0; m < kNumOffsets; ++m) {
    const vec3 org = offsetPlaneOrigin(methods[m], p, n, kEpsilon, b.plane.p, ray, t);
    OffsetAcc& a = acc.off[m];
    ++a.rays;
    a.offsets.push_back(float(double(glm::length(dvec3(org) - dvec3(p))) / scale));
    if (intersectPlane(org, dir, b.plane.p, b.plane.n, 0.0f, kInf) < kInf) ++a.selfHits;
    else if (blocked && intersectSphere(org, dir, rest.c, rest.r, 0.0f, kInf) == kInf) ++a.lost;
  }
}

void runPlaneBatch(Acc& acc, const Batch& b, Rng& g) {
  for (int i = 0; i < kRaysPerBatch; ++i) {
    Ray ray;
    ray.org = b.o[i];
    ray.dir = b.d[i];
    const float t = intersectPlane(ray.org, ray.dir, b.plane.p, b.plane.n, 0.0f, kInf);
    if (t == kInf) continue;
    const vec3 n = glm::dot(b.plane.n, ray.dir) > 0.0f ? -b.plane.n : b.plane.n;
    planeSecondary(acc, b, ray, t, n, hemisphere(g, n));  // shadow
    planeSecondary(acc, b, ray, t, n, glm::normalize(glm::reflect(ray.dir, n)));
  }
}

void runBatch(Acc& acc, const Batch& b, Rng& g, EmbreeProbes* embree) {
  if (b.n == 0) return runPlaneBatch(acc, b, g);
  if (embree)
    for (int k = 0; k < b.n; ++k) embree->p[k].setSphere(b.s[k].c, b.s[k].r);
  for (int i = 0; i < kRaysPerBatch; ++i) {
    const RefHit ref = refNearest(b, i);
    const FloatHit naive = nearestFloat(b, i, SphereMethod::Naive);
    const FloatHit robust = nearestFloat(b, i, SphereMethod::Robust);
    score(acc.f[0], naive, ref);
    score(acc.f[1], robust, ref);
    if (embree) {
      FloatHit e;
      for (int k = 0; k < b.n; ++k) {
        const float t = embree->p[k].intersect(b.o[i], b.d[i], 0.0f, kInf);
        if (t < e.t) e = {t, k};
      }
      score(acc.f[2], e, ref);
    }
    if (robust.t == kInf) continue;
    // The renderer's surface point: p = o + t d, normal (p - c) / r facing the ray.
    const SphereF& s = b.s[robust.sphere];
    const vec3 p = b.o[i] + robust.t * b.d[i];
    vec3 n = (p - s.c) / s.r;
    const bool inside = glm::dot(n, b.d[i]) > 0.0f;
    if (inside) n = -n;
    secondary(acc, s, p, n, inside, hemisphere(g, n));                                  // shadow
    secondary(acc, s, p, n, inside, glm::normalize(glm::reflect(b.d[i], n)));           // mirror
  }
}

double quantile(std::vector<float>& v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

}  // namespace

std::vector<std::pair<std::string, std::string>> stressRegimes() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Regime& r : kRegimes) out.emplace_back(r.name, r.description);
  return out;
}

StressReport runStressStudy(const StressOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  StressReport report;
  bool embree = options.embree;
  if (embree) {
    try {
      EmbreeSphereProbe probe;
    } catch (const std::exception& e) {
      embree = false;
      report.embreeNote = e.what();
    }
  }
  for (const std::string& want : options.regimes) {
    bool known = false;
    for (const Regime& r : kRegimes) known |= want == r.name;
    if (!known) throw std::invalid_argument("unknown stress regime '" + want + "'");
  }
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  tbb::enumerable_thread_specific<std::unique_ptr<EmbreeProbes>> probes;
  const uint64_t batches = std::max<uint64_t>(1, (options.raysPerRegime + kRaysPerBatch - 1) / kRaysPerBatch);
  constexpr uint64_t kBatchesPerChunk = 16;
  const uint64_t chunks = (batches + kBatchesPerChunk - 1) / kBatchesPerChunk;
  uint64_t regimeIndex = 0;
  const int regimeCount = options.regimes.empty() ? int(std::size(kRegimes)) : int(options.regimes.size());
  for (const Regime& regime : kRegimes) {
    ++regimeIndex;
    if (!options.regimes.empty() &&
        std::find(options.regimes.begin(), options.regimes.end(), regime.name) == options.regimes.end())
      continue;
    std::vector<Acc> parts(chunks);
    arena.execute([&] {
      tbb::parallel_for(uint64_t(0), chunks, [&](uint64_t c) {
        // The renderer flushes denormals on its threads: so does the study.
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        EmbreeProbes* probe = nullptr;
        if (embree) {
          auto& local = probes.local();
          if (!local) local = std::make_unique<EmbreeProbes>();
          probe = local.get();
        }
        Rng g(options.seed * 0x9E3779B97F4A7C15ull + regimeIndex * 1000003ull + c);
        Batch b;
        for (uint64_t k = c * kBatchesPerChunk; k < std::min(batches, (c + 1) * kBatchesPerChunk); ++k) {
          if (util::interrupted()) return;  // the regime is dropped below
          regime.make(g, b);
          runBatch(parts[c], b, g, probe);
        }
      });
    });
    if (util::interrupted()) {  // keep the regimes measured to the end
      report.stoppedBy = util::signalName(util::interruptSignal());
      break;
    }
    Acc total;
    for (Acc& a : parts) total.merge(a);
    RegimeResult rr;
    rr.name = regime.name;
    rr.description = regime.description;
    for (int f = 0; f < kNumFormulas; ++f) {
      if ((f == 2 && !embree) || total.f[f].rays == 0) continue;  // plane regimes: no sphere rays
      FormulaAcc& a = total.f[f];
      FormulaResult r;
      r.formula = kStressFormulas[f];
      r.rays = a.rays;
      r.falseHits = a.falseHits;
      r.falseMisses = a.falseMisses;
      r.wrongObject = a.wrongObject;
      r.ambiguous = a.ambiguous;
      r.hits = a.errors.size();
      r.tErrMax = a.errors.empty() ? 0.0 : *std::max_element(a.errors.begin(), a.errors.end());
      r.tErrP99 = quantile(a.errors, 0.99);
      r.tErrMedian = quantile(a.errors, 0.5);
      rr.formulas.push_back(r);
    }
    report.primaryRays += total.f[1].rays;
    for (int m = 0; m < kNumOffsets; ++m) {
      OffsetAcc& a = total.off[m];
      OffsetResult r;
      r.method = kStressOffsets[m];
      r.rays = a.rays;
      r.selfHits = a.selfHits;
      r.lost = a.lost;
      r.medianOffset = quantile(a.offsets, 0.5);
      rr.offsets.push_back(r);
      report.secondaryRays += a.rays;
    }
    report.regimes.push_back(std::move(rr));
    if (options.progress)
      options.progress(regime.name, int(report.regimes.size()), regimeCount,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace tt
