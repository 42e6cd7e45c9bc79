// What the viewer shows: the scene (or config) file with the command line's and the panel's
// switches, loaded into one Pipeline, or two when comparing (A and B). A Model is immutable once
// built: a change of switch or file builds a new one while frames of the old one finish.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "render/pipeline.h"
#include "scene/config.h"
#include "scene/scene.h"

namespace tt::view {

struct ModelSpec {
  std::string input;                // scene or config file
  std::vector<std::string> sets;       // key=value from the command line (before the preset)
  std::string preset;                  // tools/presets.txt name for A (and B), "" none
  std::vector<std::string> overrides;  // key=value from the panel (after the preset)
  std::string compareBackend;       // B: the same switches on another backend
  std::string comparePreset;        // B: A's switches plus this preset
  bool comparing() const { return !compareBackend.empty() || !comparePreset.empty(); }
};

struct Model {
  Scene scene;
  Config config;                  // A's switches (before the pipeline's analysis)
  std::unique_ptr<Pipeline> a, b;  // b only when comparing
  std::vector<std::string> files;  // the files it was read from (watched for changes)
  bool fromConfig = false;         // a config file's switches (else a scene file's defaults)
};

// What side A or B of the compare view runs, for the A/B line: "thesis (config switches)",
// "embree (scene file defaults)", "thesis + preset fast".
std::string sideLabel(const Model& model, const std::string& backend, const std::string& preset);

// Loads the files and builds the pipelines. Throws InputError (file:line) or UsageError-like
// std::invalid_argument for a bad option.
std::shared_ptr<const Model> loadModel(const ModelSpec& spec);
// The same model with its pipelines centred on `origin` (file coordinates), from its scene and
// switches (no file is read): the viewer's automatic re-base (Pipeline::farFromOrigin).
std::shared_ptr<const Model> rebasedModel(const Model& model, const ModelSpec& spec,
                                          const dvec3& origin);

// A preset of tools/presets.txt applied to `config`; throws std::invalid_argument when unknown.
void applyPresetByName(Config& config, const std::string& name);
// The names of tools/presets.txt, in file order.
std::vector<std::string> presetNames();

// The newest modification time of `files` (min() when none can be read): reload when it changes.
std::filesystem::file_time_type newestChange(const std::vector<std::string>& files);

}  // namespace tt::view
