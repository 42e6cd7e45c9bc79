#include "scene/config.h"

#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "util/strings.h"

namespace tt {

Config::Config() {
  for (const Setting& s : settingsRegistry()) values_[s.key] = s.defaultValue;
}

void Config::set(const std::string& key, const std::string& value, const std::string& where) {
  checkSetting(key, value, where);
  values_[key] = value;
}

bool Config::assign(const std::string& assignment, const std::string& where) {
  const auto kv = util::splitKeyValue(assignment);
  if (!kv) return false;
  set(kv->key, kv->value, where);
  return true;
}

bool Config::has(const std::string& key) const { return findSetting(key) != nullptr; }

const std::string& Config::str(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw InputError("internal: unknown setting '" + key + "'");
  return it->second;
}

int Config::integer(const std::string& key) const { return static_cast<int>(std::lround(number(key))); }

double Config::number(const std::string& key) const { return std::strtod(str(key).c_str(), nullptr); }

bool Config::isDefault(const std::string& key) const {
  const Setting* s = findSetting(key);
  return s && str(key) == s->defaultValue;
}

uint32_t Config::target() const { return targetOf(str("backend.name"), str("hierarchy.type")); }

}  // namespace tt
