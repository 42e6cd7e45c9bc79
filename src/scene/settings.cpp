#include "scene/settings.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>

#include "core/error.h"
#include "util/strings.h"

namespace tt {

namespace {

using T = SettingType;
using K = SettingKind;
constexpr double kBig = 1e30;  // "no upper bound"

// A typed field of Options: the group, then the member (or the member of Options itself).
template <class G, class F>
auto at(G Options::*group, F G::*member) {
  return [group, member](Options& o) -> F& { return (o.*group).*member; };
}
template <class F>
auto at(F Options::*member) {
  return [member](Options& o) -> F& { return o.*member; };
}
template <class F>
auto atSampling(F SamplingOptions::*member) {
  return [member](Options& o) -> F& { return o.render.sampling.*member; };
}
using Store = std::function<void(Options&, const std::string&)>;

template <class Ref>
Setting flag(const char* key, const char* def, const char* help, K kind, Ref ref) {
  return Setting{key, T::Bool, def, help, kind, 0, {}, false, 0, 1, {},
                 [ref](Options& o, const std::string& v) { ref(o) = v == "1"; }};
}
template <class Ref>
Setting integer(const char* key, const char* def, double lo, double hi, const char* help, K kind, Ref ref) {
  return Setting{key, T::Int, def, help, kind, 0, {}, false, lo, hi, {}, [ref](Options& o, const std::string& v) {
                   ref(o) = static_cast<int>(std::lround(std::strtod(v.c_str(), nullptr)));
                 }};
}
template <class Ref>
Setting number(const char* key, const char* def, double lo, double hi, const char* help, K kind, Ref ref) {
  return Setting{key, T::Float, def, help, kind, 0, {}, false, lo, hi, {}, [ref](Options& o, const std::string& v) {
                   ref(o) = static_cast<float>(std::strtod(v.c_str(), nullptr));
                 }};
}
// A choice whose spellings map to typed values (an enum, a bool or an int).
template <class V, class Ref>
Setting pick(const char* key, const char* def, std::vector<std::pair<std::string, V>> values, const char* help,
             K kind, Ref ref) {
  std::vector<std::string> choices;
  for (const auto& kv : values) choices.push_back(kv.first);
  return Setting{key, T::Choice, def, help, kind, 0, {}, false, 0, 0, std::move(choices),
                 [values, ref](Options& o, const std::string& v) {
                   for (const auto& kv : values)
                     if (kv.first == v) ref(o) = kv.second;
                 }};
}
template <class Ref>
Setting text(const char* key, const char* def, const char* help, K kind, Ref ref) {
  return Setting{key, T::Text, def, help, kind, 0, {}, false, 0, 0, {},
                 [ref](Options& o, const std::string& v) { ref(o) = v; }};
}
// The thesis's display settings: accepted for its config files; `store` where the viewer reads one.
Setting thesis(const char* key, T type, const char* def, const char* help, double hi = 1, Store store = {}) {
  return Setting{key, type, def, help, K::Thesis, 0, {}, false, 0, hi, {}, std::move(store)};
}
template <class Ref>
Store storeFlag(Ref ref) {
  return [ref](Options& o, const std::string& v) { ref(o) = v == "1"; };
}

Setting needing(uint32_t caps, Setting s) {
  s.needs = caps;
  return s;
}
Setting onStructures(std::vector<std::string> structures, Setting s) {
  s.needs |= kCapStructures;
  s.structures = std::move(structures);
  return s;
}
Setting backendOwn(Setting s) {
  s.backendOwn = true;
  return s;
}

Setting embreeFlags() {
  Setting s{"embree.flags", T::List, "none", "Embree scene flags", K::Run, 0, {}, true, 0, 0,
            {"compact", "robust"}, [](Options& o, const std::string& v) {
              o.embree.compact = v.find("compact") != std::string::npos;
              o.embree.robust = v.find("robust") != std::string::npos;
            }};
  return s;
}

const std::vector<std::pair<std::string, int>> kPackets = {{"0", 0}, {"1", 1}, {"4", 4}, {"8", 8}, {"16", 16}};

std::vector<Setting> makeRegistry() {
  using O = Options;
  using R = RenderOptions;
  using F = FrameOptions;
  using S = StructureOptions;
  using E = EmbreeOptions;
  using V = ViewOptions;
  return {
      integer("resolution.width", "320", 1, 16384, "image width in pixels", K::Image, at(&O::render, &R::width)),
      integer("resolution.height", "240", 1, 16384, "image height in pixels", K::Image,
              at(&O::render, &R::height)),
      thesis("resolution.bitsperpixel", T::Int, "0", "thesis display setting", 64),
      thesis("resolution.fullscreen", T::Bool, "0", "twintrace view: start fullscreen", 1,
             storeFlag(at(&O::view, &V::fullscreen))),
      text("scene.name", "", "scene file (relative to the config file)", K::Image, at(&O::scene)),
      thesis("system.name", T::Text, "", "thesis engine name"),
      thesis("path.basedir", T::Text, ".", "thesis data paths"),
      thesis("path.data", T::Text, "", "thesis data paths"),
      thesis("path.scene", T::Text, "", "thesis data paths"),
      thesis("path.object", T::Text, "", "thesis data paths"),
      thesis("misc.screenshot", T::Bool, "0", "twintrace view: write the first frame (twintrace_view_001.png)", 1,
             storeFlag(at(&O::view, &V::screenshot))),
      thesis("misc.waitforescape", T::Bool, "0", "thesis display setting (twintrace view always quits on Esc)"),
      thesis("misc.doloop", T::Bool, "0", "twintrace view: render continuously", 1,
             storeFlag(at(&O::view, &V::loop))),
      thesis("misc.blackandwhite", T::Bool, "0", "thesis display setting"),
      text("backend.name", "",
           "traversal backend: a name of 'twintrace render --list-backends' or plugin:PATH.so; "
           "empty: the first of the table",
           K::Run, at(&O::backend)),
      pick<IntegratorType>("integrator.type", "auto",
                           {{"auto", IntegratorType::Auto},
                            {"whitted", IntegratorType::Whitted},
                            {"reference", IntegratorType::Reference}},  // not a backend name: the integrator
                           "whitted: float, the shared shading; reference: double, brute force; auto: "
                           "reference for a backend of double precision, else whitted",
                           K::Image, at(&O::render, &R::integrator)),
      pick<bool>("sampling.type", "0", {{"0", false}, {"1", true}},
                 "0: every pixel, 1: adaptive sub-sampling (§6.2)", K::Lossy, atSampling(&SamplingOptions::adaptive)),
      integer("sampling.size", "4", 1, 256, "sub-sampling grid size N", K::Lossy, atSampling(&SamplingOptions::size)),
      number("sampling.threshold", "0.1", 0, kBig, "sub-sampling colour threshold", K::Lossy,
             atSampling(&SamplingOptions::threshold)),
      flag("sampling.interpolate", "1", "1: interpolated fill, 0: flat fill", K::Lossy,
           atSampling(&SamplingOptions::interpolate)),
      thesis("sampling.numbers", T::Int, "3", "thesis setting", 1e6),
      flag("sampling.full", "0", "Ludwig: trace the whole square once over the threshold", K::Lossy,
           atSampling(&SamplingOptions::full)),
      flag("sampling.show", "0", "leave filled pixels black to show the sample dots", K::Image,
           atSampling(&SamplingOptions::show)),
      flag("shading.use", "1", "1: Phong shading, 0: flat material colour", K::Image, at(&O::render, &R::shading)),
      flag("shadow.use", "1", "hard shadows", K::Image, at(&O::render, &R::shadows)),
      flag("shadow.caching", "0", "test the last occluder per light first (§4.1.2)", K::Lossless,
           at(&O::render, &R::shadowCaching)),
      flag("shadow.skipnext", "0", "reuse every other shadowed pixel (§4.1.3)", K::Lossy,
           at(&O::render, &R::skipPixels)),
      integer("shadow.cachesize", "1", 1, 64, "occluders remembered per light with shadow.caching (LRU, §4.3.2)",
              K::Lossless, at(&O::render, &R::shadowCacheSize)),
      flag("shadow.batch", "1", "shadow rays of a tile's primary hits traced as one batch (packets)", K::Lossless,
           at(&O::render, &R::shadowBatch)),
      flag("light.rangechecking", "0", "skip lights beyond their range (§3.3)", K::Lossless,
           at(&O::render, &R::lightRangeChecking)),
      needing(kCapFrameData, flag("viewfrustumculling.use", "0", "cull primary-ray objects outside the frustum (§5.3)",
                                  K::Lossless, at(&O::frame, &F::cull))),
      needing(kCapFrameData, flag("viewfrustumculling.cone", "1", "Bloom's cone pre-test before the plane tests",
                                  K::Lossless, at(&O::frame, &F::cone))),
      integer("reflection.depth", "1", 0, 64, "reflection depth (§4.2)", K::Image,
              at(&O::render, &R::reflectionDepth)),
      number("reflection.distance", "0", 0, kBig, "stop reflecting after this distance travelled; 0: never",
             K::Image, at(&O::render, &R::reflectionDistance)),
      flag("reflection.batch", "1", "reflection rays of a tile's primary hits traced as one batch", K::Lossless,
           at(&O::render, &R::reflectionBatch)),
      flag("reflection.shadowbatch", "0",
           "with shadow.batch and reflection.batch: the reflected hits' shadow rays as one more "
           "batch (faster on scenes 1-3 with BVH packets, slower at 1e5 spheres: off)",
           K::Lossless, at(&O::render, &R::reflectedShadowBatch)),
      needing(kCapFrameData, flag("projectionextents.value", "0", "projective extents (§6.1)", K::Lossless,
                                  at(&O::frame, &F::extents))),
      flag("projectionextents.show", "0", "draw the extents", K::Image, at(&O::render, &R::showExtents)),
      needing(kCapFrameData, flag("projectionextents.sorted", "0", "depth-sorted extents with early exit (§6.1)",
                                  K::Lossless, at(&O::frame, &F::sorted))),
      needing(kCapFrameData,
              pick<BinnedExtents>(
                  "projectionextents.binned", "0",
                  {{"0", BinnedExtents::Off}, {"1", BinnedExtents::On}, {"auto", BinnedExtents::Auto}},
                  "with projectionextents.value: the extents binned per 16x16-pixel screen tile each "
                  "frame, a tile's primary rays tested 16 at a time in SIMD lanes against its bin's "
                  "spheres (on the per-frame terms of §3.1); auto: only when the scene has at most "
                  "width*height/16 spheres, else the hierarchy's packets answer primary rays; 0 "
                  "on a hierarchy with packets (bvh) acts as auto, so that §6.1 runs in lanes",
                  K::Lossless, at(&O::frame, &F::binned))),
      needing(kCapStructures,
              pick<Structure>("hierarchy.type", "none",
                              {{"none", Structure::None},
                               {"scene", Structure::Scene},
                               {"spheres", Structure::Spheres},
                               {"aabb", Structure::Aabb},
                               {"octree", Structure::Octree},
                               {"bvh", Structure::Bvh}},
                              "none | scene (authored groups) | spheres | aabb (built, §5.1) | octree (§5.2) | "
                              "bvh (binned-SAH 4-wide BVH)",
                              K::Lossless, at(&O::structure, &S::type))),
      onStructures({"spheres", "aabb"},
                   integer("hierarchy.leaf", "4", 1, 1 << 20,
                           "most spheres per leaf of the built spheres/aabb hierarchies", K::Lossless,
                           at(&O::structure, &S::leaf))),
      onStructures({"octree"}, integer("octree.depth", "3", 1, 16,
                                       "octree levels at most (root = 1); 3 was fastest on scenes 1 and 3",
                                       K::Lossless, at(&O::structure, &S::octreeDepth))),
      onStructures({"octree"}, integer("octree.leaf", "4", 1, 1 << 20,
                                       "an octree cell with at most this many spheres is a leaf", K::Lossless,
                                       at(&O::structure, &S::octreeLeaf))),
      needing(kCapFrameData, flag("primary.precompute", "0", "per-frame sphere terms for primary rays (§3.1)",
                                  K::Lossless, at(&O::frame, &F::precompute))),
      flag("camera.steps", "0", "camera step vectors (§3.2)", K::Lossless, at(&O::render, &R::cameraSteps)),
      integer("threads.value", "0", 0, 65536, "render threads, 0: all cores", K::Run, at(&O::render, &R::threads)),
      needing(kCapSphereFormula, pick<SphereMethod>("intersect.method", "robust",
                                                    {{"robust", SphereMethod::Robust}, {"naive", SphereMethod::Naive}},
                                                    "ray/sphere formula", K::Image, at(&O::render, &R::sphereMethod))),
      backendOwn(pick<EmbreeQuality>(
          "embree.quality", "medium",
          {{"low", EmbreeQuality::Low}, {"medium", EmbreeQuality::Medium}, {"high", EmbreeQuality::High}},
          "Embree BVH build quality", K::Run, at(&O::embree, &E::quality))),
      embreeFlags(),
      backendOwn(pick<int>("embree.packet", "16", kPackets,
                           "Embree primary rays: 1 single, 4 | 8 | 16 packets, 0 coherent stream", K::Run,
                           at(&O::embree, &E::packet))),
      backendOwn(pick<int>("embree.shadowpacket", "16", kPackets,
                           "Embree batched shadow rays: 1 single, 4 | 8 | 16 packets, 0 coherent stream",
                           K::Run, at(&O::embree, &E::shadowPacket))),
      pick<OffsetMethod>("offset.method", "pbrt",
                         {{"pbrt", OffsetMethod::ErrorBound},
                          {"ulp", OffsetMethod::IntegerUlp},
                          {"epsilon", OffsetMethod::Epsilon},
                          {"none", OffsetMethod::None}},
                         "secondary-ray origin offset", K::Image, at(&O::render, &R::offset)),
      number("offset.epsilon", "0.001", 0, kBig, "distance for offset.method=epsilon", K::Image,
             at(&O::render, &R::offsetEpsilon)),
      flag("analysis.use", "1", "skip work the scene cannot show (see render --explain)", K::Lossless,
           at(&O::render, &R::analysis)),
      flag("coordinates.eyerelative", "1",
           "build every backend on the scene minus the eye, in double (issue 12); 0: the file's "
           "coordinates in float, as the thesis",
           K::Image, at(&O::render, &R::eyeRelative)),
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

std::map<std::string, ValueCheck>& valueChecks() {
  static std::map<std::string, ValueCheck> checks;
  return checks;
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
    case T::Text: {
      const auto it = valueChecks().find(s.key);
      return it == valueChecks().end() ? "" : it->second(value);
    }
  }
  return "";
}

}  // namespace

void setValueCheck(const std::string& key, ValueCheck check) { valueChecks()[key] = std::move(check); }

const std::vector<Setting>& settingsRegistry() {
  static const std::vector<Setting> registry = makeRegistry();
  return registry;
}

const Setting* findSetting(const std::string& key) {
  for (const Setting& s : settingsRegistry())
    if (s.key == key) return &s;
  return nullptr;
}

std::string canonicalValue(const Setting& s, const std::string& value) {
  double v = 0.0;
  if (s.type != T::Int || !parseNumber(value, v)) return value;
  return std::to_string(static_cast<long long>(v));
}

const Setting& checkSetting(const std::string& key, const std::string& value, const std::string& where) {
  const Setting* s = findSetting(key);
  if (!s) throw InputError(where + ": unknown setting '" + key + "' (see 'twintrace render --list-settings')");
  const std::string why = refusal(*s, value);
  if (!why.empty()) throw InputError(where + ": '" + key + "' " + why + " (got '" + value + "')");
  return *s;
}

std::string describeCapabilities(uint32_t caps) {
  static const char* names[] = {"packets", "per-frame data", "the shared sphere formula", "double precision",
                                "structures"};
  std::string out;
  for (uint32_t i = 0; i < 5; ++i)
    if (caps & (1u << i)) out += (out.empty() ? "" : ", ") + std::string(names[i]);
  return out;
}

std::string describeNeeds(const Setting& s) {
  if (!s.structures.empty()) return "structure " + util::join(s.structures, " | ");
  const uint32_t caps = s.needs & ~kCapStructures;
  if (caps) return "backends with " + describeCapabilities(caps);
  if (s.needs & kCapStructures) return "backends that build structures";
  return "";
}

const char* sphereMethodName(SphereMethod m) { return m == SphereMethod::Naive ? "naive" : "robust"; }

const char* offsetMethodName(OffsetMethod m) {
  switch (m) {
    case OffsetMethod::None: return "none";
    case OffsetMethod::Epsilon: return "epsilon";
    case OffsetMethod::IntegerUlp: return "ulp";
    case OffsetMethod::ErrorBound: return "pbrt";
  }
  return "pbrt";
}

const char* structureName(Structure s) {
  static const char* names[] = {"none", "scene", "spheres", "aabb", "octree", "bvh"};
  return names[static_cast<int>(s)];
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
    case K::Thesis: return "thesis";  // not a backend name: the kind
  }
  return "";
}

}  // namespace tt
