// The render configuration: the thesis's <rayman> file (§7.2, extended) and --set overrides.
// Every switch is a key "element.attribute" (e.g. "shadow.caching") declared once in the typed
// registry (scene/settings.h); a Config holds one checked value per key.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "scene/settings.h"

namespace tt {

class Config {
 public:
  Config();  // every key at its default
  // Throws InputError naming `where` when the key is unknown or the value is not one of its
  // (see checkSetting).
  void set(const std::string& key, const std::string& value, const std::string& where = "--set");
  // One "element.attribute=value" as --set takes it (the CLI's path, fuzzed with the config files
  // by tests/fuzz/fuzz_config_set.cpp): false, nothing set, when it has no '=' or an empty key;
  // otherwise set() (which throws InputError on a bad key or value).
  bool assign(const std::string& assignment, const std::string& where = "--set");
  bool has(const std::string& key) const;
  const std::string& str(const std::string& key) const;
  int integer(const std::string& key) const;
  double number(const std::string& key) const;
  bool flag(const std::string& key) const { return integer(key) != 0; }
  bool isDefault(const std::string& key) const;
  const std::map<std::string, std::string>& values() const { return values_; }
  // The structure this config renders with (targetOf backend.name, hierarchy.type).
  uint32_t target() const;
  std::string path;  // the config file it was loaded from, "" if none

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace tt
