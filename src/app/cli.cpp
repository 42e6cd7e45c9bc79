#include "app/cli.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "scene/loader.h"
#include "util/strings.h"

namespace tt {

std::string Args::value(const std::string& flag) {
  if (done()) throw UsageError(flag + " needs a value");
  return next();
}

int Args::intValue(const std::string& flag) {
  const std::string v = value(flag);
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || n < INT32_MIN || n > INT32_MAX)
    throw UsageError(flag + " needs an integer, got '" + v + "'");
  return int(n);
}

double Args::numberValue(const std::string& flag) {
  const std::string v = value(flag);
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(d))
    throw UsageError(flag + " needs a number, got '" + v + "'");
  return d;
}

Job loadJob(const std::string& path) {
  SceneInput in = loadSceneOrConfig(path);
  return Job{std::move(in.scene), std::move(in.config)};
}

void applySet(Config& config, const std::string& assignment) {
  const auto kv = util::splitKeyValue(assignment);
  if (!kv) throw UsageError("--set needs element.attribute=value, got '" + assignment + "'");
  config.set(kv->key, kv->value, "--set");
}

bool takeCommonFlag(const std::string& flag, Args& args, std::vector<std::string>& sets) {
  if (flag == "--set") sets.push_back(args.value(flag));
  else if (flag == "--backend") sets.push_back("backend.name=" + args.value(flag));
  else if (flag == "--width") sets.push_back("resolution.width=" + std::to_string(args.intValue(flag)));
  else if (flag == "--height") sets.push_back("resolution.height=" + std::to_string(args.intValue(flag)));
  else if (flag == "--threads") sets.push_back("threads.value=" + std::to_string(args.intValue(flag)));
  else return false;
  return true;
}

const char* commonFlagsHelp() {
  return "  --backend B        traversal backend: thesis | embree (config: backend.name)\n"
         "  --width W          image width (config: resolution.width)\n"
         "  --height H         image height (config: resolution.height)\n"
         "  --threads N        render threads, 0 = all cores (config: threads.value)\n"
         "  --set K=V          any config switch, e.g. --set shadow.use=0 (see --list-settings)\n";
}

}  // namespace tt
