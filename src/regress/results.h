// The regression's results outside the process: the JSON of regress --json (and back), the
// JUnit XML of regress --junit, and the merge of the JSON of shards (regress --shard K/N) run
// by N CI jobs into the result of one run (twintrace merge).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "regress/regression.h"

namespace tt::regress {

// Every outcome (case, backend, status, numbers, time, report images) and the totals, the shard
// and the machine, for regress --json. A document is marked {"tool": "twintrace regress"}.
nlohmann::json summaryJson(const Summary& s);

// The summary a summaryJson document holds (without images; Outcome::images names their
// files). Throws InputError naming `where` when it is not one.
Summary summaryFromJson(const nlohmann::json& doc, const std::string& where);

// One <testcase> per case and backend (classname regress.BACKEND, name the case), its time, and
// for a failing one a <failure> whose message carries max error, pixels over, PSNR and whose
// text names the input, the reference and the report's images.
std::string junitXml(const Summary& s);

// Joins the shards 1/N .. N/N of one regression (file name, document) into the summary of the
// whole run: outcomes in the unsharded run's order, totals summed, each shard's machine kept in
// Summary::shards. Throws InputError (naming the file) when a shard is missing or repeated, the
// shards disagree on N, the manifest's case count or the filter, or a case appears twice.
Summary mergeShards(const std::vector<std::pair<std::string, nlohmann::json>>& docs);

// True when the document is a summaryJson one.
bool isRegressJson(const nlohmann::json& doc);

// The Options a summary was run with (manifest, filter, update command), for writeReport.
Options optionsOf(const Summary& s);

// Reads the images a summary's outcomes name (the report's new and reference images, else the
// case's reference file), so writeReport can draw a merged run's page. Missing files are skipped.
void loadImages(Summary& s);

}  // namespace tt::regress
