// Presets: named sets of config switches (tools/presets.txt), used by bench, render --preset and
// the viewer. One line each: `name: key=value key=value ...  # lossless|lossy [free comment]`.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "scene/config.h"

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

}  // namespace tt
