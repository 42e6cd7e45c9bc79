#include "scene/presets.h"

#include "core/error.h"
#include "util/files.h"
#include "util/strings.h"

namespace tt {

using util::trim;

std::vector<Preset> parsePresets(const std::string& text, const std::string& file) {
  std::vector<Preset> out;
  for (const util::Line& line : util::contentLines(text)) {
    const std::string where = file + ":" + std::to_string(line.number);
    const std::string& t = line.text;
    const size_t colon = t.find(':');
    const size_t hash = t.find('#');
    if (colon == std::string::npos || (hash != std::string::npos && hash < colon))
      throw InputError(where + ": expected 'name: key=value ... # lossless|lossy'");
    Preset p;
    p.name = trim(t.substr(0, colon));
    p.where = where;
    if (p.name.empty() || p.name.find_first_of(" \t,=") != std::string::npos)
      throw InputError(where + ": bad preset name '" + p.name + "'");
    if (findPreset(out, p.name))
      throw InputError(where + ": preset '" + p.name + "' defined twice (first at " +
                       findPreset(out, p.name)->where + ")");
    const std::string body = t.substr(colon + 1, hash == std::string::npos ? std::string::npos : hash - colon - 1);
    std::string tag = hash == std::string::npos ? "" : trim(t.substr(hash + 1));
    const std::string kind = tag.substr(0, tag.find_first_of(" \t"));
    if (kind == "lossless") p.lossy = false;
    else if (kind == "lossy") p.lossy = true;
    else throw InputError(where + ": preset '" + p.name + "' needs '# lossless' or '# lossy'");
    p.comment = trim(tag.substr(kind.size()));
    Config probe;
    for (const std::string& w : util::words(body)) {
      const auto kv = util::splitKeyValue(w);
      if (!kv) throw InputError(where + ": expected key=value, got '" + w + "'");
      p.sets.emplace_back(kv->key, kv->value);
      try {
        probe.set(p.sets.back().first, p.sets.back().second, where);
      } catch (const InputError& e) {
        if (p.error.empty()) p.error = std::string(e.what()) + " in preset '" + p.name + "'";
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<Preset> loadPresets(const std::string& path) {
  const auto text = util::readText(path);
  if (!text) throw InputError(path + ": cannot read the presets file");
  return parsePresets(*text, path);
}

const Preset* findPreset(const std::vector<Preset>& presets, const std::string& name) {
  for (const Preset& p : presets)
    if (p.name == name) return &p;
  return nullptr;
}

void applyPreset(Config& config, const Preset& preset) {
  if (!preset.error.empty()) throw InputError(preset.error);
  for (const auto& [k, v] : preset.sets) config.set(k, v, preset.where);
}

void applySceneFileDefaults(const Scene& scene, Config& config) {
  const std::string why = "the scene file's default (fastest lossless; --preset none: the baseline)";
  if (scene.spheres.size() > 1) {
    config.setStructure(Structure::Bvh, why);
    // §6.1 on the BVH: depth-sorted extents binned per tile in lanes while the bins pay, else the
    // BVH's packets (primary_frame.cpp), as preset binned.
    config.set("projectionextents.value", "1", why);
    config.set("projectionextents.sorted", "1", why);
  }
  for (const Light& l : scene.lights)
    if (l.range < 1.0e30f) return config.set("light.rangechecking", "1", why);
}

}  // namespace tt
