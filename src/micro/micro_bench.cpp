// Google Benchmark micro-benchmarks (issue 6): the ray/sphere variants of core/intersect.h,
// primary, shadow and reflection rays per backend on the thesis scenes, and backend construction
// on random layouts (issue 20 item 7). A separate executable, not run by CTest:
//   build/<dir>/src/twintrace_microbench [--benchmark_filter=Primary]
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "backends/table.h"
#include "core/intersect.h"
#include "core/offset.h"
#include "render/camera.h"
#include "render/tracer.h"
#include "scene/config.h"
#include "scene/loader.h"
#include "scene/random_scene.h"

namespace {

using namespace tt;

std::vector<Ray> randomRays(size_t n, float spread) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-spread, spread);
  std::vector<Ray> rays(n);
  for (Ray& r : rays) {
    r.org = vec3(u(rng), u(rng), -10.0f);
    r.dir = glm::normalize(vec3(u(rng) * 0.1f, u(rng) * 0.1f, 1.0f));
    r.tMin = 0.0f;
    r.tMax = kInf;
  }
  return rays;
}

template <SphereMethod M>
void BM_Sphere(benchmark::State& state) {
  const auto rays = randomRays(4096, 2.0f);
  const vec3 c(0.0f, 0.0f, 5.0f);
  size_t i = 0;
  for (auto _ : state) {
    const Ray& r = rays[i++ & 4095];
    benchmark::DoNotOptimize(intersectSphere(M, r.org, r.dir, c, 1.5f, r.tMin, r.tMax));
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}
BENCHMARK(BM_Sphere<SphereMethod::Robust>)->Name("RaySphere/robust");
BENCHMARK(BM_Sphere<SphereMethod::Naive>)->Name("RaySphere/naive");

// Thesis §3.1: the per-frame sphere terms of a shared origin computed once, then per ray only d.
template <SphereMethod M>
void BM_SphereTerms(benchmark::State& state) {
  auto rays = randomRays(4096, 2.0f);
  for (Ray& r : rays) r.org = vec3(0.0f, 0.0f, -10.0f);
  const SphereTerms k = sphereTerms(rays[0].org, vec3(0.0f, 0.0f, 5.0f), 1.5f);
  size_t i = 0;
  for (auto _ : state) {
    const Ray& r = rays[i++ & 4095];
    benchmark::DoNotOptimize(intersectSphere(M, k, r.dir, r.tMin, r.tMax));
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}
BENCHMARK(BM_SphereTerms<SphereMethod::Robust>)->Name("RaySphere/robust-precomputed");
BENCHMARK(BM_SphereTerms<SphereMethod::Naive>)->Name("RaySphere/naive-precomputed");

void BM_Plane(benchmark::State& state) {
  const auto rays = randomRays(4096, 2.0f);
  size_t i = 0;
  for (auto _ : state) {
    const Ray& r = rays[i++ & 4095];
    benchmark::DoNotOptimize(
        intersectPlane(r.org, r.dir, vec3(0, 0, 8), vec3(0, 0, -1), r.tMin, r.tMax));
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}
BENCHMARK(BM_Plane)->Name("RayPlane");

// The rays of one 320x240 frame of a scene: primary, then shadow rays to light 0 and reflected
// rays from every primary hit (built once, outside the timed loop).
struct FrameRays {
  Scene scene;
  Config config;
  std::unique_ptr<Backend> backend;
  std::unique_ptr<FrameData> frame;
  FrameView view;
  std::vector<Ray> primary, shadow, reflection;
};

FrameRays* frameRays(const std::string& scenePath, const std::string& backend) {
  static std::map<std::string, std::unique_ptr<FrameRays>> cache;
  auto& slot = cache[scenePath + "|" + backend];
  if (slot) return slot.get();
  slot = std::make_unique<FrameRays>();
  FrameRays& f = *slot;
  f.scene = loadScene(scenePath);
  f.config.setBackend(backend, "micro_bench");
  f.backend = makeBackend(backend, f.scene, f.config);
  const CameraFrame cam(f.scene.camera, 320, 240);
  f.view = cam.view();
  f.frame = f.backend->beginFrame(f.view);
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) f.primary.push_back(cam.primary(x, y));
  for (const Ray& r : f.primary) {
    Hit h;
    if (!f.backend->intersect(r, h)) continue;
    const SurfacePoint sp = surfaceAt(f.scene, r, h);
    const vec3 org = offsetRayOrigin(sp.p, sp.normal);
    if (!f.scene.lights.empty()) {
      Ray s;
      s.org = org;
      const vec3 to = f.scene.lights[0].position - org;
      s.dir = glm::normalize(to);
      s.tMin = 0.0f;
      s.tMax = glm::length(to);
      f.shadow.push_back(s);
    }
    Ray m;
    m.org = org;
    m.dir = glm::normalize(glm::reflect(r.dir, sp.normal));
    f.reflection.push_back(m);
  }
  return &f;
}

enum class Kind { Primary, PrimaryTile, Shadow, Reflection };

void BM_Rays(benchmark::State& state, std::string scenePath, std::string backend, Kind kind) {
  FrameRays* f = frameRays(scenePath, backend);
  const std::vector<Ray>& rays = kind == Kind::Shadow       ? f->shadow
                                 : kind == Kind::Reflection ? f->reflection
                                                            : f->primary;
  std::vector<Hit> hits(256);
  bool found[256];
  for (auto _ : state) {
    if (kind == Kind::PrimaryTile) {
      for (size_t i = 0; i < rays.size(); i += 256) {
        const int n = int(std::min<size_t>(256, rays.size() - i));
        const RayBatch tile{RayBatch::Kind::PrimaryTile, f->frame.get()};
        f->backend->intersectMany(rays.data() + i, hits.data(), found, n, tile);
        benchmark::DoNotOptimize(found[0]);
      }
    } else if (kind == Kind::Shadow) {
      for (const Ray& r : rays) benchmark::DoNotOptimize(f->backend->occluded(r));
    } else {
      Hit h;
      for (const Ray& r : rays) benchmark::DoNotOptimize(f->backend->intersect(r, h));
    }
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rays.size()));
  state.counters["rays/frame"] = double(rays.size());
}

// Backend construction (what bench --scale reports as build) over n random spheres of a layout,
// hierarchy.type=bvh, one thread per core (--benchmark_filter='Build/cube/').
void BM_Build(benchmark::State& state, std::string backend, Layout layout) {
  const Scene scene = makeRandomScene(int(state.range(0)), 1, 1, layout);
  Config config;
  config.setBackend(backend, "micro_bench");
  config.setStructure(Structure::Bvh, "micro_bench");
  for (auto _ : state) benchmark::DoNotOptimize(makeBackend(backend, scene, config));
  state.SetItemsProcessed(int64_t(state.iterations()) * state.range(0));
}

const int registered = [] {
  for (Layout layout : {Layout::Field, Layout::Cube, Layout::Clusters})
    for (const std::string& b : backendNames()) {
      const std::string name = std::string("Build/") + layoutName(layout) + "/" + b;
      benchmark::RegisterBenchmark(name.c_str(), BM_Build, b, layout)
          ->Arg(100000)
          ->Arg(1000000)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  const std::string dir = TT_SOURCE_DIR "/scenes/";
  for (const char* s : {"scene1", "scene3"})
    for (const std::string& b : backendNames()) {
      const std::string path = dir + s + ".xml";
      const std::string tag = std::string(s) + "/" + b;
      benchmark::RegisterBenchmark(("Primary/" + tag).c_str(), BM_Rays, path, b, Kind::Primary)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("PrimaryTile/" + tag).c_str(), BM_Rays, path, b,
                                   Kind::PrimaryTile)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("Shadow/" + tag).c_str(), BM_Rays, path, b, Kind::Shadow)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("Reflection/" + tag).c_str(), BM_Rays, path, b,
                                   Kind::Reflection)
          ->Unit(benchmark::kMillisecond);
    }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
