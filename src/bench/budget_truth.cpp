// bench --budget's truth (issue 22): what every error of a (scene, resolution) is measured
// against, the reference backend while it takes seconds, the thesis backend's BVH beyond.
#include "backends/table.h"
#include "bench/budget.h"
#include "render/pipeline.h"

namespace tt::bench {

namespace {
bool truthIsReference(const Scene& scene, const Config& c) {
  const RenderOptions& r = c.options().render;
  return double(scene.spheres.size()) * double(r.width) * double(r.height) <= kTruthWork;
}
}  // namespace

Image referenceImage(const Scene& scene, const Config& cellConfig, const Preset& none) {
  Config c = cellConfig;
  applyPreset(c, none);
  if (truthIsReference(scene, c)) {
    c.setBackend(referenceBackend().name, "budget truth");
  } else {
    c.setBackend(defaultBackend().name, "budget truth");
    c.setStructure(Structure::Bvh, "budget truth");
  }
  return Pipeline(scene, c).render();
}

std::string truthDescription(const Scene& scene, const Config& cellConfig) {
  if (truthIsReference(scene, cellConfig))
    return "backend " + referenceBackend().name + " (double precision)";
  return "backend " + defaultBackend().name +
         ", preset none, hierarchy.type=bvh (spheres x pixels over " +
         std::to_string(int64_t(kTruthWork)) +
         ": the brute-force reference would take minutes a frame)";
}

std::string referenceDescription() {
  return "per scene and resolution (errors[].truth): backend " + referenceBackend().name +
         " (double precision) while spheres x pixels <= " + std::to_string(int64_t(kTruthWork)) +
         ", else backend " + defaultBackend().name +
         ", preset none through its BVH (the flat loop's image bit for bit)";
}

}  // namespace tt::bench
