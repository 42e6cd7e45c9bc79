#include "scene/config.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace tt {

const std::vector<ConfigKey>& configKeys() {
  static const std::vector<ConfigKey> keys = {
      {"resolution.width", "320", "image width in pixels"},
      {"resolution.height", "240", "image height in pixels"},
      {"resolution.bitsperpixel", "0", "thesis display setting", true},
      {"resolution.fullscreen", "0", "thesis display setting", true},
      {"scene.name", "", "scene file (relative to the config file)"},
      {"system.name", "", "thesis engine name", true},
      {"path.basedir", ".", "thesis data paths", true},
      {"path.data", "", "thesis data paths", true},
      {"path.scene", "", "thesis data paths", true},
      {"path.object", "", "thesis data paths", true},
      {"misc.screenshot", "0", "thesis display setting", true},
      {"misc.waitforescape", "0", "thesis display setting", true},
      {"misc.doloop", "0", "thesis display setting", true},
      {"misc.blackandwhite", "0", "thesis display setting", true},
      {"backend.name", "thesis", "thesis | embree | embree-native"},
      {"sampling.type", "0", "0: every pixel, 1: adaptive sub-sampling (§6.2)"},
      {"sampling.size", "4", "sub-sampling grid size N"},
      {"sampling.threshold", "0.1", "sub-sampling colour threshold"},
      {"sampling.interpolate", "1", "1: interpolated fill, 0: flat fill"},
      {"sampling.numbers", "3", "thesis setting", true},
      {"sampling.full", "0", "Ludwig: trace the whole square once over the threshold"},
      {"sampling.show", "0", "leave filled pixels black to show the sample dots"},
      {"shading.use", "1", "1: Phong shading, 0: flat material colour"},
      {"shadow.use", "1", "hard shadows"},
      {"shadow.caching", "0", "test the last occluder per light first (§4.1.2)"},
      {"shadow.skipnext", "0", "reuse every other shadowed pixel (§4.1.3, lossy)"},
      {"shadow.cachesize", "1", "occluders remembered per light with shadow.caching (LRU, §4.3.2)"},
      {"shadow.batch", "1", "shadow rays of a tile's primary hits traced as one batch (packets); same image"},
      {"light.rangechecking", "0", "skip lights beyond their range (§3.3)"},
      {"viewfrustumculling.use", "0", "cull primary-ray objects outside the frustum (§5.3)"},
      {"viewfrustumculling.cone", "1", "Bloom's cone pre-test before the plane tests"},
      {"reflection.depth", "1", "reflection depth (§4.2)"},
      {"reflection.distance", "0", "stop reflecting after this distance travelled; 0: never"},
      {"reflection.batch", "1", "reflection rays of a tile's primary hits traced as one batch (intersectMany); same image"},
      {"reflection.shadowbatch", "0", "with shadow.batch and reflection.batch: the reflected hits' shadow rays as one more batch; same image (measured no faster on scene 3: off)"},
      {"projectionextents.value", "0", "projective extents (§6.1)"},
      {"projectionextents.show", "0", "draw the extents"},
      {"projectionextents.sorted", "0", "depth-sorted extents with early exit (§6.1)"},
      {"hierarchy.type", "none",
       "none | scene (authored groups) | spheres | aabb (built, §5.1) | octree (§5.2) | bvh (binned-SAH 4-wide BVH)"},
      {"hierarchy.leaf", "4", "most spheres per leaf of the built spheres/aabb hierarchies"},
      {"octree.depth", "3", "octree levels at most (root = 1); 3 was fastest on scenes 1 and 3"},
      {"octree.leaf", "4", "an octree cell with at most this many spheres is a leaf"},
      {"primary.precompute", "0", "per-frame sphere terms for primary rays (§3.1)"},
      {"camera.steps", "0", "camera step vectors (§3.2)"},
      {"threads.value", "0", "render threads, 0: all cores"},
      {"intersect.method", "robust", "ray/sphere formula: robust | naive"},
      {"embree.quality", "medium", "Embree BVH build quality: low | medium | high"},
      {"embree.flags", "none", "Embree scene flags: none, or a comma list of compact, robust"},
      {"embree.packet", "16", "Embree primary rays: 1 single, 4 | 8 | 16 packets, 0 coherent stream"},
      {"embree.shadowpacket", "16", "Embree batched shadow rays: 1 single, 4 | 8 | 16 packets, 0 coherent stream"},
      {"offset.method", "pbrt", "secondary-ray origin offset: pbrt | ulp | epsilon | none"},
      {"offset.epsilon", "0.001", "distance for offset.method=epsilon"},
      {"analysis.use", "1", "skip work the scene cannot show (see render --explain)"},
  };
  return keys;
}

static const ConfigKey* findKey(const std::string& key) {
  for (const ConfigKey& k : configKeys())
    if (k.key == key) return &k;
  return nullptr;
}

Config::Config() {
  for (const ConfigKey& k : configKeys()) values_[k.key] = k.defaultValue;
}

static bool parsesAsNumber(const std::string& text) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  return end && *end == '\0' && errno == 0 && std::isfinite(v);
}

struct Limit {
  const char* key;
  double lo, hi;
  bool integer;
};

// Settings with a range, checked for config files and --set alike; the message states the limit.
static const Limit kLimits[] = {
    {"resolution.width", 1, 16384, true},  {"resolution.height", 1, 16384, true},
    {"reflection.depth", 0, 64, true},     {"threads.value", 0, 65536, true},
    {"sampling.size", 1, 256, true},       {"sampling.threshold", 0, 1e30, false},
    {"offset.epsilon", 0, 1e30, false},     {"shadow.cachesize", 1, 64, true},
    {"reflection.distance", 0, 1e30, false},
    {"hierarchy.leaf", 1, 1 << 20, true}, {"octree.depth", 1, 16, true},
    {"octree.leaf", 1, 1 << 20, true},
};

static void checkLimit(const std::string& key, const std::string& value, const std::string& where) {
  for (const Limit& l : kLimits) {
    if (key != l.key) continue;
    const double v = std::strtod(value.c_str(), nullptr);
    if ((l.integer && v != std::floor(v)) || v < l.lo || v > l.hi) {
      auto num = [](double d) {
        std::string t = std::to_string(d);
        t.erase(t.find_last_not_of('0') + 1);
        if (t.back() == '.') t.pop_back();
        return t;
      };
      throw InputError(where + ": '" + key + "' must be " + (l.integer ? "an integer" : "a number") +
                       " in [" + num(l.lo) + ", " + (l.hi >= 1e30 ? "inf" : num(l.hi)) +
                       "] (got '" + value + "')");
    }
  }
}

void Config::set(const std::string& key, const std::string& value, const std::string& where) {
  const ConfigKey* k = findKey(key);
  if (!k) throw InputError(where + ": unknown setting '" + key + "' (see 'twintrace render --list-settings')");
  if (parsesAsNumber(k->defaultValue) && !parsesAsNumber(value))
    throw InputError(where + ": setting '" + key + "' needs a number, got '" + value + "'");
  checkLimit(key, value, where);
  values_[key] = value;
}

bool Config::has(const std::string& key) const { return findKey(key) != nullptr; }

const std::string& Config::str(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw InputError("internal: unknown setting '" + key + "'");
  return it->second;
}

int Config::integer(const std::string& key) const {
  return static_cast<int>(std::lround(number(key)));
}

double Config::number(const std::string& key) const { return std::strtod(str(key).c_str(), nullptr); }

}  // namespace tt
