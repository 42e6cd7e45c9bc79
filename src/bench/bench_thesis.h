// `twintrace bench --thesis`: the thesis's experiments (tools/thesis_tables.txt) rerun with the
// switches that exist, printed beside the published figures. A row whose switch is missing
// (unknown key or rejected value) prints "n/a (switch missing)" instead of a number.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "backends/table.h"
#include "bench/bench.h"

namespace tt::bench {

struct ThesisTable {
  std::string id, title, vs, note, where;
  std::vector<std::string> base;  // key=value (or preset=NAME, scene=FILE, lights=N)
  struct Col { std::string name; std::vector<std::string> sets; };
  struct Row { std::string name; std::vector<std::string> sets; std::vector<double> published; std::string where; };
  std::vector<Col> cols;
  std::vector<Row> rows;
};

// Throws InputError naming file:line on a malformed line or a row whose figure count differs
// from the table's column count.
std::vector<ThesisTable> parseThesisTables(const std::string& text, const std::string& file);
std::vector<ThesisTable> loadThesisTables(const std::string& path);

struct ThesisOptions {
  std::vector<std::string> tables;  // ids to run; empty: all
  std::vector<std::string> backends{defaultBackend().name};
  std::vector<std::string> commonSets;  // --set/--threads/... applied after each cell's settings
  int runs = 15, warmup = 2;
  std::string json;  // optional: every cell's raw runs
};

// Runs and prints every selected table. Each table (per backend) is one interleaved run of its
// cells and its baseline's (its first row, or the same cells of its `vs` table), so every row
// is paired with a baseline measured in the same rounds; identical cells within it run once.
void runThesisTables(const std::vector<ThesisTable>& tables, const std::vector<Preset>& presets,
                     const ThesisOptions& options, std::FILE* out, const util::Progress* progress);

}  // namespace tt::bench
