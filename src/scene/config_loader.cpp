// tinyxml2 loader for the config files (<rayman> or <config>: <system> and <raytracer>
// sections whose element.attribute pairs are settings of the registry), and the entry points that
// take either kind of file.
#include <filesystem>
#include <string>

#include "core/error.h"
#include "scene/loader.h"
#include "scene/xml_read.h"

namespace tt {

namespace xml {

namespace {

// ---------------------------------------------------------------------------------------------
// Config

std::string resolveScenePath(const std::string& configFile, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(configFile).parent_path();
  if (dir.empty()) return name;
  return (dir / name).lexically_normal().string();
}

void applySetting(const Source& src, const XMLElement* el, const char* attribute, std::string value,
                  Config& config) {
  const std::string key = std::string(el->Name()) + "." + attribute;
  if (!config.has(key)) {
    warnAt(src, el, "unknown setting '" + key + "' ignored");
    return;
  }
  if (key == "scene.name") value = resolveScenePath(src.file, value);
  config.set(key, value, where(src, el) + ": " + tag(el));  // checks the key's limits too
}

bool anyKeyFor(const std::string& element) {
  for (const Setting& s : settingsRegistry())
    if (s.key.rfind(element + ".", 0) == 0) return true;
  return false;
}

// A child of <system> or <raytracer>: <element attribute="value" .../>.
void loadSetting(const Source& src, const XMLElement* el, const XMLElement* section,
                 Config& config) {
  if (!el->FirstAttribute() && !anyKeyFor(el->Name())) warnUnknownElement(src, el, section);
  for (const XMLAttribute* a = el->FirstAttribute(); a; a = a->Next())
    applySetting(src, el, a->Name(), a->Value(), config);
  for (const XMLElement* c = el->FirstChildElement(); c; c = c->NextSiblingElement())
    warnUnknownElement(src, c, el);
}

void loadSection(const Source& src, const XMLElement* section, Config& config) {
  for (const XMLAttribute* a = section->FirstAttribute(); a; a = a->Next())
    applySetting(src, section, a->Name(), a->Value(), config);
  for (const XMLElement* c = section->FirstChildElement(); c; c = c->NextSiblingElement())
    loadSetting(src, c, section, config);
}

}  // namespace

// The contents of a parsed <rayman> or <config> root.
void configFromRoot(const XMLElement* root, const Source& src, Config& config) {
  allowOnly(src, root, {});
  for (const XMLElement* c = root->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (isOneOf(c->Name(), {"system", "raytracer"}))
      loadSection(src, c, config);
    else
      warnUnknownElement(src, c, root);
  }
}

}  // namespace xml

using namespace xml;  // the shared readers of xml_read.h

void parseConfig(const std::string& xml, const std::string& nameForMessages, Config& config,
                 const WarningSink& warn) {
  const Source src{nameForMessages, warn};
  XMLDocument doc;
  configFromRoot(parseRoot(doc, xml, src, {"rayman", "config"}, "<rayman> or <config>"), src,
                 config);
}

void loadConfig(const std::string& path, Config& config, const WarningSink& warn) {
  parseConfig(readFile(path), path, config, warn);
  config.path = path;
}

bool isConfigFile(const std::string& path) {
  std::string xml;
  try {
    xml = readFile(path);  // the size limit first; the loader reports a refused file
  } catch (const InputError&) {
    return false;
  }
  const std::string root = firstElementName(xml);  // no parse: the loader parses it once
  return root == "rayman" || root == "config";
}

SceneInput loadSceneOrConfig(const std::string& path, const WarningSink& warn) {
  const std::string xml = readFile(path);
  checkSphereCount(xml, path);
  XMLDocument doc;
  const Source src{path, warn};
  const XMLElement* root = guardMemory(path, xml, [&] {
    return parseRoot(doc, xml, src, {"scene", "rayman", "config"}, "<scene>, <rayman> or <config>");
  });
  SceneInput in;
  if (isOneOf(root->Name(), {"scene"})) {
    in.scene = guardMemory(
        path, xml, [&] { return sceneFromRoot(root, path, warn); }, 0);
    in.scene.path = path;
    return in;
  }
  in.isConfig = true;
  configFromRoot(root, src, in.config);
  in.config.path = path;
  const std::string& scenePath = in.config.str("scene.name");
  if (scenePath.empty()) throw InputError(path + ": the config names no <scene name=...>");
  in.scene = loadScene(scenePath, warn);
  return in;
}

}  // namespace tt
