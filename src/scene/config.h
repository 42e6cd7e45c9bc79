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
  // (see checkSetting). A checked value lands in its typed field of options() at once.
  void set(const std::string& key, const std::string& value, const std::string& where = "--set");
  // One "element.attribute=value" as --set takes it (the CLI's path, fuzzed with the config files
  // by tests/fuzz/fuzz_config_set.cpp): false, nothing set, when it has no '=' or an empty key;
  // otherwise set() (which throws InputError on a bad key or value).
  bool assign(const std::string& assignment, const std::string& where = "--set");
  bool has(const std::string& key) const;
  // The text of a setting named at run time (a preset's keys, the viewer's panel, a JSON dump);
  // code that knows which setting it wants reads options() instead.
  const std::string& str(const std::string& key) const;
  bool isDefault(const std::string& key) const;
  const std::map<std::string, std::string>& values() const { return values_; }
  // Where a key's value came from ("file.xml:12", "--set"), "" for a default.
  const std::string& origin(const std::string& key) const;

  // The typed options (scene/options.h), always in step with the texts.
  const Options& options() const { return options_; }
  // The typed ways code outside src/scene changes a setting (checked like set()).
  void setBackend(const std::string& name, const std::string& where = "--backend");
  void setResolution(int width, int height, const std::string& where = "--resolution");
  void setThreads(int threads, const std::string& where = "--threads");
  void setStructure(Structure s, const std::string& where);
  void setFrustumCulling(bool on, const std::string& where);

  std::string path;  // the config file it was loaded from, "" if none

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, std::string> origins_;
  Options options_;
};

}  // namespace tt
