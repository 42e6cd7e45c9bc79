#include "app/cli.h"

#include <cstdio>
#include <map>

#include "backends/table.h"
#include "core/error.h"
#include "scene/loader.h"
#include "scene/presets.h"
#include "scene/settings.h"
#include "util/progress.h"
#include "util/strings.h"

namespace tt {

namespace {


// The registry's check of a value (type, range, choices) as a CLI11 validator.
CLI::Validator registryCheck(const std::string& key, const std::string& flag) {
  return CLI::Validator(
      [key, flag](std::string& value) -> std::string {
        // A plugin is loaded where it is used: one that fails to is bad input (exit 4), not usage.
        if (key == "backend.name" && value.rfind("plugin:", 0) == 0) return "";
        try {
          checkSetting(key, value, flag);
          return "";
        } catch (const InputError& e) {
          const std::string m = e.what(), prefix = flag + ": ";  // CLI11 names the flag itself
          return m.rfind(prefix, 0) == 0 ? m.substr(prefix.size()) : m;
        }
      },
      "");
}

std::string registryHelp(const Setting& s) {
  std::string help = s.help + " (" + s.key + ", default " + (s.defaultValue.empty() ? "\"\"" : s.defaultValue);
  if (s.needs || s.backendOwn) help += "; " + describeAppliesTo(s);
  return help + ")";
}

}  // namespace

const char* exitCodeTable() {
  return "exit codes (every verb):\n"
         "   0  ok\n"
         "   1  check failed: diff over --warn; regress, merge: a case failed or none ran; stress: the\n"
         "      config defaults do not win; check-backend: a case failed\n"
         "   2  diff: over --fail\n"
         "   3  diff: the images differ in size; render: NaN/Inf pixels (written black)\n"
         "   4  unreadable or invalid input (scene, config, manifest, image, presets, JSON\n"
         "      baseline, a plugin that fails to load), or an output file that cannot be written\n"
         "   5  bench --baseline: a case is slower than --max-slowdown\n"
         "  64  usage: unknown option or verb, missing or out-of-range value\n"
         "  70  internal error (a bug: please report it)\n";
}

void describeExits(CLI::App& app, const std::string& exits) {
  app.footer("\nexit codes: " + exits + "; 64 usage; 70 internal error (twintrace --help lists them all)");
  app.get_formatter()->column_width(34);
}

std::optional<int> parseArgs(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "%s: %s (see %s --help)\n", app.get_name().c_str(), e.what(), app.get_name().c_str());
    return kExitUsage;
  }
  return std::nullopt;
}

void SwitchOptions::addCommon(CLI::App& app) {
  add(app, "--backend", "backend.name");
  add(app, "--width", "resolution.width");
  add(app, "--height", "resolution.height");
  add(app, "--threads", "threads.value");
  addSet(app);
}

CLI::Option* SwitchOptions::add(CLI::App& app, const std::string& flag, const std::string& key) {
  const Setting* s = findSetting(key);
  if (!s) throw std::logic_error("no setting '" + key + "' for " + flag);
  CLI::Option* o = app.add_option(flag)->description(registryHelp(*s));
  o->type_name(key == "backend.name" ? backendList() : describeValues(*s));
  o->allow_extra_args(false)->check(registryCheck(key, flag));
  keys_.emplace_back(o, key);
  return o;
}

CLI::Option* SwitchOptions::addSet(CLI::App& app) {
  CLI::Option* o = app.add_option("--set")->description(
      "any config switch, e.g. --set shadow.use=0 (see twintrace render --list-settings)");
  o->type_name("KEY=VALUE")->allow_extra_args(false)->take_all();  // --set A --set B: both
  o->check(CLI::Validator(
      [](std::string& v) -> std::string {
        return util::splitKeyValue(v) ? "" : "--set needs element.attribute=value, got '" + v + "'";
      },
      ""));
  keys_.emplace_back(o, "");
  return o;
}

std::vector<std::string> SwitchOptions::sets(const CLI::App& app) const {
  std::map<const CLI::Option*, size_t> seen;
  std::vector<std::string> out;
  for (const CLI::Option* o : app.parse_order()) {
    for (const auto& [opt, key] : keys_) {
      if (opt != o) continue;
      const std::string& value = o->results().at(seen[o]++);
      out.push_back(key.empty() ? value : key + "=" + value);
    }
  }
  return out;
}

std::string backendList() {
  std::string s;
  for (const std::string& b : backendNames()) s += (s.empty() ? "" : " | ") + b;
  return s;
}

void requireBackend(const std::string& flag, const std::string& name) {
  if (name.rfind("plugin:", 0) == 0) {
    findBackend(name);  // a plugin that fails to load: InputError naming the file (exit 4)
    return;
  }
  try {
    findBackend(name);
  } catch (const InputError&) {
    throw UsageError(flag + ": unknown backend '" + name + "' (" + backendList() + ", or plugin:PATH.so)");
  }
}

std::vector<std::string> flatten(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const std::string& i : items)
    for (const std::string& s : util::splitList(i)) out.push_back(s);
  return out;
}

util::Shard shardOption(const std::string& flag, const std::string& text) {
  if (text.empty()) return {};
  try {
    return util::parseShard(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(flag + " " + e.what());
  }
}

void setQuiet(bool q) { util::setQuiet(q); }
bool quiet() { return util::quiet(); }

Job loadJob(const std::string& path) {
  SceneInput in = loadSceneOrConfig(path);
  if (!in.isConfig) applySceneFileDefaults(in.scene, in.config);
  return Job{std::move(in.scene), std::move(in.config)};
}

void applySet(Config& config, const std::string& assignment) {
  if (!config.assign(assignment, "--set"))
    throw UsageError("--set needs element.attribute=value, got '" + assignment + "'");
}

}  // namespace tt
