// Shared pieces of the command-line verbs (CLI11): parsing with twintrace's exit codes,
// options generated from the settings registry, loading a scene or a config.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "scene/config.h"
#include "scene/scene.h"
#include "util/shard.h"

namespace tt {

// The exit codes of every verb (one table: twintrace --help and README.md print it).
enum ExitCode : int {
  kExitOk = 0,
  kExitCheckFailed = 1,  // diff over --warn; regress: a case failed; stress: the defaults lose
  kExitOverFail = 2,     // diff over --fail
  kExitBadImage = 3,     // diff: sizes differ; render: NaN/Inf pixels
  kExitBadInput = 4,     // unreadable or invalid input (scene, config, manifest, image, JSON), or
                         // an output that cannot be written
  kExitSlower = 5,       // bench --baseline: slower than --max-slowdown
  kExitUsage = 64,       // bad command line (EX_USAGE)
  kExitInternal = 70,    // an internal error: a bug (EX_SOFTWARE)
};
const char* exitCodeTable();

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A verb's command line is a CLI::App named "twintrace VERB"; this adds the footer naming its
// exit codes ("0 same, 1 over --warn") and the help layout every verb shares.
void describeExits(CLI::App& app, const std::string& exits);

// Parses argv (argv[0] is the verb). Returns the exit code when the verb must stop now: 0 after
// printing --help, 64 after a usage error (printed to stderr); nullopt to go on.
std::optional<int> parseArgs(CLI::App& app, int argc, char** argv);

// Options that stand for switches of the settings registry: --width is resolution.width, and
// its help, type, range or choices are the registry's. sets() gives them, and every --set,
// as "key=value" assignments in command-line order.
class SwitchOptions {
 public:
  // --backend, --width, --height, --threads, --set: shared by render, bench and regress.
  void addCommon(CLI::App& app);
  CLI::Option* add(CLI::App& app, const std::string& flag, const std::string& key);
  CLI::Option* addSet(CLI::App& app);
  std::vector<std::string> sets(const CLI::App& app) const;

 private:
  std::vector<std::pair<const CLI::Option*, std::string>> keys_;  // key "" for --set
};

// "a | b | c" of backendNames(): what --backend takes.
std::string backendList();
// Throws UsageError naming `flag` unless `name` is a built-in or a plugin findBackend loads (a
// plugin:PATH that fails to load throws its InputError naming the file).
void requireBackend(const std::string& flag, const std::string& name);
// Splits "a,b" (CLI11 gives one string per occurrence) into a flat list.
std::vector<std::string> flatten(const std::vector<std::string>& items);

// --shard K/N as a util::Shard; "" is the whole run. Throws UsageError naming `flag`.
util::Shard shardOption(const std::string& flag, const std::string& text);

// Progress and summaries on stderr unless --quiet.
void setQuiet(bool quiet);
bool quiet();

// A scene and the config it renders with. `path` may be a scene file (default config) or a
// config file (<rayman>) naming its scene.
struct Job {
  Scene scene;
  Config config;
};
Job loadJob(const std::string& path);

// "key=value" from --set, applied with Config::set (errors name "--set").
void applySet(Config& config, const std::string& assignment);

}  // namespace tt
