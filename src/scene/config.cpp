#include "scene/config.h"

#include "core/error.h"
#include "util/strings.h"

namespace tt {

Config::Config() {
  for (const Setting& s : settingsRegistry()) {
    values_[s.key] = s.defaultValue;
    if (s.store) s.store(options_, s.defaultValue);
  }
}

void Config::set(const std::string& key, const std::string& value, const std::string& where) {
  const Setting& s = checkSetting(key, value, where);
  const std::string text = canonicalValue(s, value);
  values_[key] = text;
  origins_[key] = where;
  if (s.store) s.store(options_, text);
}

bool Config::assign(const std::string& assignment, const std::string& where) {
  const auto kv = util::splitKeyValue(assignment);
  if (!kv) return false;
  set(kv->key, kv->value, where);
  return true;
}

bool Config::has(const std::string& key) const {
  return findSetting(key) != nullptr;
}

const std::string& Config::str(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw InputError("internal: unknown setting '" + key + "'");
  return it->second;
}

bool Config::isDefault(const std::string& key) const {
  const Setting* s = findSetting(key);
  return s && str(key) == s->defaultValue;
}

const std::string& Config::origin(const std::string& key) const {
  static const std::string none;
  auto it = origins_.find(key);
  return it == origins_.end() ? none : it->second;
}

void Config::setBackend(const std::string& name, const std::string& where) {
  set("backend.name", name, where);
}

void Config::setResolution(int width, int height, const std::string& where) {
  set("resolution.width", std::to_string(width), where);
  set("resolution.height", std::to_string(height), where);
}

void Config::setThreads(int threads, const std::string& where) {
  set("threads.value", std::to_string(threads), where);
}

void Config::setStructure(Structure s, const std::string& where) {
  set("hierarchy.type", structureName(s), where);
}

void Config::setFrustumCulling(bool on, const std::string& where) {
  set("viewfrustumculling.use", on ? "1" : "0", where);
}

}  // namespace tt
