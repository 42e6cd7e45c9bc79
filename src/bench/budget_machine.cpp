// bench --budget's machine record: CPU, cores, threads, load average, date, commit, -march.
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "bench/bench_json.h"
#include "bench/budget.h"
#include "scene/settings.h"
#include "util/strings.h"

namespace tt::bench {

namespace {

std::string firstLine(const std::string& path, const std::string& prefix) {
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(prefix, 0) == 0) return util::trim(line.substr(line.find(':') + 1));
  return "";
}

}  // namespace

Machine budgetMachine(const BudgetOptions& o) {
  Machine m;
  m.cpu = firstLine("/proc/cpuinfo", "model name");
  m.cores = int(std::thread::hardware_concurrency());
  Config c;
  for (const std::string& s : o.sets)
    if (const auto kv = util::splitKeyValue(s)) c.set(kv->key, kv->value, "--set");
  m.threads = c.options().render.threads > 0 ? c.options().render.threads : m.cores;
  std::ifstream f("/proc/loadavg");
  std::getline(f, m.loadBefore);
  const nlohmann::json context = runContext();
  m.date = context.at("date").get<std::string>();
  m.commit = context.at("git_commit").get<std::string>();
  m.march = context.at("march").get<std::string>();
  return m;
}

}  // namespace tt::bench
