// The cases a backend is held to, shared by `twintrace check-backend` (check/check.h) and the
// conformance tests: generated scenes, rays at random and at the float test's edges, and the
// brute-force answers (a plain loop over spheres and planes with core/intersect.h).
#pragma once

#include <vector>

#include "core/math.h"
#include "scene/scene.h"

namespace tt::check {

// ---- scenes -----------------------------------------------------------------------------------

// N random spheres in a cube (side grows with cbrt N), optionally a ground plane; every 7th
// sphere casts no shadow. The camera looks at the cube from outside.
Scene randomScene(int n, unsigned seed, bool plane = true);
// N spheres in a few tight, overlapping clusters far apart (most of the box empty), a ground plane.
Scene clusteredScene(int n, unsigned seed);

// ---- rays -------------------------------------------------------------------------------------

struct Bounds {
  vec3 lo{kInf}, hi{-kInf};
};
// The spheres' box, grown to hold the camera's eye.
Bounds sceneBounds(const Scene& s);

// Random rays: origins in the scene's box, half aimed at a sphere, 20% with a finite tMax, and
// `axisFraction` of them parallel to an axis (two exact zero components, signed zeros mixed).
std::vector<Ray> randomRays(const Scene& s, int count, unsigned seed, float axisFraction = 0.1f);
// Rays at the float test's edges around random spheres of s: grazing (tangent to the sphere, the
// origin moved by a few ulps either side), origins on the surface (inside and outside as
// rounded, heading in and out), and rays whose tMax is exactly the scalar test's hit t (no hit:
// the interval is open) or the float after it (a hit), plus the same towards the planes.
std::vector<Ray> edgeRays(const Scene& s, int count, unsigned seed);
// Bundles of 64 rays from one origin in a narrow cone (coherent, like a tile's rays).
std::vector<Ray> clusteredRays(const Scene& s, int count, unsigned seed);
// Rays starting inside random spheres, in random directions.
std::vector<Ray> insideRays(const Scene& s, int count, unsigned seed);
// Rays from 100 to 10000 scene sizes away, aimed into the scene's box.
std::vector<Ray> farRays(const Scene& s, int count, unsigned seed);

// ---- brute force ------------------------------------------------------------------------------

// Closest hit: every sphere in id order, then every plane strictly nearer (as the flat loop).
bool bruteIntersect(const Scene& s, const Ray& r, Hit& hit);
// The t at which object `id` (spheres, then planes) is hit in (tMin, tMax), kInf if not.
float bruteHitOf(const Scene& s, const Ray& r, uint32_t id);
bool castsShadow(const Scene& s, uint32_t id);
// Any casting object in (tMin, tMax).
bool bruteOccluded(const Scene& s, const Ray& r);

}  // namespace tt::check
