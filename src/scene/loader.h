// tinyxml2 loaders for scene and config files. Errors throw InputError with "file:line: element:
// message"; warnings (unknown elements or attributes) go to the warning sink with file:line.
#pragma once

#include <functional>
#include <string>

#include "scene/config.h"
#include "scene/scene.h"

namespace tt {

using WarningSink = std::function<void(const std::string&)>;
void defaultWarningSink(const std::string& message);  // prints "warning: ..." to stderr

Scene loadScene(const std::string& path, const WarningSink& warn = defaultWarningSink);
Scene parseScene(const std::string& xml, const std::string& nameForMessages,
                 const WarningSink& warn = defaultWarningSink);

// Reads a <rayman> (or <config>) file into `config`, resolving <scene name=...> relative to the
// config's folder into the key "scene.name".
void loadConfig(const std::string& path, Config& config,
                const WarningSink& warn = defaultWarningSink);
void parseConfig(const std::string& xml, const std::string& nameForMessages, Config& config,
                 const WarningSink& warn = defaultWarningSink);

// True when the file's first element is <rayman> or <config>. Reads the file (false when it cannot
// or it is over the size limit) but does not parse it.
bool isConfigFile(const std::string& path);

// What `render`, `bench` and `regress` take: a scene file (the default config), or a config file
// and the scene it names. Each file is read once, refused over the size limit (512 MiB) and the
// sphere limit before any parse, and parsed once; the root element decides which it is.
struct SceneInput {
  Scene scene;
  Config config;          // path set to the config file when isConfig
  bool isConfig = false;
};
SceneInput loadSceneOrConfig(const std::string& path, const WarningSink& warn = defaultWarningSink);

}  // namespace tt
