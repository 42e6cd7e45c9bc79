// The backend table: every backend twintrace knows, built in or loaded from a plugin, as one
// entry: its name, what it can do, the settings of its own it reads and how to build it. A new
// in-tree backend is its folder, one line of table.cpp and its CMake target; an out-of-tree one
// is a shared library (backends/plugin.h) whose entry is added when it is first named.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "backends/backend.h"
#include "scene/config.h"
#include "scene/options.h"
#include "scene/scene.h"
#include "scene/settings.h"

namespace tt {

struct BackendEntry {
  std::string name{};
  std::string help{};
  uint32_t capabilities = 0;            // Capability bits (scene/settings.h)
  std::vector<Structure> structures{};  // hierarchy.type values it builds (with kCapStructures)
  std::vector<std::string> reads{};     // its own settings (Setting::backendOwn) it reads
  bool timedByDefault = true;           // in bench's default set (a brute-force reference is not)
  // Peak memory per sphere while building, scene included (measured, bench --scale 1e6): what a
  // hopeless size is refused by before allocating. 0: unknown (a plugin).
  uint64_t bytesPerSphere = 0;
  std::string file{};                   // the plugin it came from, "" for a built-in
  // Builds the backend for `scene` (throws InputError on bad input).
  std::function<std::unique_ptr<Backend>(const Scene& scene, const Options& options)> make{};

  bool has(uint32_t caps) const { return (capabilities & caps) == caps; }
  bool builds(Structure s) const;
  bool readsSetting(const std::string& key) const;
};

// The built-in backends, in the order --help prints them (the first is the default).
const std::vector<BackendEntry>& builtinBackends();

// The entry `name` names: a built-in, "plugin:PATH" (a shared library, loaded once), or a bare
// name found as libtwintrace_backend_NAME.so in $TWINTRACE_PLUGIN_PATH; "" is the default.
// Throws InputError naming the known backends, or the plugin file and what is wrong with it.
const BackendEntry& findBackend(std::string_view name);

// The default backend (the hand-written tracer: the baseline every lossless image equals).
const BackendEntry& defaultBackend();
// The backend of double precision that the others are checked against.
const BackendEntry& referenceBackend();
// The pair compared by default (regress, bench --budget): the first two timed built-ins.
std::vector<std::string> defaultPair();
// The name `options.backend` resolves to ("" -> the default's).
std::string backendName(const Options& options);

// The built-in names, in table order; the same without those left out of timing by default.
const std::vector<std::string>& backendNames();
std::vector<std::string> floatBackendNames();
// findBackend(name).make(scene, config.options()).
std::unique_ptr<Backend> makeBackend(std::string_view name, const Scene& scene, const Config& config);

// Builds `entry` for `scene`, refusing before it allocates when the estimate exceeds what the
// process may still take, and naming the sizes when an allocation fails: InputError "out of
// memory building <backend> for N spheres (about X MB needed, Y MB available)".
std::unique_ptr<Backend> buildBackend(const BackendEntry& entry, const Scene& scene, const Options& options);
// The same refusal before a scene of `spheres` is even made (bench --scale generates its scenes).
void requireMemoryFor(const BackendEntry& entry, uint64_t spheres);

// Whether setting `s` means something for `entry` building `structure`.
bool settingApplies(const Setting& s, const BackendEntry& entry, Structure structure);
// "thesis (octree)", "embree": the entry and, for one that builds structures, the structure.
std::string targetName(const BackendEntry& entry, Structure structure);
// Which built-in backends a setting applies to, for help texts ("every backend" when all).
std::string describeAppliesTo(const Setting& s);

}  // namespace tt
