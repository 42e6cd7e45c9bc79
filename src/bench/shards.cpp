#include "bench/shards.h"

#include <algorithm>
#include <map>
#include <set>

#include "core/error.h"
#include "util/shard.h"
#include "util/strings.h"

namespace tt::bench {

namespace {

using nlohmann::json;

util::Shard shardOf(const std::string& text, const std::string& file) {
  try {
    return util::parseShard(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(file + ": shard " + e.what());
  }
}

// Checks that the shards 1..N of `shards` (file, K/N) are there once each.
void checkComplete(const std::vector<std::pair<std::string, util::Shard>>& shards) {
  const int n = shards.front().second.n;
  std::map<int, std::string> seen;
  for (const auto& [file, s] : shards) {
    if (s.n != n)
      throw InputError(file + ": shard " + s.text() + " is not one of " + std::to_string(n) +
                       " like " + shards.front().first);
    if (!seen.emplace(s.k, file).second)
      throw InputError(file + ": shard " + s.text() + " again (also " + seen[s.k] + ")");
  }
  for (int k = 1; k <= n; ++k)
    if (!seen.count(k))
      throw InputError("merge: shard " + std::to_string(k) + "/" + std::to_string(n) +
                       " is missing (given: " + std::to_string(shards.size()) + " files)");
}

size_t indexIn(const std::vector<std::string>& all, const std::string& item) {
  return size_t(std::find(all.begin(), all.end(), item) - all.begin());
}

void sameAs(const json& a, const json& b, const char* key, const std::string& file) {
  if (a.value(key, json()) != b.value(key, json()))
    throw InputError(file + ": another run (its " + key + " differs from the other shards')");
}

std::string caseKey(const json& r) {
  return r.at("scene").get<std::string>() + " | " + r.at("backend").get<std::string>() + " | " +
         r.at("preset").get<std::string>();
}

}  // namespace

bool isBenchJson(const json& doc) {
  return doc.is_object() && doc.value("tool", "") == "twintrace bench";
}

bool isBudgetJson(const json& doc) {
  return doc.is_object() && doc.value("tool", "") == "twintrace bench --budget";
}

json mergeBenchShards(const ShardFiles& files) {
  ShardFiles docs = files;
  std::vector<std::pair<std::string, util::Shard>> shards;
  for (const auto& [file, doc] : docs) {
    if (!isBenchJson(doc)) throw InputError(file + ": not a twintrace bench --json document");
    if (doc.contains("shards"))
      throw InputError(file + ": already a merged result; merge the shards' own files");
    shards.emplace_back(file, shardOf(doc.value("shard", "1/1"), file));
  }
  checkComplete(shards);
  std::stable_sort(docs.begin(), docs.end(), [](const auto& a, const auto& b) {
    return util::parseShard(a.second.value("shard", "1/1")).k <
           util::parseShard(b.second.value("shard", "1/1")).k;
  });
  json merged = docs.front().second;
  json results = json::array(), record = json::array();
  std::set<std::string> cases;
  std::vector<std::string> partial;  // the shards a signal stopped, and why
  const json* sized = nullptr;       // the first shard with results: its frame size and threads
  for (const auto& [file, doc] : docs) {
    for (const char* key : {"all_scenes", "runs", "warmup", "camera"})
      sameAs(merged, doc, key, file);
    if (!doc.at("results").empty()) {
      if (sized)
        for (const char* key : {"width", "height", "threads"}) sameAs(*sized, doc, key, file);
      else
        sized = &doc;
    }
    for (json r : doc.at("results")) {
      if (!cases.insert(caseKey(r)).second)
        throw InputError(file + ": case " + caseKey(r) +
                         " is in another shard too: a cell is never measured on two machines");
      r["shard"] = doc.at("shard");
      results.push_back(r);
    }
    if (doc.contains("partial") && !doc.at("partial").is_null())
      partial.push_back(doc.at("shard").get<std::string>() + ": " +
                        doc.at("partial").get<std::string>());
    record.push_back({{"shard", doc.at("shard")},
                      {"context", doc.at("context")},
                      {"results", doc.at("results").size()}});
  }
  const auto all = merged.at("all_scenes").get<std::vector<std::string>>();
  std::stable_sort(results.begin(), results.end(), [&](const json& a, const json& b) {
    return indexIn(all, a.at("scene")) < indexIn(all, b.at("scene"));
  });
  if (sized)
    for (const char* key : {"width", "height", "threads"}) merged[key] = (*sized)[key];
  merged.erase("context");  // each result's machine is its shard's
  merged["shard"] = "1/1";
  merged["shards"] = record;
  if (merged.contains("partial"))
    merged["partial"] = partial.empty() ? json() : json(util::join(partial, "; "));
  merged["results"] = results;
  return merged;
}

namespace {

void sameRun(const BudgetRun& a, const BudgetRun& b, const std::string& file) {
  const BudgetOptions &x = a.options, &y = b.options;
  std::vector<std::string> rx, ry;
  for (const Resolution& r : x.resolutions) rx.push_back(r.label());
  for (const Resolution& r : y.resolutions) ry.push_back(r.label());
  const char* differs = a.allScenes != b.allScenes                 ? "scenes"
                        : x.budgetsMs != y.budgetsMs               ? "budgets"
                        : rx != ry                                 ? "resolutions"
                        : x.backends != y.backends                 ? "backends"
                        : x.runs != y.runs || x.warmup != y.warmup ? "runs"
                                                                   : nullptr;
  if (differs)
    throw InputError(file + ": another run (its " + std::string(differs) +
                     " differ from the other shards')");
}

std::vector<std::string> rowsOf(const BudgetRun& run) {
  std::vector<std::string> rows;
  for (const CellResult& c : run.cells)
    if (std::find(rows.begin(), rows.end(), c.scene) == rows.end()) rows.push_back(c.scene);
  return rows;
}

}  // namespace

BudgetRun mergeBudgetShards(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::pair<std::string, BudgetRun>> runs;
  std::vector<std::pair<std::string, util::Shard>> shards;
  for (const auto& [file, text] : files) {
    runs.emplace_back(file, budgetFromJson(text, file));
    if (files.size() == 1 && runs.back().second.options.shard.whole())
      return runs.back()
          .second;  // one whole run (merged before, or never sharded): read back as is
    if (!runs.back().second.shards.empty())
      throw InputError(file + ": already a merged result; merge the shards' own files");
    shards.emplace_back(file, runs.back().second.options.shard);
  }
  checkComplete(shards);
  std::stable_sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) {
    return a.second.options.shard.k < b.second.options.shard.k;
  });
  BudgetRun m = runs.front().second;
  m.cells.clear(), m.errors.clear(), m.thesis.clear(), m.seconds = 0.0;
  m.options.shard = util::Shard{};
  std::set<std::string> cells;
  std::vector<std::string> stops;
  for (const auto& [file, r] : runs) {
    sameRun(m, r, file);
    for (const CellResult& c : r.cells)
      if (!cells.insert(c.scene + " " + c.resolution.label() + " " + c.backend).second)
        throw InputError(file + ": cell " + c.scene + " " + c.resolution.label() + " " + c.backend +
                         " is in another shard too: a cell is never measured on two machines");
    m.cells.insert(m.cells.end(), r.cells.begin(), r.cells.end());
    m.errors.insert(m.errors.end(), r.errors.begin(), r.errors.end());
    m.thesis.insert(m.thesis.end(), r.thesis.begin(), r.thesis.end());
    m.complete = m.complete && r.complete;
    if (!r.stopReason.empty()) stops.push_back(r.options.shard.text() + ": " + r.stopReason);
    m.seconds += r.seconds;
    m.shards.push_back({r.options.shard.text(), r.machine, rowsOf(r), r.seconds});
  }
  m.stopReason = util::join(stops, "; ");
  const auto order = [&](const std::string& scene) { return indexIn(m.allScenes, scene); };
  std::stable_sort(m.cells.begin(), m.cells.end(), [&](const CellResult& a, const CellResult& b) {
    return order(a.scene) < order(b.scene);
  });
  std::stable_sort(m.errors.begin(), m.errors.end(), [&](const ErrorSet& a, const ErrorSet& b) {
    return order(a.scene) < order(b.scene);
  });
  std::stable_sort(m.thesis.begin(), m.thesis.end(), [&](const ThesisRow& a, const ThesisRow& b) {
    return order(a.scene) < order(b.scene);
  });
  return m;
}

}  // namespace tt::bench
