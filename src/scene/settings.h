// The typed settings registry: every switch of the renderer declared once, with its key
// ("element.attribute", the thesis's <rayman> spelling), type, default, range or choices, help,
// what kind of switch it is, the capabilities and structures it needs and the typed field it
// fills (scene/options.h). Config files,
// --set, --list-settings, presets, --explain, the bench plan and the viewer's panel all read it;
// every refusal of a value happens in checkSetting, naming where the value came from.
#pragma once

#include <cstdint>
#include <string>
#include <functional>
#include <vector>

#include "scene/options.h"

namespace tt {

enum class SettingType {
  Bool,    // 0 | 1
  Int,     // an integer in [lo, hi]
  Float,   // a finite number in [lo, hi]
  Choice,  // one of choices
  List,    // "none", or a comma list of choices
  Text,    // any text (file names)
};

enum class SettingKind {
  Lossless,  // an optimization that keeps the image (tested bit for bit)
  Lossy,     // an optimization that changes the image (error measured and bounded)
  Image,     // defines the image (resolution, depth, shading model, numerics)
  Run,       // how the frame runs (threads, backend, build options): never the image
  Thesis,    // accepted for the thesis's config files; no effect in a batch render
};

// What a backend can do, as its entry in the backend table declares it (backends/table.h). A
// setting names the capabilities it needs, never a backend.
enum Capability : uint32_t {
  kCapPackets = 1u << 0,        // answers batches with packets or streams of its own
  kCapFrameData = 1u << 1,      // per-frame primary-ray data: §3.1 terms, §5.3 culling, §6.1 extents
  kCapSphereFormula = 1u << 2,  // tests spheres with the shared intersectSphere (intersect.method)
  kCapDouble = 1u << 3,         // double precision: rendered by the Reference integrator
  kCapStructures = 1u << 4,     // builds the structure hierarchy.type names
};
// "packets, per-frame data": for messages.
std::string describeCapabilities(uint32_t caps);

struct Setting {
  std::string key;
  SettingType type;
  std::string defaultValue;
  std::string help;
  SettingKind kind = SettingKind::Image;
  uint32_t needs = 0;                   // capabilities a backend must have for it to apply
  std::vector<std::string> structures;  // hierarchy.type values it applies to ({}: any)
  bool backendOwn = false;  // read only by the backends whose table entry lists it (embree.*)
  double lo = 0.0, hi = 0.0;         // Int, Float
  std::vector<std::string> choices;  // Choice, List
  // Stores a checked value in its typed field (scene/options.h); unset for thesis display
  // settings nothing reads.
  std::function<void(Options&, const std::string&)> store;
};

// Every setting, in the order --list-settings prints them.
const std::vector<Setting>& settingsRegistry();
// nullptr when no setting has that key.
const Setting* findSetting(const std::string& key);
// Throws InputError("<where>: ...") when the key is unknown or the value is not of its type,
// out of its range or not one of its choices.
const Setting& checkSetting(const std::string& key, const std::string& value, const std::string& where);
// The one spelling a Config stores for a checked value: an integer as digits ("1e3" -> "1000"),
// anything else as given.
std::string canonicalValue(const Setting& s, const std::string& value);

// A check a higher layer adds to a text setting: why `value` is refused, "" when it is taken. The
// backend table checks backend.name with it (so a config file's bad backend names its line).
using ValueCheck = std::function<std::string(const std::string& value)>;
void setValueCheck(const std::string& key, ValueCheck check);

// "bool", "int [1, 16384]", "none | scene | ...": the value a setting takes, for help texts.
std::string describeValues(const Setting& s);
const char* kindName(SettingKind kind);
// What a setting needs, "" for every backend: "backends with per-frame data", "structure octree".
std::string describeNeeds(const Setting& s);

}  // namespace tt
