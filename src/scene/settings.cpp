#include "scene/settings.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "util/strings.h"

namespace tt {

namespace {

using T = SettingType;
using K = SettingKind;
constexpr double kBig = 1e30;  // "no upper bound"

Setting flag(const char* key, const char* def, const char* help, K kind, uint32_t targets = kAllTargets) {
  return Setting{key, T::Bool, def, help, kind, targets, 0, 1, {}};
}
Setting integer(const char* key, const char* def, double lo, double hi, const char* help, K kind,
                uint32_t targets = kAllTargets) {
  return Setting{key, T::Int, def, help, kind, targets, lo, hi, {}};
}
Setting number(const char* key, const char* def, double lo, double hi, const char* help, K kind,
               uint32_t targets = kAllTargets) {
  return Setting{key, T::Float, def, help, kind, targets, lo, hi, {}};
}
Setting choice(const char* key, const char* def, std::vector<std::string> choices, const char* help, K kind,
               uint32_t targets = kAllTargets) {
  return Setting{key, T::Choice, def, help, kind, targets, 0, 0, std::move(choices)};
}
Setting text(const char* key, const char* def, const char* help, K kind) {
  return Setting{key, T::Text, def, help, kind, kAllTargets, 0, 0, {}};
}
Setting thesis(const char* key, T type, const char* def, const char* help, double hi = 1) {
  return Setting{key, type, def, help, K::Thesis, kAllTargets, 0, hi, {}};
}

constexpr uint32_t kEmbreeBoth = kEmbree | kEmbreeNative;
constexpr uint32_t kSameSphereFormula = kThesis | kEmbree;  // embree-native has its own

std::vector<Setting> makeRegistry() {
  return {
      integer("resolution.width", "320", 1, 16384, "image width in pixels", K::Image),
      integer("resolution.height", "240", 1, 16384, "image height in pixels", K::Image),
      thesis("resolution.bitsperpixel", T::Int, "0", "thesis display setting", 64),
      thesis("resolution.fullscreen", T::Bool, "0", "twintrace view: start fullscreen"),
      text("scene.name", "", "scene file (relative to the config file)", K::Image),
      thesis("system.name", T::Text, "", "thesis engine name"),
      thesis("path.basedir", T::Text, ".", "thesis data paths"),
      thesis("path.data", T::Text, "", "thesis data paths"),
      thesis("path.scene", T::Text, "", "thesis data paths"),
      thesis("path.object", T::Text, "", "thesis data paths"),
      thesis("misc.screenshot", T::Bool, "0",
             "twintrace view: write the first frame (twintrace_view_001.png)"),
      thesis("misc.waitforescape", T::Bool, "0",
             "thesis display setting (twintrace view always quits on Esc)"),
      thesis("misc.doloop", T::Bool, "0", "twintrace view: render continuously"),
      thesis("misc.blackandwhite", T::Bool, "0", "thesis display setting"),
      choice("backend.name", "thesis", {"thesis", "embree", "embree-native", "reference"},
             "traversal backend", K::Run),
      choice("sampling.type", "0", {"0", "1"}, "0: every pixel, 1: adaptive sub-sampling (§6.2)",
             K::Lossy),
      integer("sampling.size", "4", 1, 256, "sub-sampling grid size N", K::Lossy),
      number("sampling.threshold", "0.1", 0, kBig, "sub-sampling colour threshold", K::Lossy),
      flag("sampling.interpolate", "1", "1: interpolated fill, 0: flat fill", K::Lossy),
      thesis("sampling.numbers", T::Int, "3", "thesis setting", 1e6),
      flag("sampling.full", "0", "Ludwig: trace the whole square once over the threshold",
           K::Lossy),
      flag("sampling.show", "0", "leave filled pixels black to show the sample dots", K::Image),
      flag("shading.use", "1", "1: Phong shading, 0: flat material colour", K::Image),
      flag("shading.batch", "1",
           "with the shadow and reflection batches that apply: Phong of a tile's primary and "
           "first reflected points in SoA lanes",
           K::Lossless),
      flag("shadow.use", "1", "hard shadows", K::Image),
      flag("shadow.caching", "0", "test the last occluder per light first (§4.1.2)", K::Lossless),
      flag("shadow.skipnext", "0", "reuse every other shadowed pixel (§4.1.3)", K::Lossy),
      integer("shadow.cachesize", "1", 1, 64,
              "occluders remembered per light with shadow.caching (LRU, §4.3.2)", K::Lossless),
      flag("shadow.batch", "1",
           "shadow rays of a tile's primary hits traced as one batch (packets)", K::Lossless),
      flag("light.rangechecking", "0", "skip lights beyond their range (§3.3)", K::Lossless),
      flag("viewfrustumculling.use", "0", "cull primary-ray objects outside the frustum (§5.3)",
           K::Lossless, kThesis),
      flag("viewfrustumculling.cone", "1", "Bloom's cone pre-test before the plane tests",
           K::Lossless, kThesis),
      integer("reflection.depth", "1", 0, 64, "reflection depth (§4.2)", K::Image),
      number("reflection.distance", "0", 0, kBig,
             "stop reflecting after this distance travelled; 0: never", K::Image),
      flag("reflection.batch", "1", "reflection rays of a tile's primary hits traced as one batch",
           K::Lossless),
      flag("reflection.shadowbatch", "0",
           "with shadow.batch and reflection.batch: the reflected hits' shadow rays as one more "
           "batch "
           "(measured no faster on scene 3: off)",
           K::Lossless),
      flag("projectionextents.value", "0", "projective extents (§6.1)", K::Lossless, kThesis),
      flag("projectionextents.show", "0", "draw the extents", K::Image),
      flag("projectionextents.sorted", "0", "depth-sorted extents with early exit (§6.1)",
           K::Lossless, kThesis),
      choice("projectionextents.binned", "0", {"0", "1", "auto"},
             "with projectionextents.value: the extents binned per 16x16-pixel screen tile each "
             "frame, a tile's primary rays tested 16 at a time in SIMD lanes against its bin's "
             "spheres (on the per-frame terms of §3.1); auto: only when the scene has at most "
             "width*height/16 spheres, else the hierarchy's packets answer primary rays",
             K::Lossless, kThesis),
      choice("hierarchy.type", "none", {"none", "scene", "spheres", "aabb", "octree", "bvh"},
             "none | scene (authored groups) | spheres | aabb (built, §5.1) | octree (§5.2) | bvh "
             "(binned-SAH "
             "4-wide BVH)",
             K::Lossless, kThesis),
      integer("hierarchy.leaf", "4", 1, 1 << 20,
              "most spheres per leaf of the built spheres/aabb hierarchies", K::Lossless,
              kSpheres | kAabb),
      integer("octree.depth", "3", 1, 16,
              "octree levels at most (root = 1); 3 was fastest on scenes 1 and 3", K::Lossless,
              kOctree),
      integer("octree.leaf", "4", 1, 1 << 20,
              "an octree cell with at most this many spheres is a leaf", K::Lossless, kOctree),
      flag("primary.precompute", "0", "per-frame sphere terms for primary rays (§3.1)", K::Lossless,
           kThesis),
      flag("camera.steps", "0", "camera step vectors (§3.2)", K::Lossless),
      integer("threads.value", "0", 0, 65536, "render threads, 0: all cores", K::Run),
      choice("intersect.method", "robust", {"robust", "naive"}, "ray/sphere formula", K::Image,
             kSameSphereFormula),
      choice("embree.quality", "medium", {"low", "medium", "high"}, "Embree BVH build quality",
             K::Run, kEmbreeBoth),
      Setting{"embree.flags",
              T::List,
              "none",
              "Embree scene flags",
              K::Run,
              kEmbreeBoth,
              0,
              0,
              {"compact", "robust"}},
      choice("embree.packet", "16", {"0", "1", "4", "8", "16"},
             "Embree primary rays: 1 single, 4 | 8 | 16 packets, 0 coherent stream", K::Run,
             kEmbreeBoth),
      choice("embree.shadowpacket", "16", {"0", "1", "4", "8", "16"},
             "Embree batched shadow rays: 1 single, 4 | 8 | 16 packets, 0 coherent stream", K::Run,
             kEmbreeBoth),
      choice("offset.method", "pbrt", {"pbrt", "ulp", "epsilon", "none"},
             "secondary-ray origin offset", K::Image),
      number("offset.epsilon", "0.001", 0, kBig, "distance for offset.method=epsilon", K::Image),
      flag("analysis.use", "1", "skip work the scene cannot show (see render --explain)",
           K::Lossless),
      flag("coordinates.eyerelative", "1",
           "build every backend on the scene minus the eye, in double (issue 12); 0: the file's "
           "coordinates "
           "in float, as the thesis",
           K::Image),
  };
}

bool parseNumber(const std::string& text, double& v) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(text.c_str(), &end);
  return end && *end == '\0' && errno == 0 && std::isfinite(v);
}

std::string numberText(double d) {
  if (d >= kBig) return "inf";
  std::string t = std::to_string(d);
  t.erase(t.find_last_not_of('0') + 1);
  if (t.back() == '.') t.pop_back();
  return t;
}

bool isChoice(const Setting& s, const std::string& v) {
  for (const std::string& c : s.choices)
    if (c == v) return true;
  return false;
}

bool validList(const Setting& s, const std::string& value) {
  if (value == "none") return true;
  size_t start = 0;
  while (start <= value.size()) {
    const size_t comma = std::min(value.find(',', start), value.size());
    if (!isChoice(s, value.substr(start, comma - start))) return false;
    start = comma + 1;
  }
  return true;
}

// Why `value` is not a value of `s`, "" when it is.
std::string refusal(const Setting& s, const std::string& value) {
  double v = 0.0;
  switch (s.type) {
    case T::Bool:
      return value == "0" || value == "1" ? "" : "needs 0 or 1";
    case T::Int:
    case T::Float:
      if (!parseNumber(value, v)) return "needs a number";
      if ((s.type == T::Int && v != std::floor(v)) || v < s.lo || v > s.hi)
        return std::string("must be ") + (s.type == T::Int ? "an integer" : "a number") + " in [" +
               numberText(s.lo) + ", " + numberText(s.hi) + "]";
      return "";
    case T::Choice:
      return isChoice(s, value) ? "" : "must be one of " + util::join(s.choices, " | ");
    case T::List:
      return validList(s, value) ? "" : "must be none or a comma list of " + util::join(s.choices, ", ");
    case T::Text:
      return "";
  }
  return "";
}

}  // namespace

const std::vector<Setting>& settingsRegistry() {
  static const std::vector<Setting> registry = makeRegistry();
  return registry;
}

const Setting* findSetting(const std::string& key) {
  for (const Setting& s : settingsRegistry())
    if (s.key == key) return &s;
  return nullptr;
}

const Setting& checkSetting(const std::string& key, const std::string& value, const std::string& where) {
  const Setting* s = findSetting(key);
  if (!s) throw InputError(where + ": unknown setting '" + key + "' (see 'twintrace render --list-settings')");
  const std::string why = refusal(*s, value);
  if (!why.empty()) throw InputError(where + ": '" + key + "' " + why + " (got '" + value + "')");
  return *s;
}

uint32_t targetOf(const std::string& backend, const std::string& hierarchy) {
  if (backend == "embree") return kEmbree;
  if (backend == "embree-native") return kEmbreeNative;
  if (backend == "reference") return kReference;
  if (backend != "thesis") return 0;
  static const char* names[] = {"none", "scene", "spheres", "aabb", "octree", "bvh"};
  for (uint32_t i = 0; i < 6; ++i)
    if (hierarchy == names[i]) return 1u << i;
  return 0;
}

std::string targetName(uint32_t target) {
  static const char* names[] = {"thesis (flat)",  "thesis (scene groups)", "thesis (spheres)",
                                "thesis (aabb)",  "thesis (octree)",       "thesis (bvh)",
                                "embree",         "embree-native",         "reference"};
  for (uint32_t i = 0; i < 9; ++i)
    if (target == 1u << i) return names[i];
  return "unknown";
}

std::string describeTargets(uint32_t t) {
  if (t == kAllTargets) return "every backend";
  if (t == kThesis) return "thesis (any structure)";
  if (t == (kEmbree | kEmbreeNative)) return "embree, embree-native";
  std::string s;
  for (uint32_t i = 0; i < 9; ++i)
    if (t & (1u << i)) s += (s.empty() ? "" : ", ") + targetName(1u << i);
  return s;
}

std::string describeValues(const Setting& s) {
  switch (s.type) {
    case T::Bool: return "0 | 1";
    case T::Int: return "int [" + numberText(s.lo) + ", " + numberText(s.hi) + "]";
    case T::Float: return "number [" + numberText(s.lo) + ", " + numberText(s.hi) + "]";
    case T::Choice: return util::join(s.choices, " | ");
    case T::List: return "none | list of " + util::join(s.choices, ",");
    case T::Text: return "text";
  }
  return "";
}

const char* kindName(SettingKind kind) {
  switch (kind) {
    case K::Lossless: return "lossless";
    case K::Lossy: return "lossy";
    case K::Image: return "image";
    case K::Run: return "run";
    case K::Thesis: return "thesis";
  }
  return "";
}

}  // namespace tt
