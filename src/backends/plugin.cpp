#include "backends/plugin.h"

#include <dlfcn.h>

#include <cstring>
#include <deque>
#include <filesystem>
#include <mutex>

#include "backends/common/primitives.h"
#include "backends/table.h"
#include "core/error.h"
#include "twintrace/plugin.h"

namespace tt {

namespace {

tt_ray toPlugin(const Ray& r) {
  return tt_ray{{r.org.x, r.org.y, r.org.z}, {r.dir.x, r.dir.y, r.dir.z}, r.tMin, r.tMax};
}

float hostHitSphere(const void* host, uint32_t index, const tt_ray* ray, float tmin, float tmax) {
  const Primitives& p = *static_cast<const Primitives*>(host);
  if (index >= p.spheres.size()) return kInf;
  const vec3 o(ray->org[0], ray->org[1], ray->org[2]), d(ray->dir[0], ray->dir[1], ray->dir[2]);
  return p.hitSphere(index, p.spheres[index], o, d, tmin, tmax);
}

// A plugin behind the seam: the host answers the planes (as for Embree, beside the structure)
// and asks the plugin about the spheres.
class PluginBackend final : public Backend {
 public:
  PluginBackend(const Scene& scene, const Options& options, const tt_backend_api& api,
                const std::string& file)
      : prims_(scene, options), api_(api), file_(file) {
    spheres_.reserve(prims_.spheres.size());
    for (size_t i = 0; i < prims_.spheres.size(); ++i) {
      const SphereData& s = prims_.spheres[i];
      spheres_.push_back(
          tt_sphere{{s.center.x, s.center.y, s.center.z}, s.radius, prims_.casts[i]});
    }
    scene_ = tt_scene{spheres_.data(), uint32_t(spheres_.size()), hostHitSphere, &prims_};
    char error[512] = {0};
    try {
      handle_ = api_.create(&scene_, error, sizeof error);
    } catch (const std::exception& e) {
      throw InputError(file_ + ": backend '" + api_.name + "' failed to build: " + e.what());
    } catch (...) {
      throw InputError(file_ + ": backend '" + api_.name +
                       "' failed to build (an unknown exception)");
    }
    if (!handle_)
      throw InputError(
          file_ + ": backend '" + api_.name + "' failed to build: " +
          (error[0] ? std::string(error, strnlen(error, sizeof error)) : "no reason given"));
  }
  ~PluginBackend() override {
    if (handle_ && api_.destroy) api_.destroy(handle_);
  }
  std::string name() const override { return api_.name; }

  bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters) const override {
    return prims_.closestPlanesFirst(ray, hit, counters,
                                     [&](const Ray& cut, Hit& best, TraceCounters&) {
                                       const tt_ray r = toPlugin(cut);
                                       tt_hit h{kInf, UINT32_MAX};
                                       if (!api_.intersect(handle_, &r, &h) || !valid(h, cut))
                                         return false;
                                       best.t = h.t;
                                       best.object = h.sphere;
                                       return true;
                                     });
  }
  bool occluded(const Ray& ray, TraceCounters* counters) const override {
    if (prims_.occludedByPlanes(ray, counters)) return true;
    const tt_ray r = toPlugin(ray);
    return api_.occluded(handle_, &r) != 0;
  }
  // The planes cut each ray first (as intersect does), then the plugin answers the batch.
  void intersectMany(const Ray* rays, Hit* hits, bool* found, int n, const RayBatch& batch,
                     TraceCounters* counters) const override {
    if (!api_.intersect_many || n <= 0) return Backend::intersectMany(rays, hits, found, n, batch, counters);
    std::vector<Hit> planes(static_cast<size_t>(n));
    std::vector<tt_ray> cut(static_cast<size_t>(n));
    std::vector<tt_hit> h(static_cast<size_t>(n), tt_hit{kInf, UINT32_MAX});
    std::vector<uint8_t> f(static_cast<size_t>(n), 0);
    std::vector<uint8_t> onPlane(static_cast<size_t>(n), 0);
    for (int i = 0; i < n; ++i) {
      Ray r = rays[i];
      planes[size_t(i)].t = r.tMax;
      onPlane[size_t(i)] = prims_.intersectPlanes(r, planes[size_t(i)], counters);
      if (onPlane[size_t(i)]) r.tMax = std::nextafter(planes[size_t(i)].t, kInf);
      cut[size_t(i)] = toPlugin(r);
    }
    api_.intersect_many(handle_, cut.data(), h.data(), f.data(), uint32_t(n));
    for (int i = 0; i < n; ++i) {
      const size_t k = size_t(i);
      Ray r = rays[i];
      r.tMax = cut[k].tmax;
      const bool sphere = f[k] && valid(h[k], r);
      if (sphere) hits[i] = Hit{h[k].t, h[k].sphere};
      else if (onPlane[k]) hits[i] = planes[k];
      found[i] = sphere || onPlane[k];
    }
  }
  void occludedMany(const Ray* rays, bool* blocked, int n, TraceCounters* counters) const override {
    if (!api_.occluded_many || n <= 0) return Backend::occludedMany(rays, blocked, n, counters);
    std::vector<tt_ray> r(static_cast<size_t>(n));
    std::vector<uint8_t> b(static_cast<size_t>(n), 0);
    for (int i = 0; i < n; ++i) r[size_t(i)] = toPlugin(rays[i]);
    api_.occluded_many(handle_, r.data(), b.data(), uint32_t(n));
    for (int i = 0; i < n; ++i)
      blocked[i] = b[size_t(i)] != 0 || prims_.occludedByPlanes(rays[i], counters);
  }

 private:
  bool valid(const tt_hit& h, const Ray& ray) const {
    return h.sphere < spheres_.size() && h.t > ray.tMin && h.t < ray.tMax;
  }
  Primitives prims_;
  std::vector<tt_sphere> spheres_;
  tt_scene scene_{};
  const tt_backend_api& api_;
  std::string file_;
  void* handle_ = nullptr;
};

std::string pluginFile(std::string_view name) {
  if (name.rfind("plugin:", 0) == 0) return std::string(name.substr(7));
  const char* path = std::getenv("TWINTRACE_PLUGIN_PATH");
  if (!path || name.find('/') != std::string_view::npos) return "";
  std::string dirs = path;
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t colon = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, colon - start);
    start = colon + 1;
    if (dir.empty()) continue;
    for (const std::string& file :
         {"libtwintrace_backend_" + std::string(name) + ".so", std::string(name) + ".so"}) {
      const std::filesystem::path p = std::filesystem::path(dir) / file;
      std::error_code ec;
      if (std::filesystem::is_regular_file(p, ec)) return p.string();
    }
  }
  return "";
}

const tt_backend_api& loadApi(const std::string& file) {
  void* lib = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib) throw InputError(file + ": cannot load the plugin: " + dlerror());
  auto entry = reinterpret_cast<tt_backend_entry_fn>(dlsym(lib, TT_PLUGIN_ENTRY));
  if (!entry)
    throw InputError(file + ": not a twintrace plugin: no entry point " TT_PLUGIN_ENTRY
                            "() (see include/twintrace/plugin.h)");
  const tt_backend_api* api = nullptr;
  try {
    api = entry();
  } catch (...) {
    throw InputError(file + ": " TT_PLUGIN_ENTRY "() threw");
  }
  if (!api) throw InputError(file + ": " TT_PLUGIN_ENTRY "() returned no backend");
  if (api->abi != TT_PLUGIN_ABI)
    throw InputError(file + ": built for plugin ABI " + std::to_string(api->abi) +
                     ", this twintrace loads ABI " + std::to_string(TT_PLUGIN_ABI) +
                     ": rebuild it against this twintrace's include/twintrace");
  if (api->struct_size < sizeof(tt_backend_api))
    throw InputError(file + ": its tt_backend_api is " + std::to_string(api->struct_size) +
                     " bytes, ABI " + std::to_string(TT_PLUGIN_ABI) + " has " +
                     std::to_string(sizeof(tt_backend_api)));
  if (!api->name || !*api->name || !api->create || !api->intersect || !api->occluded)
    throw InputError(file + ": the plugin declares no name, create, intersect or occluded");
  return *api;
}

BackendEntry entryOf(const tt_backend_api& api, const std::string& file) {
  BackendEntry e;
  e.name = api.name;
  e.help = api.help ? api.help : "";
  e.capabilities = (api.capabilities & TT_CAP_PACKETS) ? uint32_t(kCapPackets) : 0u;
  e.file = file;
  e.make = [&api, file](const Scene& scene, const Options& options) -> std::unique_ptr<Backend> {
    return std::make_unique<PluginBackend>(scene, options, api, file);
  };
  return e;
}

}  // namespace

const BackendEntry* findPlugin(std::string_view name) {
  static std::mutex mutex;
  static std::deque<std::pair<std::string, BackendEntry>> loaded;  // the names each answers to
  const std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [spelling, entry] : loaded)
    if (spelling == name) return &entry;
  const std::string file = pluginFile(name);
  if (file.empty()) return nullptr;
  for (const auto& [spelling, entry] : loaded)
    if (entry.file == file) {
      loaded.emplace_back(std::string(name), entry);
      return &loaded.back().second;
    }
  const tt_backend_api& api = loadApi(file);
  loaded.emplace_back(std::string(name), entryOf(api, file));
  const BackendEntry& e = loaded.back().second;
  loaded.emplace_back(e.name, e);
  return &loaded[loaded.size() - 2].second;
}

}  // namespace tt
