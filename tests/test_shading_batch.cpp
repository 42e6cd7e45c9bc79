// Tile shading in SoA lanes (render/shading.h): the same image, bit for bit, and the same ray
// counters as the oracle that shades each pixel of the tile batches singly (the same backend
// batch calls: RenderOptions::shadeTilesPerPixel, kept for this test only), for every backend, on
// the thesis scenes, a point light among spheres (attenuation, range), a scene with a dark light
// and objects that receive no shadow, a random field, the stress scenes (a precise sphere) under
// every offset method; and the lane path really runs where every batch that applies is on (and
// not where one is off). The retired switch shading.batch=0 chose that oracle: slower everywhere
// measured (issue 21).
#include <gtest/gtest.h>

#include <bit>
#include <string>
#include <vector>

#include "backends/table.h"
#include "conformance_support.h"
#include "render/camera.h"
#include "render/pipeline.h"
#include "render/shading.h"
#include "render/tracer.h"
#include "render_support.h"
#include "scene/loader.h"
#include "scene/random_scene.h"

using namespace tt;

namespace {

void expectSame(const Scene& scene, const std::string& what, const std::vector<std::string>& sets) {
  tt::testing::expectSameRender(scene, what, sets, {tt::testing::kShadeTilesPerPixel}, {});
}

const std::vector<std::vector<std::string>> kBackends = tt::testing::allSetStrings();

using tt::testing::join;

Scene load(const char* name) {
  return loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name);
}

std::vector<std::string> small(std::vector<std::string> sets) {
  sets.push_back("resolution.width=160");
  sets.push_back("resolution.height=120");
  return sets;
}

// Whether a tracer of this pipeline's frame shades its tiles in lanes.
bool lanesOn(const Pipeline& p) {
  const LightReach reach(p.scene());
  const std::unique_ptr<FrameData> frame =
      p.backend().beginFrame(CameraFrame(p.scene().camera, 16, 16).view());
  const FrameShared shared{p.scene(), p.backend(), *frame, p.settings(), reach};
  Tracer tracer(shared);
  return tracer.tileBatch().lanes;
}

}  // namespace

TEST(ShadingBatch, SameImageOnThesisScenesAndALightAmongSpheres) {
  for (const char* name : {"scene1.xml", "scene2.xml", "scene3.xml", "light_among.xml"}) {
    const Scene scene = load(name);
    for (const auto& backend : kBackends) {
      const std::string at = std::string(name) + " " + join(backend);
      expectSame(scene, at, small(backend));
      std::vector<std::string> fast = small(backend);  // the fast preset's switches
      fast.push_back("light.rangechecking=1");
      fast.push_back("camera.steps=1");
      expectSame(scene, at + " rangechecking", fast);
      for (const char* s : {"reflection.shadowbatch=1", "reflection.depth=3", "reflection.depth=0",
                            "reflection.distance=20", "shadow.use=0"}) {
        std::vector<std::string> v = fast;
        v.push_back(s);
        expectSame(scene, at + " " + s, v);
      }
    }
  }
}

// The lanes' surface points (loadShadePoints): a precise sphere (stress_floor's floor, tested in
// double) among lane points, the naive sphere formula, and the offsets the lanes leave to
// surfacePointInto (ulp, epsilon, none), on spheres and planes at the float tests' edges.
TEST(ShadingBatch, SameImageWithPreciseSpheresAndEveryOffset) {
  for (const char* name : {"stress_floor.xml", "stress_grazing.xml", "stress_touching.xml",
                           "stress_inside.xml", "scene2.xml"}) {
    const Scene scene = load(name);
    for (const auto& backend : kBackends) {
      const std::string at = std::string(name) + " " + join(backend);
      for (const char* s : {"offset.method=pbrt", "offset.method=ulp", "offset.method=epsilon",
                            "offset.method=none", "intersect.method=naive"}) {
        std::vector<std::string> v = small(backend);
        v.push_back(s);
        v.push_back("reflection.depth=2");
        expectSame(scene, at + " " + s, v);
      }
    }
  }
}

TEST(ShadingBatch, SameImageWithADarkLightAndObjectsThatReceiveNoShadow) {
  Scene scene = load("scene3.xml");
  Light dark = scene.lights[0];  // zero diffuse and specular: the analysis skips its shadow rays
  dark.diffuse = dark.specular = Color(0.0f);
  dark.position = vec3(40.0f, 60.0f, -40.0f);
  dark.positionExact = dvec3(40.0, 60.0, -40.0);
  scene.lights.push_back(dark);
  for (size_t i = 0; i < scene.spheres.size(); i += 3) scene.spheres[i].receiveShadow = false;
  for (Plane& p : scene.planes) p.receiveShadow = false;
  for (const auto& backend : kBackends) {
    expectSame(scene, "dark light " + join(backend), small(backend));
    std::vector<std::string> v = small(backend);
    v.push_back("light.rangechecking=1");
    v.push_back("reflection.shadowbatch=1");
    expectSame(scene, "dark light rangechecking " + join(backend), v);
  }
}

TEST(ShadingBatch, SameImageAndCountWhereColoursOverflow) {
  Scene scene = load("scene3.xml");  // lights so bright that two of them sum past FLT_MAX
  for (Light& l : scene.lights) l.diffuse = Color(3e38f), l.range = 1e30f;
  for (Material& m : scene.materials) m.diffuse = Color(1.0f);
  for (const auto& backend : kBackends) {
    expectSame(scene, "overflow " + join(backend), small(backend));
    RenderStats st;
    tt::testing::renderWith(scene, small(backend), st);
    EXPECT_GT(st.nonFinite, 0u) << join(backend);  // the case is really there
  }
}

TEST(ShadingBatch, SameImageOnARandomField) {
  const Scene scene = makeRandomScene(2000, 4, 11);
  for (const auto& backend : kBackends) {
    if (backend.size() > 1 && backend[1] == "hierarchy.type=octree") continue;  // slow here
    expectSame(scene, "random " + join(backend), small(backend));
  }
}

// loadShadePoints against the scalar path point by point: every tile of a frame's primary hits,
// each lane's row, object, material terms and receive flag, and its surface point, normal and
// offset origin bit for bit as surfacePointInto gives them; the padding lanes as zeros. The
// scenes give both kinds of sixteen-lane group (one object in all lanes: whole-lane stores;
// several: lane by lane), precise spheres and an offset the lanes leave to surfacePointInto.
TEST(ShadingBatch, LoadedLanesAreTheScalarSurfacePoints) {
  const auto bits = [](float v) { return std::bit_cast<uint32_t>(v); };
  struct Case {
    Scene scene;
    std::vector<std::string> sets;
  };
  std::vector<Case> cases;
  for (const char* name : {"scene1.xml", "scene3.xml", "stress_floor.xml"})
    cases.push_back({load(name), {}});
  cases.push_back({load("scene2.xml"), {"offset.method=ulp"}});
  cases.push_back({makeRandomScene(2000, 4, 11), {"hierarchy.type=bvh"}});
  Scene flags = load("scene3.xml");  // receive and cast flags that differ from sphere to sphere
  for (size_t i = 0; i < flags.spheres.size(); ++i) {
    flags.spheres[i].receiveShadow = i % 3 != 0;
    flags.spheres[i].castShadow = i % 2 != 0;
  }
  for (Plane& pl : flags.planes) pl.receiveShadow = false;
  cases.push_back({flags, {"shadow.use=1"}});
  int uniform = 0, mixed = 0;
  int planes = 0, spheres = 0, shapes = 0;  // groups surfaceLanes takes as which shapes
  for (const Case& c : cases) {
    Config config;
    for (const std::string& s : c.sets) {
      const auto kv = util::splitKeyValue(s);
      config.set(kv->key, kv->value);
    }
    const Pipeline p(c.scene, config);
    const Scene& scene = p.scene();
    const RenderOptions& s = p.settings();
    const CameraFrame cam(scene.camera, 160, 120);
    ShadePoints pts;
    for (int y0 = 0; y0 < 120; y0 += 16)
      for (int x0 = 0; x0 < 160; x0 += 16) {
        std::vector<Ray> rays;
        for (int y = y0; y < std::min(y0 + 16, 120); ++y)
          for (int x = x0; x < x0 + 16; ++x) rays.push_back(cam.primary(x, y));
        const int n = int(rays.size());
        std::vector<Hit> hits(rays.size());
        bool found[kMaxShadePoints];
        for (int i = 0; i < n; ++i)
          found[i] = p.backend().intersect(rays[size_t(i)], hits[size_t(i)]);
        loadShadePoints(scene, s, rays.data(), hits.data(), found, n, pts);
        const std::string at =
            join(c.sets) + " tile " + std::to_string(x0) + "," + std::to_string(y0);
        int k = 0;
        for (int i = 0; i < n; ++i) {
          if (!found[i]) continue;
          ASSERT_LT(k, pts.n) << at;
          ASSERT_EQ(pts.index[k], i) << at;
          const uint32_t object = hits[size_t(i)].object;
          SurfacePoint sp;
          surfacePointInto(scene, s.sphereMethod, s.offset, s.offsetEpsilon, rays[size_t(i)],
                           hits[size_t(i)], sp);
          const Material& m = *sp.material;
          EXPECT_EQ(pts.object[k], object) << at;
          EXPECT_EQ(pts.receive[k], int32_t(s.shadows && receivesShadow(scene, object))) << at;
          const float want[] = {sp.p.x,
                                sp.p.y,
                                sp.p.z,
                                sp.normal.x,
                                sp.normal.y,
                                sp.normal.z,
                                sp.leave.x,
                                sp.leave.y,
                                sp.leave.z,
                                rays[size_t(i)].dir.x,
                                rays[size_t(i)].dir.y,
                                rays[size_t(i)].dir.z,
                                m.ambient.r,
                                m.ambient.g,
                                m.ambient.b,
                                m.diffuse.r,
                                m.diffuse.g,
                                m.diffuse.b,
                                m.specular.r,
                                m.specular.g,
                                m.specular.b,
                                m.shininess,
                                m.reflection};
          const float got[] = {pts.px[k], pts.py[k],        pts.pz[k],        pts.nx[k], pts.ny[k],
                               pts.nz[k], pts.ox[k],        pts.oy[k],        pts.oz[k], pts.vx[k],
                               pts.vy[k], pts.vz[k],        pts.ar[k],        pts.ag[k], pts.ab[k],
                               pts.dr[k], pts.dg[k],        pts.db[k],        pts.sr[k], pts.sg[k],
                               pts.sb[k], pts.shininess[k], pts.reflection[k]};
          for (size_t f = 0; f < std::size(want); ++f)
            EXPECT_EQ(bits(got[f]), bits(want[f])) << at << " lane " << k << " field " << f;
          ++k;
        }
        EXPECT_EQ(pts.n, k) << at;
        EXPECT_EQ(pts.padded, (k + kShadeLanes - 1) / kShadeLanes * kShadeLanes) << at;
        for (int j = k; j < pts.padded; ++j) {
          EXPECT_EQ(pts.index[j], -1) << at;
          EXPECT_EQ(pts.receive[j], 0) << at;
          EXPECT_EQ(pts.reflection[j], 0.0f) << at;
          EXPECT_EQ(pts.px[j], 0.0f) << at;
        }
        for (int k0 = 0; k0 < pts.n; k0 += kSurfaceLanes) {
          bool same = true;
          for (int j = k0; j < std::min(k0 + kSurfaceLanes, pts.n); ++j)
            same = same && pts.object[j] == pts.object[k0];
          ++(same ? uniform : mixed);
          int plane = 0;  // the padding lanes are spheres
          for (int j = k0; j < std::min(k0 + kSurfaceLanes, pts.n); ++j)
            plane += int(scene.isPlane(pts.object[j]));
          ++(plane == kSurfaceLanes ? planes : plane == 0 ? spheres : shapes);
        }
      }
  }
  EXPECT_GT(uniform, 0);  // both kinds of group were loaded
  EXPECT_GT(mixed, 0);
  EXPECT_GT(planes, 0);  // surfaceLanes' three paths: only planes, only spheres, both
  EXPECT_GT(spheres, 0);
  EXPECT_GT(shapes, 0);
}

TEST(ShadingBatch, TheLanePathRunsWhereItsBatchesAreOn) {
  const Scene scene = load("scene3.xml");
  const auto with = [&](const std::vector<std::string>& sets, bool perPixel = false) {
    Config c;
    for (const std::string& s : sets) {
      const auto kv = util::splitKeyValue(s);
      c.set(kv->key, kv->value);
    }
    Pipeline p(scene, c);
    p.setShadeTilesPerPixel(perPixel);
    return lanesOn(p);
  };
  EXPECT_TRUE(with({}));
  EXPECT_FALSE(with({}, true));  // the oracle
  EXPECT_TRUE(with({"shadow.use=0"}));
  EXPECT_TRUE(with({"reflection.depth=0", "reflection.batch=0"}));
  EXPECT_FALSE(with({"shadow.caching=1"}));
  EXPECT_FALSE(with({"shadow.skipnext=1"}));
  EXPECT_FALSE(with({"shadow.batch=0"}));
  EXPECT_FALSE(with({"reflection.batch=0"}));
  EXPECT_FALSE(with({"shading.use=0"}));
}
