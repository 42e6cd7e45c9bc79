#include "regress/regression.h"

#include <fnmatch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "backends/table.h"
#include "core/error.h"
#include "metrics/image_metrics.h"
#include "regress/results.h"
#include "render/pipeline.h"
#include "render/renderer.h"
#include "scene/image_size.h"
#include "scene/loader.h"
#include "util/files.h"
#include "util/interrupt.h"
#include "util/strings.h"

namespace tt::regress {

namespace fs = std::filesystem;

namespace {

std::string resolve(const fs::path& dir, const std::string& p) {
  const fs::path path(p);
  return (path.is_absolute() ? path : dir / path).lexically_normal().string();
}

double number(const std::string& value, const std::string& key, const std::string& where) {
  char* end = nullptr;
  const double d = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || !std::isfinite(d) || d < 0)
    throw InputError(where + ": " + key + " needs a non-negative number, got '" + value + "'");
  return d;
}

using util::splitList;

bool validName(const std::string& n) {
  return !n.empty() && n != "defaults" && std::all_of(n.begin(), n.end(), [](unsigned char ch) {
           return std::isalnum(ch) || ch == '_' || ch == '-' || ch == '.';
         });
}

// Applies one KEY=VALUE of a case or `defaults` line.
void applyKey(Case& c, const std::string& key, const std::string& value, const std::string& where) {
  if (key == "backends") {
    c.backends = splitList(value);
    if (c.backends.empty()) throw InputError(where + ": backends= names no backend");
    for (const std::string& b : c.backends) {
      const auto& known = backendNames();
      if (std::find(known.begin(), known.end(), b) == known.end()) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        throw InputError(where + ": unknown backend '" + b + "' (known: " + list + ")");
      }
    }
  } else if (key == "reference") {  // the manifest key, not a backend name
    c.referenceBackend = value;
  } else if (key == "image") {
    // A lossless switch is checked against the image it must not change: the other case's
    // reference, which only that case's --update may write.
    if (!validName(value)) throw InputError(where + ": image= needs a case name, got '" + value + "'");
    c.reference = value;
    c.sharedReference = true;
  } else if (key == "width" || key == "height") {
    const double d = number(value, key, where);
    const SideRange range = imageSideRange();
    if (d < range.lo || d > range.hi || d != std::floor(d))
      throw InputError(where + ": " + key + " must be a whole number in [" + std::to_string(range.lo) +
                       ", " + std::to_string(range.hi) + "], got '" + value + "'");
    (key == "width" ? c.width : c.height) = int(d);
  } else if (key == "fail") {
    c.thresholds.fail = number(value, key, where);
  } else if (key == "failpercent") {
    c.thresholds.failPercent = number(value, key, where);
  } else if (key == "hardfail") {
    c.thresholds.hardFail = number(value, key, where);
  } else if (key.find('.') != std::string::npos) {
    if (key == "backend.name" || key == "resolution.width" || key == "resolution.height")
      throw InputError(where + ": set '" + key + "' with backends=/width=/height= instead");
    Config probe;
    probe.set(key, value, where);  // throws "where: unknown setting ..." naming the line
    c.sets.push_back(key + "=" + value);
  } else {
    throw InputError(where + ": unknown key '" + key +
                     "' (backends, reference, width, height, fail, failpercent, hardfail, "
                     "or a config switch element.attribute)");
  }
}

std::string html(const std::string& s) { return util::htmlEscape(s); }

std::string describe(const Comparison& r, const Thresholds& t, int w, int h, const Image& ref) {
  if (r.sizeMismatch)
    return "size " + std::to_string(w) + "x" + std::to_string(h) + ", reference " +
           std::to_string(ref.width()) + "x" + std::to_string(ref.height());
  std::string why;
  if (r.overPercent > t.failPercent)
    why = util::formatted("%.4g%% of pixels over ", r.overPercent) + util::formatted("%g", t.fail) +
          util::formatted(" (allowed %g%%)", t.failPercent);
  if (r.maxError > t.hardFail)
    why += (why.empty() ? "" : "; ") + util::formatted("max error %.4g", r.maxError) +
           util::formatted(" > hardfail %g", t.hardFail);
  return why;
}

void printLine(std::FILE* out, const Outcome& oc) {
  std::fprintf(out, "%-5s %-20s %-13s", statusName(oc.status), oc.c.name.c_str(), oc.backend.c_str());
  if (oc.status == Status::Pass || (oc.status == Status::Fail && !oc.cmp.sizeMismatch)) {
    std::fprintf(out, " max %.5f  over %6llu (%6.3f%%)  PSNR %6.2f dB", oc.cmp.maxError,
                 (unsigned long long)oc.cmp.over, oc.cmp.overPercent,
                 std::isfinite(oc.cmp.psnr) ? oc.cmp.psnr : INFINITY);
  }
  std::fprintf(out, "  %7.1f ms", oc.ms);
  if (!oc.message.empty()) std::fprintf(out, "  %s", oc.message.c_str());
  std::fprintf(out, "\n");
}

// The cases matching the filter, each with its index among them; of those, the shard's share.
std::vector<std::pair<int, const Case*>> selectCases(const Manifest& man, const Options& o,
                                                     int* total) {
  std::vector<std::pair<int, const Case*>> mine;
  int index = 0;
  for (const Case& c : man.cases) {
    if (!matchesFilter(c.name, o.filter)) continue;
    if (o.shard.takes(size_t(index))) mine.emplace_back(index, &c);
    ++index;
  }
  *total = index;
  return mine;
}

}  // namespace

Manifest parseManifestText(const std::string& text, const std::string& path) {
  Manifest m;
  m.path = path;
  const fs::path dir = fs::path(path).parent_path();
  Case defaults;
  std::set<std::string> names;
  std::istringstream in(text);
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    const std::string where = path + ":" + std::to_string(lineNo);
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    const std::vector<std::string> w = util::words(line);
    if (w.empty()) continue;
    const bool isDefaults = w[0] == "defaults";
    Case c = defaults;
    c.where = where;
    size_t first = 1;
    if (!isDefaults) {
      if (!validName(w[0]))
        throw InputError(where + ": case name '" + w[0] + "' must be letters, digits, '_', '-' or '.'");
      if (w.size() < 2 || w[1].find('=') != std::string::npos)
        throw InputError(where + ": case '" + w[0] + "' needs an input file: NAME INPUT [KEY=VALUE ...]");
      if (!names.insert(w[0]).second) throw InputError(where + ": duplicate case '" + w[0] + "'");
      c.name = w[0];
      c.input = resolve(dir, w[1]);
      if (!fs::exists(c.input)) throw InputError(where + ": no such file '" + c.input + "'");
      c.reference = resolve(dir, c.name + ".png");
      first = 2;
    }
    const bool sharedBefore = c.sharedReference;
    for (size_t i = first; i < w.size(); ++i) {
      const auto kv = util::splitKeyValue(w[i]);
      if (!kv) throw InputError(where + ": expected KEY=VALUE, got '" + w[i] + "'");
      applyKey(c, kv->key, kv->value, where);
    }
    if (c.sharedReference && !sharedBefore) c.reference = resolve(dir, c.reference + ".png");
    if (isDefaults && c.sharedReference)
      throw InputError(where + ": image= belongs on a case line, not on defaults");
    if (isDefaults) {
      defaults = c;
      continue;
    }
    m.cases.push_back(c);
  }
  return m;
}

Manifest parseManifest(const std::string& path) {
  const auto text = util::readText(path);
  if (!text) throw InputError(path + ": cannot read the regression manifest");
  return parseManifestText(*text, path);
}

bool matchesFilter(const std::string& name, const std::string& filter) {
  if (filter.empty()) return true;
  for (const std::string& glob : splitList(filter))
    if (fnmatch(glob.c_str(), name.c_str(), 0) == 0) return true;
  return false;
}

Image readReference(const std::string& path) { return quantize8(readImage(path)); }

Comparison compareToReference(const Image& reference, const Image& result, const Thresholds& t) {
  Comparison r;
  if (reference.width() != result.width() || reference.height() != result.height()) {
    r.sizeMismatch = true;
    return r;
  }
  const PixelDiff d = diffPixels(reference, result, float(t.fail), float(t.fail), false);
  const double pixels = std::max(1.0, double(result.width()) * result.height());
  r.maxError = d.maxError;
  r.meanError = d.meanError;
  r.psnr = d.psnr;
  r.maxX = d.maxX;
  r.maxY = d.maxY;
  r.over = d.overFail;
  r.overPercent = 100.0 * double(d.overFail) / pixels;
  r.pass = r.overPercent <= t.failPercent && r.maxError <= t.hardFail;
  return r;
}

Image diffImage(const Image& a, const Image& b, float gain) {
  Image d(a.width(), a.height());
  if (a.width() != b.width() || a.height() != b.height()) return d;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      for (int ch = 0; ch < 3; ++ch)
        d.at(x, y)[ch] = std::min(1.0f, std::abs(a.at(x, y)[ch] - b.at(x, y)[ch]) * gain);
  return d;
}

Image renderCase(const Case& c, const std::string& backend, const std::vector<std::string>& extraSets,
                 int threads, double* milliseconds) {
  const auto t0 = std::chrono::steady_clock::now();
  SceneInput input = loadSceneOrConfig(c.input);
  Config& config = input.config;
  const Scene& scene = input.scene;
  config.setResolution(c.width, c.height, c.where);
  auto apply = [&](const std::string& kv, const std::string& where) {
    const auto set = util::splitKeyValue(kv);
    if (!set) throw InputError(where + ": --set needs element.attribute=value, got '" + kv + "'");
    config.set(set->key, set->value, where);
  };
  for (const std::string& s : c.sets) apply(s, c.where);
  for (const std::string& s : extraSets) apply(s, "--set");
  config.setBackend(backend, c.where);
  if (threads >= 0) config.setThreads(threads, "--threads");
  RenderStats st;
  const Image img = Pipeline(scene, config).render(&st);
  if (st.nonFinite)
    throw std::runtime_error(std::to_string(st.nonFinite) + " pixels were NaN/Inf");
  if (milliseconds)
    *milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return quantize8(img);
}

const char* statusName(Status s) {
  switch (s) {
    case Status::Pass: return "PASS";
    case Status::Fail: return "FAIL";
    case Status::New: return "NEW";
    case Status::Error: return "ERROR";
  }
  return "?";
}

Summary run(const Options& o, std::FILE* out) {
  const auto t0 = std::chrono::steady_clock::now();
  const Manifest man = parseManifest(o.manifest);
  Summary s;
  s.manifest = o.manifest, s.filter = o.filter, s.updateCommand = o.updateCommand;
  s.shard = o.shard;
  const std::vector<std::pair<int, const Case*>> mine = selectCases(man, o, &s.total);
  const int total = int(mine.size());
  for (const auto& [index, cp] : mine) {
    if (util::interrupted()) {  // Ctrl-C: the cases judged so far are the result, marked partial
      s.stoppedBy = util::signalName(util::interruptSignal());
      break;
    }
    const Case& c = *cp;
    ++s.cases;
    if (o.progress) {
      const std::chrono::duration<double> spent = std::chrono::steady_clock::now() - t0;
      o.progress(c.name, s.cases - 1, total, spent.count());
    }
    Image ref;
    bool haveRef = fs::exists(c.reference);
    std::string refError;
    if (haveRef) {
      try {
        ref = readReference(c.reference);
      } catch (const std::exception& e) {
        haveRef = false;
        refError = e.what();
      }
    }
    std::vector<Outcome> outs;
    auto judge = [&](Outcome& oc) {
      if (oc.status == Status::Error) return;
      if (!haveRef) {
        oc.status = Status::New;
        oc.message = refError.empty() ? "no reference " + c.reference + " (--update writes it)"
                                      : "unreadable reference: " + refError;
        return;
      }
      oc.reference = ref;
      oc.cmp = compareToReference(ref, oc.result, c.thresholds);
      oc.status = oc.cmp.pass ? Status::Pass : Status::Fail;
      oc.message = oc.cmp.pass ? "" : describe(oc.cmp, c.thresholds, oc.result.width(), oc.result.height(), ref);
    };
    const std::vector<std::string>& backends = o.backends.empty() ? c.backends : o.backends;
    for (const std::string& b : backends) {
      Outcome oc;
      oc.c = c;
      oc.index = index;
      oc.backend = b;
      try {
        oc.result = renderCase(c, b, o.sets, o.threads, &oc.ms);
        oc.status = Status::New;  // rendered; judge() decides
        judge(oc);
      } catch (const std::exception& e) {
        oc.status = Status::Error;
        oc.message = e.what();
      }
      outs.push_back(std::move(oc));
    }
    const bool anyBad = std::any_of(outs.begin(), outs.end(), [](const Outcome& oc) {
      return oc.status == Status::Fail || oc.status == Status::New;
    });
    if (o.update && c.sharedReference && (anyBad || !haveRef)) {
      std::fprintf(out, "KEEP  %-20s shares %s: --update does not rewrite another case's reference\n",
                   c.name.c_str(), c.reference.c_str());
    } else if (o.update && (anyBad || !haveRef)) {
      // The reference is the reference backend's image; write it only when it is new or fails.
      Image fresh;
      auto it = std::find_if(outs.begin(), outs.end(), [&](const Outcome& oc) {
        return oc.backend == c.referenceBackend && oc.status != Status::Error;
      });
      bool rendered = true;
      std::string why;
      if (it != outs.end()) {
        fresh = it->result;
      } else {
        try {
          fresh = renderCase(c, c.referenceBackend, o.sets, o.threads);
        } catch (const std::exception& e) {
          rendered = false;
          std::fprintf(out, "ERROR %-20s cannot render the reference with %s: %s\n", c.name.c_str(),
                       c.referenceBackend.c_str(), e.what());
        }
      }
      const Comparison was = haveRef ? compareToReference(ref, fresh, c.thresholds) : Comparison{};
      if (rendered && (!haveRef || !was.pass)) {
        writeImage(fresh, c.reference);
        const std::string note =
            haveRef ? "updated " + c.reference + " (was: " + describe(was, c.thresholds, fresh.width(), fresh.height(), ref) + ")"
                    : "wrote new " + c.reference;
        s.updated.push_back(c.reference);
        std::fprintf(out, "UPDATE %-19s %s, rendered by %s\n", c.name.c_str(), note.c_str(),
                     c.referenceBackend.c_str());
        ref = fresh;
        haveRef = true;
        refError.clear();
        for (Outcome& oc : outs) judge(oc);
      } else if (rendered) {
        for (Outcome& oc : outs)
          if (oc.status == Status::Fail)
            oc.message += "; the reference backend " + c.referenceBackend +
                          " still matches the reference, so --update leaves it: this backend disagrees";
      }
    }
    for (Outcome& oc : outs) {
      printLine(out, oc);
      (oc.status == Status::Pass ? s.passed : s.failed) += 1;
      s.outcomes.push_back(std::move(oc));
    }
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.progress && total > 0 && s.stoppedBy.empty()) o.progress("done", total, total, s.seconds);
  if (!s.stoppedBy.empty())
    std::fprintf(out, "PARTIAL RUN: %s stopped it after %d of %d cases\n", s.stoppedBy.c_str(), s.cases, total);
  std::fprintf(
      out,
      "regress: %d passed, %d failed, %zu reference%s updated (%d case%s from %s%s) in %.2f s\n",
      s.passed, s.failed, s.updated.size(), s.updated.size() == 1 ? "" : "s", s.cases,
      s.cases == 1 ? "" : "s", o.manifest.c_str(),
      o.shard.whole() ? ""
                      : (", shard " + o.shard.text() + " of " + std::to_string(s.total)).c_str(),
      s.seconds);
  if (s.total == 0)
    std::fprintf(out, "regress: no case matches --filter '%s'\n", o.filter.c_str());
  else if (s.cases == 0)
    std::fprintf(out, "regress: shard %s takes none of the %d cases\n", o.shard.text().c_str(),
                 s.total);
  return s;
}

std::string writeReport(const std::string& dir, Summary& s, const Options& o) {
  const fs::path root(dir);
  fs::create_directories(root / "img");
  std::vector<Outcome*> order;
  for (Outcome& oc : s.outcomes) order.push_back(&oc);
  auto rank = [](Status st) { return st == Status::Fail ? 0 : st == Status::Error ? 1 : st == Status::New ? 2 : 3; };
  std::stable_sort(order.begin(), order.end(),
                   [&](const Outcome* a, const Outcome* b) { return rank(a->status) < rank(b->status); });
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
       "<title>twintrace regress: " << s.failed << " failed, " << s.passed << " passed</title>\n"
       "<style>\n"
       "body{font-family:sans-serif;margin:1.5em;background:#fafafa;color:#222}\n"
       ".case{border:1px solid #ccc;border-left:8px solid #2a2;margin:0 0 1.2em;padding:.6em 1em;background:#fff}\n"
       ".FAIL,.ERROR{border-left-color:#d22}.NEW{border-left-color:#e90}\n"
       ".badge{display:inline-block;padding:0 .5em;border-radius:3px;color:#fff;font-weight:bold;background:#2a2}\n"
       ".badge.FAIL,.badge.ERROR{background:#d22}.badge.NEW{background:#e90}\n"
       ".imgs{display:flex;gap:1em;flex-wrap:wrap}figure{margin:.4em 0}\n"
       "img{width:320px;image-rendering:pixelated;border:1px solid #999;background:#000}\n"
       "figcaption{font-size:.85em;color:#555}code{background:#eee;padding:.1em .3em;user-select:all}\n"
       "</style></head><body>\n";
  h << "<h1>twintrace regress</h1>\n<p><b>" << s.failed << " failed</b>, " << s.passed
    << " passed, " << s.cases << " cases from <code>" << html(o.manifest) << "</code>"
    << (o.filter.empty() ? "" : ", filter <code>" + html(o.filter) + "</code>") << ", "
    << util::formatted("%.2f", s.seconds) << " s. Failing cases first.</p>\n";
  int n = 0;
  for (Outcome* oc : order) {
    oc->images = {};
    const std::string base = std::to_string(n++) + "_" + oc->c.name + "_" + oc->backend;
    const std::string st = statusName(oc->status);
    h << "<div class=\"case " << st << "\" id=\"" << html(oc->c.name + "-" + oc->backend) << "\">\n"
      << "<h2><span class=\"badge " << st << "\">" << st << "</span> " << html(oc->c.name)
      << " &middot; " << html(oc->backend) << "</h2>\n<p>";
    if (oc->status == Status::Pass || oc->status == Status::Fail) {
      if (!oc->cmp.sizeMismatch)
        h << "max error " << util::formatted("%.5f", oc->cmp.maxError) << " at (" << oc->cmp.maxX
          << ", " << oc->cmp.maxY << "), pixels over " << oc->c.thresholds.fail << ": "
          << oc->cmp.over << " (" << util::formatted("%.3f", oc->cmp.overPercent) << "%, allowed "
          << oc->c.thresholds.failPercent << "%), hardfail " << oc->c.thresholds.hardFail
          << ", PSNR "
          << (std::isfinite(oc->cmp.psnr) ? util::formatted("%.2f dB", oc->cmp.psnr)
                                          : std::string("inf"))
          << ", ";
    }
    h << util::formatted("%.1f ms", oc->ms) << ". Input <code>" << html(oc->c.input) << "</code>";
    for (const std::string& set : oc->c.sets) h << " <code>" << html(set) << "</code>";
    h << ", reference by " << html(oc->c.referenceBackend) << " at " << oc->c.width << "x"
      << oc->c.height << ".</p>\n";
    if (!oc->message.empty()) h << "<p>" << html(oc->message) << "</p>\n";
    if (oc->status != Status::Pass)
      h << "<p>If the new image is right, update the reference with:<br><code>"
        << html(o.updateCommand + " --filter " + oc->c.name + " --update") << "</code></p>\n";
    h << "<div class=\"imgs\">\n";
    auto figure = [&](const Image& img, const std::string& file,
                      const std::string& caption) -> std::string {
      if (img.width() == 0) return "";
      const std::string path = (root / "img" / file).string();
      writeImage(img, path);
      h << "<figure><img src=\"img/" << html(file) << "\" alt=\"" << html(caption) << "\"><figcaption>"
        << html(caption) << "</figcaption></figure>\n";
      return path;
    };
    ReportImages& files = oc->images;
    files.result = figure(oc->result, base + "_new.png", "new (" + oc->backend + ")");
    files.reference = figure(oc->reference, base + "_ref.png",
                             "reference (" + fs::path(oc->c.reference).filename().string() + ")");
    if (oc->result.width() > 0 && oc->reference.width() > 0 && !oc->cmp.sizeMismatch) {
      // At least x16 so small differences show beside large ones; x255 makes one 8-bit step white.
      const float gain = std::clamp(oc->cmp.maxError > 0 ? float(1.0 / oc->cmp.maxError) : 1.0f, 16.0f, 255.0f);
      files.diff = figure(
          diffImage(oc->result, oc->reference, gain), base + "_diff.png",
          "|new - reference| x" + util::formatted("%.0f", gain) + " (amplified, clamped to white)");
      // Where the difference is visible: NVIDIA's FLIP map in its magma colours (black: none).
      files.flip = figure(
          flipMapImage(oc->reference, oc->result), base + "_flip.png",
          "FLIP map (magma), mean " + util::formatted("%.5f", meanFlip(oc->reference, oc->result)));
    }
    h << "</div></div>\n";
  }
  h << "</body></html>\n";
  const std::string path = (root / "index.html").string();
  util::writeTextAtomically(path, h.str());
  return path;
}

Summary runCommand(const Options& o, const Outputs& out, std::FILE* stream) {
  Summary s = run(o, stream);
  s.context = out.context;
  const char* ci = std::getenv("CI");
  const bool inCi = ci && (std::string(ci) == "true" || std::string(ci) == "1");
  std::string reportDir = out.reportDir;
  if (reportDir.empty() && inCi && s.failed > 0) reportDir = kCiReportDir;
  if (!reportDir.empty()) {  // first, so the JSON and the JUnit XML name its images
    const std::string page = writeReport(reportDir, s, o);
    std::error_code ec;
    std::fprintf(stream, "regress: report file://%s\n", std::filesystem::absolute(page, ec).c_str());
  }
  if (!out.json.empty()) util::writeTextAtomically(out.json, summaryJson(s).dump(2) + "\n");
  if (!out.junit.empty()) util::writeTextAtomically(out.junit, junitXml(s));
  const bool updatable = std::any_of(s.outcomes.begin(), s.outcomes.end(), [](const Outcome& oc) {
    return oc.status == Status::Fail || oc.status == Status::New;
  });
  if (updatable)
    std::fprintf(stream, "regress: FAILED. If the new images are right: %s --update\n",
                 o.updateCommand.c_str());
  return s;
}

}  // namespace tt::regress
