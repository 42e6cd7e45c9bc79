// The typed options: every setting of the registry (scene/settings.h) lands in one field of one
// of these structs, grouped by the code that reads it, when it is set. The registry binds each
// key to its field (settings.cpp), so code outside src/scene reads `options.render.width`, never a
// key by its string: a misspelt field does not compile.
#pragma once

#include <cstdint>
#include <string>

#include "core/intersect.h"
#include "core/offset.h"

namespace tt {

struct SamplingOptions {
  bool adaptive = false;    // §6.2 adaptive sub-sampling (sampling.type=1)
  int size = 4;             // grid size N
  float threshold = 0.1f;   // max channel difference from the corners' mean
  bool interpolate = true;  // bilinear fill (else flat fill with the corners' mean)
  bool full = false;        // Ludwig's variant: trace the whole square once over threshold
  bool show = false;        // mark traced sample points (thesis fig. 6.3.2)
};

// Which integrator renders the frame (integrator.type): auto picks Reference for a backend that
// declares double precision, Whitted otherwise.
enum class IntegratorType { Auto, Whitted, Reference };

// What the integrators read (render/).
struct RenderOptions {
  int width = 320;
  int height = 240;
  bool shading = true;
  bool shadows = true;
  int reflectionDepth = 1;
  float reflectionDistance = 0.0f;  // §4.2 cut-off on distance travelled; 0: none
  int threads = 0;                  // 0: all cores
  OffsetMethod offset = OffsetMethod::ErrorBound;
  float offsetEpsilon = 1e-3f;
  SphereMethod sphereMethod = SphereMethod::Robust;
  bool cameraSteps = false;         // §3.2
  bool lightRangeChecking = false;  // §3.3
  bool shadowCaching = false;       // §4.1.2
  int shadowCacheSize = 1;          // occluders remembered per light (§4.3.2)
  bool skipPixels = false;          // §4.1.3 (lossy)
  bool shadowBatch = true;          // primary hits' shadow rays per tile through occludedMany
  bool reflectionBatch = true;      // primary hits' reflection rays per tile through intersectMany
  bool reflectedShadowBatch = false;  // with both: the reflected hits' shadow rays through occludedMany
  bool showExtents = false;         // §6.1: draw the projective extents
  bool analysis = true;             // skip work the scene cannot show
  bool eyeRelative = true;          // build on the scene minus the eye, in double
  IntegratorType integrator = IntegratorType::Auto;
  SamplingOptions sampling;

  // Not settings: set by the scene analysis and by the caller.
  bool skipDarkLights = false;  // no shadow ray for a light with zero diffuse and specular
  bool profile = false;         // time rays traced one at a time too (render --profile)
  // Time the tiles and the batched traversal calls (RenderStats' tile, primary, shadow and
  // reflection seconds: the viewer's split); on with profile too. Off, a frame reads no clock
  // per tile and those seconds stay 0.
  bool timeSplit = false;
  // Tests only, the oracle of the tile lanes: shade a tile's pixels one by one from its shadow
  // and reflection batches (the same backend calls as the lanes). The retired switch
  // shading.batch=0: slower everywhere measured (issue 21).
  bool shadeTilesPerPixel = false;

  // Occluders remembered per light, 0 when shadow caching is off.
  int shadowCache() const { return shadowCaching ? shadowCacheSize : 0; }
};

// The per-frame primary-ray work a backend with per-frame data prepares (backends/common).
enum class BinnedExtents { Off, On, Auto };
struct FrameOptions {
  bool precompute = false;  // §3.1 per-frame sphere terms
  bool cull = false;        // §5.3 view frustum culling
  bool cone = true;         // Bloom's cone pre-test
  bool extents = false;     // §6.1 projective extents
  bool sorted = false;      // depth-sorted extents with early exit
  BinnedExtents binned = BinnedExtents::Off;
};

// The structure a hand-written backend builds (hierarchy.type) and its build parameters.
enum class Structure { None, Scene, Spheres, Aabb, Octree, Bvh };
struct StructureOptions {
  Structure type = Structure::None;
  int leaf = 4;         // most spheres per leaf of the built spheres/aabb hierarchies
  int octreeDepth = 3;  // octree levels at most
  int octreeLeaf = 4;   // an octree cell with at most this many spheres is a leaf
};

// What the Embree backends read.
enum class EmbreeQuality { Low, Medium, High };
struct EmbreeOptions {
  EmbreeQuality quality = EmbreeQuality::Medium;
  bool compact = false;  // embree.flags
  bool robust = false;
  int packet = 16;        // primary rays: 1 single, 4 | 8 | 16 packets, 0 a coherent stream
  int shadowPacket = 16;  // batched shadow rays, the same choices
};

// What the viewer reads of the thesis's display settings.
struct ViewOptions {
  bool fullscreen = false;
  bool screenshot = false;
  bool loop = false;
};

struct Options {
  std::string backend;  // backend.name: a name of the backend table, plugin:PATH; "": the first
  std::string scene;    // scene.name (relative to the config file)
  RenderOptions render;
  FrameOptions frame;
  StructureOptions structure;
  EmbreeOptions embree;
  ViewOptions view;
};

// The registry's spellings: hierarchy.type ("none", "bvh", ...), intersect.method, offset.method.
const char* structureName(Structure s);
const char* sphereMethodName(SphereMethod m);
const char* offsetMethodName(OffsetMethod m);

}  // namespace tt
