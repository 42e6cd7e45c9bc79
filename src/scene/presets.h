// Presets: named sets of config switches (tools/presets.txt), used by bench, render --preset and
// the viewer. One line each: `name: key=value key=value ...  # lossless|lossy [free comment]`.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "scene/config.h"
#include "scene/scene.h"

namespace tt {

struct Preset {
  std::string name;
  std::vector<std::pair<std::string, std::string>> sets;
  bool lossy = false;
  std::string comment;  // text after lossless|lossy
  std::string where;    // file:line
  std::string error;    // set when a key is not in the config table (yet): raised on selection
};

// Throws InputError naming file:line on a malformed line, a duplicate name or a missing
// lossless|lossy tag. Unknown keys are not an error here: they are kept in Preset::error.
std::vector<Preset> parsePresets(const std::string& text, const std::string& file);
std::vector<Preset> loadPresets(const std::string& path);
const Preset* findPreset(const std::vector<Preset>& presets, const std::string& name);
// Applies a preset's switches. Throws InputError("file:line: unknown setting ...") when it has one.
void applyPreset(Config& config, const Preset& preset);

// The switches a scene file (one with no config of its own) renders with in render and view:
// the fastest lossless set its contents pick, without timing, each giving --preset none's image
// bit for bit (tests/test_render.cpp holds every scene file to it): the SAH BVH once there is more
// than one sphere, with §6.1's depth-sorted extents (binned in lanes while they pay, else the BVH's
// packets answer), and light range checks when a light has a range. camera.steps stays off (its
// rays may round an ulp apart). A config file's switches are the thesis's experiment: it keeps
// them. --set and --preset come after, so they win.
void applySceneFileDefaults(const Scene& scene, Config& config);

}  // namespace tt
