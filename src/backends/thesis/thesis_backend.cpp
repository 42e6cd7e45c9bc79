#include "backends/thesis/thesis_backend.h"

#include "backends/thesis/flat_backend.h"
#include "backends/thesis/bvh.h"
#include "backends/thesis/hierarchy.h"
#include "backends/thesis/octree.h"

namespace tt {

std::unique_ptr<Backend> makeThesisBackend(const Scene& scene, const Options& options) {
  switch (options.structure.type) {
    case Structure::Bvh: return makeBvhBackend(scene, options);
    case Structure::Scene:
    case Structure::Spheres:
    case Structure::Aabb: return makeHierarchyBackend(scene, options, structureName(options.structure.type));
    case Structure::Octree: return makeOctreeBackend(scene, options);
    case Structure::None: break;
  }
  return makeFlatBackend(scene, options);
}

}  // namespace tt
