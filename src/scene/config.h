// The render configuration: the thesis's <rayman> file (§7.2, extended) and --set overrides.
// Every switch is a key "element.attribute" (e.g. "shadow.caching"); the table of known keys
// with their defaults lives in config.cpp, so the XML loader and --set share one spelling.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace tt {

struct ConfigKey {
  std::string key;           // "element.attribute"
  std::string defaultValue;  // as text
  std::string help;
  bool thesisOnly = false;   // accepted for thesis compatibility, has no effect here
};

// The known keys, in the order --help prints them.
const std::vector<ConfigKey>& configKeys();

class Config {
 public:
  Config();  // every key at its default
  // Throws InputError naming `where` when the key is unknown or the value is not of its type.
  void set(const std::string& key, const std::string& value, const std::string& where = "--set");
  bool has(const std::string& key) const;
  const std::string& str(const std::string& key) const;
  int integer(const std::string& key) const;
  double number(const std::string& key) const;
  bool flag(const std::string& key) const { return integer(key) != 0; }
  const std::map<std::string, std::string>& values() const { return values_; }
  std::string path;  // the config file it was loaded from, "" if none

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace tt
