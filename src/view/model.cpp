#include "view/model.h"

#include <stdexcept>

#include "scene/loader.h"
#include "scene/presets.h"
#include "util/files.h"
#include "util/strings.h"

namespace tt::view {

static const std::vector<Preset>& presets() {
  static const std::vector<Preset> all = loadPresets(util::findDataFile("tools/presets.txt"));
  return all;
}

void applyPresetByName(Config& config, const std::string& name) {
  const Preset* p = findPreset(presets(), name);
  if (!p) throw std::invalid_argument("unknown preset '" + name + "' (see twintrace bench --list-presets)");
  applyPreset(config, *p);
}

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  for (const Preset& p : presets()) names.push_back(p.name);
  return names;
}

static void applySets(Config& config, const std::vector<std::string>& sets) {
  for (const std::string& s : sets) {
    const auto kv = util::splitKeyValue(s);
    if (!kv) throw std::invalid_argument("--set needs element.attribute=value, got '" + s + "'");
    config.set(kv->key, kv->value, "--set");
  }
}

// A (and B when comparing) on the model's scene and switches, centred on `origin`.
static void buildPipelines(Model& model, const ModelSpec& spec, const dvec3& origin) {
  model.a = std::make_unique<Pipeline>(model.scene, model.config, origin);
  model.a->setTimeSplit(true);  // the panel's and --benchmark's split of the frame time
  if (!spec.comparing()) return;
  Config b = model.config;
  if (!spec.compareBackend.empty()) b.setBackend(spec.compareBackend, "--compare");
  if (!spec.comparePreset.empty()) applyPresetByName(b, spec.comparePreset);
  model.b = std::make_unique<Pipeline>(model.scene, b, origin);
  model.b->setTimeSplit(true);
}

std::shared_ptr<const Model> loadModel(const ModelSpec& spec) {
  SceneInput in = loadSceneOrConfig(spec.input);
  auto model = std::make_shared<Model>();
  model->scene = std::move(in.scene);
  model->config = std::move(in.config);
  model->files = {spec.input};
  if (in.isConfig && !model->scene.path.empty()) model->files.push_back(model->scene.path);
  if (!in.isConfig) applySceneFileDefaults(model->scene, model->config);
  applySets(model->config, spec.sets);
  if (!spec.preset.empty()) applyPresetByName(model->config, spec.preset);
  applySets(model->config, spec.overrides);
  buildPipelines(*model, spec, Pipeline::originFor(model->scene, model->config));
  return model;
}

std::shared_ptr<const Model> rebasedModel(const Model& model, const ModelSpec& spec,
                                          const dvec3& origin) {
  auto next = std::make_shared<Model>();
  next->scene = model.scene;
  next->config = model.config;
  next->files = model.files;
  buildPipelines(*next, spec, origin);
  return next;
}

std::filesystem::file_time_type newestChange(const std::vector<std::string>& files) {
  auto newest = std::filesystem::file_time_type::min();  // (libstdc++'s file clock counts from 2174)
  for (const std::string& f : files) {
    std::error_code ec;
    const auto t = std::filesystem::last_write_time(f, ec);
    if (!ec && t > newest) newest = t;
  }
  return newest;
}

}  // namespace tt::view
