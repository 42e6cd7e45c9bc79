#include "backends/table.h"

#include <algorithm>

#include "backends/embree/embree_backend.h"
#include "backends/plugin.h"
#include "backends/reference/reference_backend.h"
#include "backends/thesis/thesis_backend.h"
#include "core/error.h"
#include "util/memory.h"
#include "util/strings.h"

namespace tt {

namespace {

constexpr Structure kAllStructures[] = {Structure::None, Structure::Scene,  Structure::Spheres,
                                        Structure::Aabb, Structure::Octree, Structure::Bvh};
const std::vector<std::string> kEmbreeReads = {"embree.quality", "embree.flags", "embree.packet",
                                               "embree.shadowpacket"};

// Peak bytes per sphere, scene included, at 1e6 spheres (bench --scale 1000000 --set
// hierarchy.type=bvh, Xeon rocketlake, 2026-12-18): thesis 281, embree 259, embree-native 200 MB
// above the start; rounded up.
std::vector<BackendEntry> makeTable() {
  const std::vector<Structure> all(std::begin(kAllStructures), std::end(kAllStructures));
  return {
      {.name = "thesis",
       .help =
           "the hand-written tracer: the thesis's structures (hierarchy.type) and per-frame data",
       .capabilities = kCapPackets | kCapFrameData | kCapSphereFormula | kCapStructures,
       .structures = all,
       .bytesPerSphere = 300,
       .make = makeThesisBackend},
      {.name = "embree",
       .help = "Intel Embree 3, spheres as user geometry calling the shared ray/sphere test",
       .capabilities = kCapPackets | kCapSphereFormula,
       .reads = kEmbreeReads,
       .bytesPerSphere = 280,
       .make = makeEmbreeBackend},
      {.name = "embree-native",
       .help = "Intel Embree 3, its own sphere primitive (RTC_GEOMETRY_TYPE_SPHERE_POINT)",
       .capabilities = kCapPackets,
       .reads = kEmbreeReads,
       .bytesPerSphere = 220,
       .make = makeEmbreeNativeBackend},
      {.name = "reference",
       .help = "double precision, brute force: the truth the others are checked against",
       .capabilities = kCapDouble,
       .timedByDefault = false,
       .bytesPerSphere = 200,
       .make = makeReferenceBackend},
  };
}

std::string knownNames() {
  std::string known;
  for (const BackendEntry& e : builtinBackends()) known += (known.empty() ? "" : ", ") + e.name;
  return known;
}

// backend.name is checked where it is set (config file:line, --set, --backend). A plugin:PATH is
// loaded when a pipeline first builds it, where a bad file is an input error naming it (exit 4).
const bool kBackendNameChecked = [] {
  setValueCheck("backend.name", [](const std::string& name) -> std::string {
    if (name.rfind("plugin:", 0) == 0) return "";
    try {
      findBackend(name);
      return "";
    } catch (const InputError& e) {
      return e.what();
    }
  });
  return true;
}();

}  // namespace

bool BackendEntry::builds(Structure s) const {
  return std::find(structures.begin(), structures.end(), s) != structures.end();
}

bool BackendEntry::readsSetting(const std::string& key) const {
  return std::find(reads.begin(), reads.end(), key) != reads.end();
}

const std::vector<BackendEntry>& builtinBackends() {
  static const std::vector<BackendEntry> table = makeTable();
  return table;
}

const BackendEntry& findBackend(std::string_view name) {
  if (name.empty()) return defaultBackend();
  for (const BackendEntry& e : builtinBackends())
    if (e.name == name) return e;
  if (const BackendEntry* plugin = findPlugin(name)) return *plugin;
  throw InputError("unknown backend '" + std::string(name) + "' (known: " + knownNames() +
                   ", plugin:PATH.so, or a plugin's name in $TWINTRACE_PLUGIN_PATH)");
}

const BackendEntry& defaultBackend() {
  return builtinBackends().front();
}

const BackendEntry& referenceBackend() {
  for (const BackendEntry& e : builtinBackends())
    if (e.has(kCapDouble)) return e;
  throw InputError("internal: no backend of double precision");
}

std::vector<std::string> defaultPair() {
  std::vector<std::string> names = floatBackendNames();
  names.resize(std::min<size_t>(names.size(), 2));
  return names;
}

std::string backendName(const Options& options) {
  return findBackend(options.backend).name;
}

const std::vector<std::string>& backendNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const BackendEntry& e : builtinBackends()) out.push_back(e.name);
    return out;
  }();
  return names;
}

std::vector<std::string> floatBackendNames() {
  std::vector<std::string> out;
  for (const BackendEntry& e : builtinBackends())
    if (e.timedByDefault) out.push_back(e.name);
  return out;
}

std::unique_ptr<Backend> makeBackend(std::string_view name, const Scene& scene,
                                     const Config& config) {
  return buildBackend(findBackend(name), scene, config.options());
}

namespace {

std::string outOfMemory(const BackendEntry& entry, uint64_t spheres) {
  return "out of memory building " + entry.name + " for " + std::to_string(spheres) +
         " spheres (about " + util::megabytes(spheres * entry.bytesPerSphere) + " needed, ";
}

}  // namespace

void requireMemoryFor(const BackendEntry& entry, uint64_t spheres) {
  const uint64_t headroom = util::memoryHeadroom();
  if (spheres * entry.bytesPerSphere > headroom)
    throw InputError(outOfMemory(entry, spheres) + util::megabytes(headroom) + " available)");
}

std::unique_ptr<Backend> buildBackend(const BackendEntry& entry, const Scene& scene,
                                      const Options& options) {
  requireMemoryFor(entry, scene.spheres.size());
  const std::string what = outOfMemory(entry, scene.spheres.size());
  try {
    return entry.make(scene, options);
  } catch (const std::bad_alloc&) {
    throw InputError(what + "the allocation failed)");
  }
}

bool settingApplies(const Setting& s, const BackendEntry& entry, Structure structure) {
  if (s.backendOwn) return entry.readsSetting(s.key);
  if (!entry.has(s.needs)) return false;
  if (s.structures.empty()) return true;
  if (!entry.builds(structure)) return false;
  const std::string name = structureName(structure);
  return std::find(s.structures.begin(), s.structures.end(), name) != s.structures.end();
}

std::string targetName(const BackendEntry& entry, Structure structure) {
  if (!entry.has(kCapStructures)) return entry.name;
  const char* label = structure == Structure::None ? "flat" : structureName(structure);
  return entry.name + " (" + label + ")";
}

std::string describeAppliesTo(const Setting& s) {
  if (s.needs == 0 && !s.backendOwn) return "every backend";
  std::string out;
  for (const BackendEntry& e : builtinBackends()) {
    bool any = false;
    for (Structure st : kAllStructures) any = any || settingApplies(s, e, st);
    if (!any) continue;
    std::string label = e.name;
    if (!s.structures.empty()) label += " (" + util::join(s.structures, ", ") + ")";
    out += (out.empty() ? "" : ", ") + label;
  }
  return out.empty() ? "no built-in backend" : out;
}

}  // namespace tt
