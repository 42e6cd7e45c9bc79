// The typed settings registry: every switch of the renderer declared once, with its key
// ("element.attribute", the thesis's <rayman> spelling), type, default, range or choices, help,
// what kind of switch it is and which backends or structures it applies to. Config files,
// --set, --list-settings, presets, --explain, the bench plan and the viewer's panel all read it;
// every refusal of a value happens in checkSetting, naming where the value came from.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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

// Where a switch means something: the hand-written structures and the Embree backends.
enum Target : uint32_t {
  kFlat = 1u << 0,      // thesis, hierarchy.type=none
  kScene = 1u << 1,     // thesis, authored groups
  kSpheres = 1u << 2,   // thesis, built bounding-sphere hierarchy
  kAabb = 1u << 3,      // thesis, built AABB hierarchy
  kOctree = 1u << 4,    // thesis, octree
  kBvh = 1u << 5,       // thesis, SAH BVH
  kEmbree = 1u << 6,    // Embree user-geometry spheres
  kEmbreeNative = 1u << 7,
  kReference = 1u << 8,  // double precision, brute force (reads only the image's settings)
  kThesis = kFlat | kScene | kSpheres | kAabb | kOctree | kBvh,
  kAllTargets = kThesis | kEmbree | kEmbreeNative | kReference,
};

struct Setting {
  std::string key;
  SettingType type;
  std::string defaultValue;
  std::string help;
  SettingKind kind = SettingKind::Image;
  uint32_t appliesTo = kAllTargets;
  double lo = 0.0, hi = 0.0;         // Int, Float
  std::vector<std::string> choices;  // Choice, List
};

// Every setting, in the order --list-settings prints them.
const std::vector<Setting>& settingsRegistry();
// nullptr when no setting has that key.
const Setting* findSetting(const std::string& key);
// Throws InputError("<where>: ...") when the key is unknown or the value is not of its type,
// out of its range or not one of its choices.
const Setting& checkSetting(const std::string& key, const std::string& value, const std::string& where);

// The target a backend name and hierarchy.type select (kFlat for thesis/none); 0 if unknown.
uint32_t targetOf(const std::string& backend, const std::string& hierarchy);
// "thesis (bvh)", "embree": for messages.
std::string targetName(uint32_t target);
// "bool", "int [1, 16384]", "none | scene | ...": the value a setting takes, for help texts.
std::string describeValues(const Setting& s);
const char* kindName(SettingKind kind);
// "every backend", "thesis (any structure)", "thesis (octree)", ...
std::string describeTargets(uint32_t targets);

}  // namespace tt
