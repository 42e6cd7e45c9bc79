// Shared pieces of the command-line verbs: argument walking and loading a scene or a config.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "scene/config.h"
#include "scene/scene.h"

namespace tt {

// Walks argv; value() takes the argument after a flag or throws UsageError.
class Args {
 public:
  Args(int argc, char** argv, int first) : args_(argv + first, argv + argc) {}
  bool done() const { return pos_ >= args_.size(); }
  const std::string& next() { return args_[pos_++]; }
  std::string value(const std::string& flag);
  int intValue(const std::string& flag);
  double numberValue(const std::string& flag);

 private:
  std::vector<std::string> args_;
  size_t pos_ = 0;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A scene and the config it renders with. `path` may be a scene file (default config) or a
// config file (<rayman>) naming its scene.
struct Job {
  Scene scene;
  Config config;
};
Job loadJob(const std::string& path);

// "key=value" from --set, applied with Config::set (errors name "--set").
void applySet(Config& config, const std::string& assignment);

// Settings shared by render, bench and regress: --backend, --width, --height, --threads, --set.
// Returns true when `flag` was one of them (and its value was consumed).
bool takeCommonFlag(const std::string& flag, Args& args, std::vector<std::string>& sets);
const char* commonFlagsHelp();

}  // namespace tt
