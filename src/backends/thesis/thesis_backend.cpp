#include "backends/thesis/thesis_backend.h"

#include "backends/thesis/flat_backend.h"
#include "backends/thesis/bvh.h"
#include "backends/thesis/hierarchy.h"
#include "backends/thesis/octree.h"

namespace tt {

std::unique_ptr<Backend> makeThesisBackend(const Scene& scene, const Config& config) {
  const std::string& hierarchy = config.str("hierarchy.type");
  if (hierarchy == "bvh") return makeBvhBackend(scene, config);
  if (hierarchy == "scene" || hierarchy == "spheres" || hierarchy == "aabb")
    return makeHierarchyBackend(scene, config, hierarchy);
  if (hierarchy == "octree") return makeOctreeBackend(scene, config);
  return makeFlatBackend(scene, config);
}

}  // namespace tt
