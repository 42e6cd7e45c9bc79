// libFuzzer harness for config files and --set assignments together (issue 14). An input is a
// document, then optionally a line "%%" and KEY=VALUE lines, one per line:
//
//   <rayman><resolution width="64" height="48"/></rayman>
//   %%
//   shadow.use=0
//   resolution.width=1e3
//
// The document is read as the CLI reads a file given to render/bench/regress (a <rayman>/<config>
// is parsed into the config; otherwise it is parsed as a <scene> and the config stays default),
// then every line goes through Config::assign, the function behind `--set` (app/cli.cpp applySet).
// Each step must either work or throw InputError; after every step each stored value must still be
// a value of its setting (type, range, choices: what code downstream reads without checking), and
// the backend and hierarchy must name a target. Anything else (a crash, a sanitizer report, another
// exception, a broken invariant, a hang) is a finding. Built and run by tools/fuzz.sh.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.h"
#include "scene/config.h"
#include "scene/loader.h"
#include "scene/settings.h"

namespace {

bool isChoice(const tt::Setting& s, const std::string& v) {
  for (const std::string& c : s.choices)
    if (c == v) return true;
  return false;
}

// What every reader of a Config relies on. Aborts (a finding) when a stored value is not one.
void checkInvariants(const tt::Config& config) {
  for (const tt::Setting& s : tt::settingsRegistry()) {
    const std::string& v = config.str(s.key);
    switch (s.type) {
      case tt::SettingType::Bool:
        if (v != "0" && v != "1") std::abort();
        break;
      case tt::SettingType::Int:
      case tt::SettingType::Float: {
        const double d = std::strtod(v.c_str(), nullptr);
        if (!std::isfinite(d) || d < s.lo || d > s.hi) std::abort();
        if (s.type == tt::SettingType::Int && d != std::floor(d)) std::abort();
        break;
      }
      case tt::SettingType::Choice:
        if (!isChoice(s, v)) std::abort();
        break;
      case tt::SettingType::List:
      case tt::SettingType::Text:
        break;
    }
  }
  // The typed options agree with the texts (the registry stored each value in its field).
  const tt::Options& o = config.options();
  if (o.render.width != std::stoi(config.str("resolution.width"))) std::abort();
  if (o.render.shadows != (config.str("shadow.use") == "1")) std::abort();
  if (std::string(tt::structureName(o.structure.type)) != config.str("hierarchy.type")) std::abort();
  if (o.backend != config.str("backend.name")) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const size_t sep = input.find("\n%%\n");
  const std::string doc(input.substr(0, sep));
  const std::string_view sets =
      sep == std::string_view::npos ? std::string_view() : input.substr(sep + 4);
  const auto quiet = [](const std::string&) {};

  tt::Config config;
  try {
    tt::parseConfig(doc, "fuzz.xml", config, quiet);
  } catch (const tt::InputError&) {
    config = tt::Config();  // the CLI stops here; go on with the defaults to reach the --set lines
    try {
      (void)tt::parseScene(doc, "fuzz.xml", quiet);  // a <scene> file keeps the default config
    } catch (const tt::InputError&) {
    }
  }
  checkInvariants(config);

  size_t start = 0;
  while (start < sets.size()) {
    size_t end = sets.find('\n', start);
    if (end == std::string_view::npos) end = sets.size();
    const std::string line(sets.substr(start, end - start));
    start = end + 1;
    try {
      (void)config.assign(line, "--set");
    } catch (const tt::InputError&) {
    }
    checkInvariants(config);
  }
  return 0;
}
