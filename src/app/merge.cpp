// twintrace merge: joins the --json files of the shards of one run (regress or bench --shard K/N
// on N CI jobs) into the result of the whole run, with its JSON, JUnit XML (regress) and report.
// The logic lives in src/regress/results.cpp and src/bench/shards.cpp.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "app/cli.h"
#include "app/verbs.h"
#include "bench/shards.h"
#include "core/error.h"
#include "regress/results.h"
#include "util/files.h"

namespace tt {

namespace {

struct MergeFlags {
  std::vector<std::string> files;
  std::string json, junit, reportDir;
};

std::vector<std::pair<std::string, nlohmann::json>> readDocuments(
    const std::vector<std::string>& files) {
  std::vector<std::pair<std::string, nlohmann::json>> docs;
  for (const std::string& file : files) {
    const auto text = util::readText(file);
    if (!text) throw InputError(file + ": cannot read");
    try {
      docs.emplace_back(file, nlohmann::json::parse(*text));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(file + ": not JSON: " + e.what());
    }
  }
  return docs;
}

void printMachines(const nlohmann::json& shards) {
  for (const nlohmann::json& sh : shards) {
    const nlohmann::json& c = sh.at("context");
    const std::string host = c.is_object() ? c.value("host_name", "?") : "?";
    const std::string cpu = c.is_object() ? c.value("cpu_model", "?") : "?";
    std::printf("merge: shard %s ran %zu cases in %.2f s on %s (%s)\n",
                sh.at("shard").get<std::string>().c_str(), sh.at("cases").size(),
                sh.at("seconds").get<double>(), host.c_str(), cpu.c_str());
  }
}

int mergeRegress(const std::vector<std::pair<std::string, nlohmann::json>>& docs,
                 const MergeFlags& f) {
  regress::Summary s = regress::mergeShards(docs);
  printMachines(s.shards);
  std::printf("merge: %d passed, %d failed (%d cases of %d from %s)\n", s.passed, s.failed, s.cases,
              s.total, s.manifest.c_str());
  if (!f.reportDir.empty()) {
    regress::loadImages(s);
    std::printf("merge: report %s\n",
                regress::writeReport(f.reportDir, s, regress::optionsOf(s)).c_str());
  }
  if (!f.json.empty()) util::writeTextAtomically(f.json, regress::summaryJson(s).dump(2) + "\n");
  if (!f.junit.empty()) util::writeTextAtomically(f.junit, regress::junitXml(s));
  return s.failed > 0 || s.total == 0 ? kExitCheckFailed : kExitOk;
}

void noJunit(const MergeFlags& f, const char* what) {
  if (!f.junit.empty())
    throw UsageError(std::string("--junit: ") + what +
                     " has no pass or fail (bench --baseline B --junit F gates a merged run)");
}

int mergeBench(const std::vector<std::pair<std::string, nlohmann::json>>& docs,
               const MergeFlags& f) {
  noJunit(f, "bench");
  if (!f.reportDir.empty())
    throw UsageError("--report: a merged bench has no images; rerun bench --report");
  const nlohmann::json m = bench::mergeBenchShards(docs);
  for (const nlohmann::json& sh : m.at("shards")) {
    const nlohmann::json& c = sh.at("context");
    std::printf("merge: shard %s: %zu results on %s (%s)\n",
                sh.at("shard").get<std::string>().c_str(), sh.at("results").get<size_t>(),
                c.value("host_name", "?").c_str(), c.value("cpu_model", "?").c_str());
  }
  std::printf("merge: %zu results of %zu scenes\n", m.at("results").size(),
              m.at("all_scenes").size());
  if (!f.json.empty()) util::writeTextAtomically(f.json, m.dump(2) + "\n");
  return kExitOk;
}

int mergeBudget(const MergeFlags& f) {
  noJunit(f, "bench --budget");
  std::vector<std::pair<std::string, std::string>> texts;
  for (const std::string& file : f.files)
    texts.emplace_back(file, util::readText(file).value_or(""));
  const bench::BudgetRun run = bench::mergeBudgetShards(texts);
  bench::printBudgetTables(run, stdout);
  if (!f.json.empty()) bench::writeBudgetJson(run, f.json);
  if (!f.reportDir.empty()) {
    bench::writeBudgetReport(run, f.reportDir);
    std::printf("\nreport: %s/index.html\n", f.reportDir.c_str());
  }
  return kExitOk;
}

}  // namespace

int runMerge(int argc, char** argv) {
  CLI::App app(
      "Joins the --json files of the shards 1/N .. N/N of one run (regress --shard K/N, one\n"
      "per CI job) into the result of the whole run: outcomes in the unsharded order, each\n"
      "shard's machine kept. Refuses a missing or repeated shard, shards of different runs,\n"
      "and a case measured in two shards.",
      "twintrace merge");
  describeExits(app,
                "0 every case passes, 1 a case failed, 4 unreadable, mismatched or missing shards");
  MergeFlags f;
  app.add_option("files", f.files, "the shards' --json files")->required();
  app.add_option("--json", f.json, "write the merged result as JSON to F");
  app.add_option("--junit", f.junit, "write the merged regress result as JUnit XML to F");
  app.add_option(
      "--report", f.reportDir,
      "write DIR/index.html from the shards' report images (or the references) as regress does");
  if (auto rc = parseArgs(app, argc, argv)) return *rc;
  const auto docs = readDocuments(f.files);
  if (regress::isRegressJson(docs.front().second)) return mergeRegress(docs, f);
  if (bench::isBenchJson(docs.front().second)) return mergeBench(docs, f);
  if (bench::isBudgetJson(docs.front().second)) return mergeBudget(f);
  throw InputError(docs.front().first +
                   ": not a twintrace regress, bench or bench --budget --json file");
}

}  // namespace tt
