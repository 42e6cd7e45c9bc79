#include "regress/results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "core/error.h"
#include "util/junit.h"
#include "util/strings.h"

namespace tt::regress {

namespace {

using nlohmann::json;

constexpr const char* kTool = "twintrace regress";

json number(double v) {
  return std::isfinite(v) ? json(v) : json();
}

Status statusFrom(const std::string& name, const std::string& where) {
  for (Status s : {Status::Pass, Status::Fail, Status::New, Status::Error})
    if (name == statusName(s)) return s;
  throw InputError(where + ": unknown status '" + name + "'");
}

json imagesJson(const ReportImages& i) {
  return {{"new", i.result}, {"ref", i.reference}, {"diff", i.diff}, {"flip", i.flip}};
}

json outcomeJson(const Outcome& oc) {
  const Case& c = oc.c;
  json j = {{"case", c.name},
            {"index", oc.index},
            {"backend", oc.backend},
            {"status", statusName(oc.status)},
            {"ms", oc.ms},
            {"message", oc.message},
            {"where", c.where},
            {"input", c.input},
            {"reference_file", c.reference},
            {"reference_backend", c.referenceBackend},
            {"sets", c.sets},
            {"width", c.width},
            {"height", c.height},
            {"thresholds",
             {{"fail", c.thresholds.fail},
              {"failpercent", c.thresholds.failPercent},
              {"hardfail", c.thresholds.hardFail}}}};
  if (oc.status == Status::Pass || oc.status == Status::Fail)
    j["comparison"] = {{"max_error", oc.cmp.maxError},
                       {"mean_error", oc.cmp.meanError},
                       {"max_x", oc.cmp.maxX},
                       {"max_y", oc.cmp.maxY},
                       {"psnr", number(oc.cmp.psnr)},
                       {"pixels_over", oc.cmp.over},
                       {"percent_over", oc.cmp.overPercent},
                       {"size_mismatch", oc.cmp.sizeMismatch}};
  if (!oc.images.result.empty()) j["images"] = imagesJson(oc.images);
  return j;
}

Comparison comparisonFrom(const json& j, const Thresholds& t) {
  Comparison r;
  r.maxError = j.at("max_error").get<double>();
  r.meanError = j.at("mean_error").get<double>();
  r.maxX = j.value("max_x", 0);
  r.maxY = j.value("max_y", 0);
  r.psnr = j.at("psnr").is_null() ? INFINITY : j.at("psnr").get<double>();
  r.over = j.at("pixels_over").get<uint64_t>();
  r.overPercent = j.at("percent_over").get<double>();
  r.sizeMismatch = j.at("size_mismatch").get<bool>();
  r.pass = !r.sizeMismatch && r.overPercent <= t.failPercent && r.maxError <= t.hardFail;
  return r;
}

Outcome outcomeFrom(const json& j, const std::string& where) {
  Outcome oc;
  Case& c = oc.c;
  c.name = j.at("case").get<std::string>();
  oc.index = j.at("index").get<int>();
  oc.backend = j.at("backend").get<std::string>();
  oc.status = statusFrom(j.at("status").get<std::string>(), where);
  oc.ms = j.at("ms").get<double>();
  oc.message = j.at("message").get<std::string>();
  c.where = j.at("where").get<std::string>();
  c.input = j.at("input").get<std::string>();
  c.reference = j.at("reference_file").get<std::string>();
  c.referenceBackend = j.at("reference_backend").get<std::string>();
  c.sets = j.at("sets").get<std::vector<std::string>>();
  c.width = j.at("width").get<int>();
  c.height = j.at("height").get<int>();
  const json& t = j.at("thresholds");
  c.thresholds = {t.at("fail").get<double>(), t.at("failpercent").get<double>(),
                  t.at("hardfail").get<double>()};
  if (j.contains("comparison")) oc.cmp = comparisonFrom(j.at("comparison"), c.thresholds);
  if (j.contains("images")) {
    const json& i = j.at("images");
    oc.images = {i.at("new").get<std::string>(), i.at("ref").get<std::string>(),
                 i.at("diff").get<std::string>(), i.at("flip").get<std::string>()};
  }
  return oc;
}

// "max error 0.0118, 812 pixels over 0.002 (1.057%), PSNR 41.20 dB".
std::string numbers(const Outcome& oc) {
  if (oc.cmp.sizeMismatch) return "image size differs from the reference";
  return util::formatted("max error %.5f", oc.cmp.maxError) + ", " + std::to_string(oc.cmp.over) +
         " pixels over " + util::formatted("%g", oc.c.thresholds.fail) +
         util::formatted(" (%.3f%%)", oc.cmp.overPercent) + ", PSNR " +
         (std::isfinite(oc.cmp.psnr) ? util::formatted("%.2f dB", oc.cmp.psnr) : "inf");
}

std::string detail(const Outcome& oc) {
  const Thresholds& t = oc.c.thresholds;
  std::string s = oc.message + "\n";
  if (oc.status == Status::Fail) s += numbers(oc) + "\n";
  s += "thresholds: fail " + util::formatted("%g", t.fail) + ", failpercent " +
       util::formatted("%g", t.failPercent) + ", hardfail " + util::formatted("%g", t.hardFail) +
       "\n";
  s += "case: " + oc.c.where + "\ninput: " + oc.c.input + "\nreference: " + oc.c.reference + "\n";
  if (!oc.c.sets.empty()) s += "sets: " + util::join(oc.c.sets, " ") + "\n";
  const ReportImages& i = oc.images;
  for (const auto& [label, file] : {std::pair{"new image", i.result},
                                    {"reference image", i.reference},
                                    {"diff image", i.diff},
                                    {"FLIP map", i.flip}})
    if (!file.empty()) s += std::string(label) + ": " + file + "\n";
  return s;
}

util::JUnitCase junitCase(const Outcome& oc) {
  util::JUnitCase jc;
  jc.name = oc.c.name;
  jc.classname = "regress." + oc.backend;
  jc.seconds = oc.ms / 1000.0;
  if (oc.status == Status::Pass) return jc;
  jc.kind =
      oc.status == Status::Error ? util::JUnitCase::Kind::Error : util::JUnitCase::Kind::Failure;
  jc.message = oc.status == Status::Fail ? numbers(oc) + ": " + oc.message : oc.message;
  jc.text = detail(oc);
  return jc;
}

std::string hostsOf(const Summary& s) {
  std::set<std::string> hosts;
  if (s.context.is_object()) hosts.insert(s.context.value("host_name", ""));
  if (s.shards.is_array())
    for (const json& sh : s.shards)
      if (sh.contains("context") && sh.at("context").is_object())
        hosts.insert(sh.at("context").value("host_name", ""));
  hosts.erase("");
  return util::join(std::vector<std::string>(hosts.begin(), hosts.end()), ",");
}

// What each shard brings to a merged summary: its machine, time and case names.
json shardRecord(const Summary& s) {
  std::vector<std::string> names;
  for (const Outcome& oc : s.outcomes)
    if (names.empty() || names.back() != oc.c.name) names.push_back(oc.c.name);
  return {
      {"shard", s.shard.text()}, {"context", s.context}, {"seconds", s.seconds}, {"cases", names}};
}

void checkAgrees(const Summary& first, const Summary& s, const std::string& file) {
  if (s.shard.n != first.shard.n)
    throw InputError(file + ": shard " + s.shard.text() + " is not one of " +
                     std::to_string(first.shard.n) + " like the first file's " +
                     first.shard.text());
  if (s.total != first.total || s.filter != first.filter)
    throw InputError(file + ": another run (" + std::to_string(s.total) + " cases, filter '" +
                     s.filter + "') than the first file's (" + std::to_string(first.total) +
                     " cases, filter '" + first.filter + "')");
}

}  // namespace

bool isRegressJson(const json& doc) {
  return doc.is_object() && doc.value("tool", "") == kTool;
}

json summaryJson(const Summary& s) {
  json outcomes = json::array();
  for (const Outcome& oc : s.outcomes) outcomes.push_back(outcomeJson(oc));
  json j = {{"tool", kTool},           {"manifest", s.manifest},
            {"filter", s.filter},      {"update_command", s.updateCommand},
            {"shard", s.shard.text()}, {"total", s.total},
            {"cases", s.cases},        {"passed", s.passed},
            {"failed", s.failed},      {"seconds", s.seconds},
            {"updated", s.updated},    {"outcomes", outcomes}};
  if (!s.context.is_null()) j["context"] = s.context;
  if (!s.shards.is_null()) j["shards"] = s.shards;
  j["partial"] = s.stoppedBy.empty() ? json() : json(s.stoppedBy + " stopped the run");
  return j;
}

Summary summaryFromJson(const json& doc, const std::string& where) {
  if (!isRegressJson(doc)) throw InputError(where + ": not a twintrace regress --json document");
  try {
    Summary s;
    s.manifest = doc.at("manifest").get<std::string>();
    s.filter = doc.at("filter").get<std::string>();
    s.updateCommand = doc.at("update_command").get<std::string>();
    s.shard = util::parseShard(doc.at("shard").get<std::string>());
    s.total = doc.at("total").get<int>();
    s.cases = doc.at("cases").get<int>();
    s.passed = doc.at("passed").get<int>();
    s.failed = doc.at("failed").get<int>();
    s.seconds = doc.at("seconds").get<double>();
    s.updated = doc.at("updated").get<std::vector<std::string>>();
    s.context = doc.value("context", json());
    s.shards = doc.value("shards", json());
    for (const json& o : doc.at("outcomes")) s.outcomes.push_back(outcomeFrom(o, where));
    return s;
  } catch (const json::exception& e) {
    throw InputError(where + ": malformed regress JSON: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(where + ": shard " + e.what());
  }
}

std::string junitXml(const Summary& s) {
  util::JUnitSuite suite{"regress", hostsOf(s), {}};
  for (const Outcome& oc : s.outcomes) suite.cases.push_back(junitCase(oc));
  return util::junitXml("twintrace regress", {suite});
}

Summary mergeShards(const std::vector<std::pair<std::string, json>>& docs) {
  if (docs.empty()) throw InputError("merge: no regress JSON given");
  std::vector<std::pair<std::string, Summary>> parts;
  for (const auto& [file, doc] : docs) parts.emplace_back(file, summaryFromJson(doc, file));
  std::stable_sort(parts.begin(), parts.end(), [](const auto& a, const auto& b) {
    return a.second.shard.k < b.second.shard.k;
  });
  const Summary& first = parts.front().second;
  Summary m = first;
  m.outcomes.clear(), m.updated.clear();
  m.passed = m.failed = m.cases = 0;
  m.seconds = 0.0;
  m.shard = util::Shard{};
  m.context = json();
  m.shards = json::array();
  std::map<int, std::string> seen;  // shard K -> file
  std::set<std::pair<std::string, std::string>> cells;
  for (const auto& [file, p] : parts) {
    checkAgrees(first, p, file);
    if (!p.shards.is_null() && !p.shards.empty())
      throw InputError(file + ": already a merged result; merge the shards' own files");
    if (!seen.emplace(p.shard.k, file).second)
      throw InputError(file + ": shard " + p.shard.text() + " again (also " + seen[p.shard.k] +
                       ")");
    for (const Outcome& oc : p.outcomes)
      if (!cells.emplace(oc.c.name, oc.backend).second)
        throw InputError(file + ": case " + oc.c.name + " on " + oc.backend +
                         " is in another shard too: a cell is never measured on two machines");
    m.outcomes.insert(m.outcomes.end(), p.outcomes.begin(), p.outcomes.end());
    m.updated.insert(m.updated.end(), p.updated.begin(), p.updated.end());
    m.passed += p.passed, m.failed += p.failed, m.cases += p.cases;
    m.seconds += p.seconds;
    m.shards.push_back(shardRecord(p));
  }
  for (int k = 1; k <= first.shard.n; ++k)
    if (!seen.count(k))
      throw InputError("merge: shard " + std::to_string(k) + "/" + std::to_string(first.shard.n) +
                       " is missing (given: " + std::to_string(parts.size()) + " files)");
  std::stable_sort(m.outcomes.begin(), m.outcomes.end(),
                   [](const Outcome& a, const Outcome& b) { return a.index < b.index; });
  return m;
}

Options optionsOf(const Summary& s) {
  Options o;
  o.manifest = s.manifest;
  o.filter = s.filter;
  o.updateCommand = s.updateCommand;
  return o;
}

void loadImages(Summary& s) {
  auto load = [](const std::string& file, bool quantized) {
    std::error_code ec;
    if (file.empty() || !std::filesystem::exists(file, ec)) return Image();
    try {
      return quantized ? readReference(file) : readImage(file);
    } catch (const std::exception&) {
      return Image();
    }
  };
  for (Outcome& oc : s.outcomes) {
    oc.result = load(oc.images.result, false);
    oc.reference = load(oc.images.reference.empty() ? oc.c.reference : oc.images.reference, true);
    if (oc.status != Status::Pass && oc.status != Status::Fail && oc.images.reference.empty())
      oc.reference = Image();  // no comparison was made: show what the run showed
  }
}

}  // namespace tt::regress
