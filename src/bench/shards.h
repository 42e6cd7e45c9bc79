// The shards of one bench run (bench --shard K/N on N CI jobs) joined into the whole run's
// result (twintrace merge): the plain bench's JSON, and bench --budget's run with its tables.
// Every cell comes from one shard, measured on one machine; each shard's machine is kept.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/budget.h"

namespace tt::bench {

using ShardFiles = std::vector<std::pair<std::string, nlohmann::json>>;  // (file name, document)

bool isBenchJson(const nlohmann::json& doc);   // bench --json
bool isBudgetJson(const nlohmann::json& doc);  // bench --budget --json

// The plain bench's shards as one document: results in the unsharded run's order (scene, then
// backend and preset), each marked with its shard, and "shards" with each shard's context.
// Throws InputError (naming the file) when a shard is missing or repeated, the shards disagree
// on N, the scenes, runs, warm-up, camera or size, or a case (scene, backend, preset) is in two.
nlohmann::json mergeBenchShards(const ShardFiles& files);

// bench --budget's shards as one run: the cells in the unsharded run's order, so its tables have
// one run's layout; BudgetRun::shards keeps each shard's machine and scenes. Throws InputError
// as mergeBenchShards does, and for a cell (scene, resolution, backend) in two shards.
// `texts` are (file name, the file's text): read as written, the switches in their order.
BudgetRun mergeBudgetShards(const std::vector<std::pair<std::string, std::string>>& texts);

}  // namespace tt::bench
