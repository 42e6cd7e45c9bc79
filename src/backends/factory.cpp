#include "backends/backend.h"
#include "backends/embree/embree_backend.h"
#include "backends/reference/reference_backend.h"
#include "backends/thesis/thesis_backend.h"
#include "core/error.h"

namespace tt {

const std::vector<std::string>& backendNames() {
  static const std::vector<std::string> names = {"thesis", "embree", "embree-native", "reference"};
  return names;
}

std::vector<std::string> floatBackendNames() {
  std::vector<std::string> out;
  for (const std::string& n : backendNames())
    if (n != "reference") out.push_back(n);
  return out;
}

std::unique_ptr<Backend> makeBackend(std::string_view name, const Scene& scene,
                                     const Config& config) {
  if (name == "thesis") return makeThesisBackend(scene, config);
  if (name == "embree") return makeEmbreeBackend(scene, config);
  if (name == "embree-native") return makeEmbreeNativeBackend(scene, config);
  if (name == "reference") return makeReferenceBackend(scene, config);
  std::string known;
  for (const std::string& n : backendNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown backend '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace tt
