#include "bench/bench_thesis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "metrics/statistics.h"
#include "scene/loader.h"
#include "util/files.h"
#include "util/strings.h"

namespace tt::bench {

static std::vector<std::string> splitBar(const std::string& s) {
  return util::split(s, '|', true);
}
using util::words;

std::vector<ThesisTable> parseThesisTables(const std::string& text, const std::string& file) {
  std::vector<ThesisTable> out;
  for (const util::Line& line : util::contentLines(text)) {
    const std::string where = file + ":" + std::to_string(line.number);
    const auto [word, rest] = util::firstWord(line.text);
    if (word == "table") {
      const auto p = splitBar(rest);
      ThesisTable tab;
      tab.id = p.at(0);
      tab.title = p.size() > 1 ? p[1] : "";
      tab.where = where;
      out.push_back(tab);
      continue;
    }
    if (out.empty()) throw InputError(where + ": '" + word + "' before the first 'table'");
    ThesisTable& tab = out.back();
    if (word == "base") {
      tab.base = words(rest);
    } else if (word == "vs") {
      tab.vs = rest;
    } else if (word == "note") {
      tab.note += (tab.note.empty() ? "" : " ") + rest;
    } else if (word == "col") {
      const auto p = splitBar(rest);
      tab.cols.push_back({p.at(0), p.size() > 1 ? words(p[1]) : std::vector<std::string>{}});
    } else if (word == "row") {
      const auto p = splitBar(rest);
      if (p.size() != 3) throw InputError(where + ": expected 'row NAME | settings | figures'");
      ThesisTable::Row r{p[0], words(p[1]), {}, where};
      for (const std::string& f : words(p[2])) {
        char* end = nullptr;
        const double v = std::strtod(f.c_str(), &end);
        if (*end != '\0') throw InputError(where + ": not a number: '" + f + "'");
        r.published.push_back(v);
      }
      if (r.published.size() != tab.cols.size())
        throw InputError(where + ": " + std::to_string(r.published.size()) + " figures for " +
                         std::to_string(tab.cols.size()) + " columns");
      tab.rows.push_back(r);
    } else {
      throw InputError(where + ": unknown line kind '" + word +
                       "' (table, base, col, row, vs, note)");
    }
  }
  return out;
}

std::vector<ThesisTable> loadThesisTables(const std::string& path) {
  const auto text = util::readText(path);
  if (!text) throw InputError(path + ": cannot read the thesis tables");
  return parseThesisTables(*text, path);
}

namespace {

struct CellTimes {
  std::string missing;  // why it could not run
  std::vector<double> ms;
  RenderStats stats;
  Image image;
};

// What one cell resolves to: scene file, light count and a config.
struct Resolved {
  std::string scenePath;
  int lights = -1;  // -1: all
  Config config;
  std::string missing;
  std::string key;
};

}  // namespace

void runThesisTables(const std::vector<ThesisTable>& tables, const std::vector<Preset>& presets,
                     const ThesisOptions& opt, std::FILE* out, const util::Progress* progress) {
  std::map<std::string, std::unique_ptr<Scene>> scenes;        // path#lights
  std::map<std::string, std::pair<std::string, Config>> jobs;  // path -> (scene file, its config)

  auto resolve = [&](const std::vector<std::vector<std::string>>& layers,
                     const std::string& backend) {
    Resolved r;
    std::vector<std::string> sets;
    for (const auto& layer : layers)
      for (const std::string& s : layer) {
        if (s.rfind("scene=", 0) == 0)
          r.scenePath = s.substr(6);
        else if (s.rfind("lights=", 0) == 0)
          r.lights = std::atoi(s.c_str() + 7);
        else
          sets.push_back(s);
      }
    try {
      if (r.scenePath.empty()) throw InputError("no scene= for this cell");
      const std::string path = util::findDataFile(r.scenePath);
      if (!jobs.count(path)) {
        SceneInput input = loadSceneOrConfig(path);
        jobs[path] = {input.scene.path, input.config};
        scenes[path + "#-1"] = std::make_unique<Scene>(std::move(input.scene));
      }
      r.scenePath = path;
      r.config = jobs[path].second;
      for (const std::string& s : sets) {
        const auto kv = util::splitKeyValue(s);
        if (!kv) throw InputError("bad setting '" + s + "'");
        if (kv->key == "preset") {
          const Preset* p = findPreset(presets, kv->value);
          if (!p) throw InputError("unknown preset '" + kv->value + "'");
          applyPreset(r.config, *p);
        } else {
          r.config.set(kv->key, kv->value, "thesis table");
        }
      }
      for (const std::string& s : opt.commonSets) {
        const auto kv = util::splitKeyValue(s);
        if (!kv) throw InputError("--set needs key=value, got '" + s + "'");
        r.config.set(kv->key, kv->value, "--set");
      }
      r.config.setBackend(backend, "--backends");
    } catch (const InputError& e) {
      r.missing = e.what();
    }
    std::ostringstream k;
    k << r.scenePath << "#" << r.lights;
    for (const auto& [key, v] : r.config.values()) k << ' ' << key << '=' << v;
    r.key = k.str();
    return r;
  };

  for (const ThesisTable& tab : tables) {
    if (!opt.tables.empty() &&
        std::find(opt.tables.begin(), opt.tables.end(), tab.id) == opt.tables.end())
      continue;
    const ThesisTable* vsTab = nullptr;
    for (const ThesisTable& t : tables)
      if (t.id == tab.vs) vsTab = &t;
    for (const std::string& backend : opt.backends) {
      // Resolve every cell of the table and of its baseline (the first row, or the same cells of
      // the `vs` table), and measure them all in one interleaved run, so that each row's speed-up
      // pairs its runs with its baseline's runs of the same rounds. Nothing is reused from
      // another table's run; equal cells within this run are measured once.
      std::vector<Cell> cells;
      std::vector<std::string> cellKeys;
      auto plan = [&](const std::vector<std::vector<std::string>>& layers,
                      const std::string& label) {
        Resolved r = resolve(layers, backend);
        if (r.missing.empty() &&
            std::find(cellKeys.begin(), cellKeys.end(), r.key) == cellKeys.end()) {
          const std::string sk = r.scenePath + "#" + std::to_string(r.lights);
          if (!scenes.count(sk)) {
            auto s = std::make_unique<Scene>(*scenes[r.scenePath + "#-1"]);
            if (r.lights >= 0 && size_t(r.lights) < s->lights.size())
              s->lights.resize(size_t(r.lights));
            scenes[sk] = std::move(s);
          }
          Cell c;
          c.label = label;
          c.scene = scenes[sk].get();
          c.config = r.config;
          cells.push_back(std::move(c));
          cellKeys.push_back(r.key);
        }
        return r;
      };
      std::vector<std::vector<Resolved>> grid(tab.rows.size()), vsCells(tab.rows.size());
      for (size_t ri = 0; ri < tab.rows.size(); ++ri)
        for (size_t ci = 0; ci < tab.cols.size(); ++ci) {
          const ThesisTable::Col& col = tab.cols[ci];
          grid[ri].push_back(plan({tab.base, col.sets, tab.rows[ri].sets},
                                  "Tab " + tab.id + " " + tab.rows[ri].name + "/" + col.name));
          if (vsTab && ri < vsTab->rows.size() && ci < vsTab->cols.size())
            vsCells[ri].push_back(
                plan({vsTab->base, vsTab->cols[ci].sets, vsTab->rows[ri].sets},
                     "Tab " + tab.id + " base " + vsTab->rows[ri].name + "/" + col.name));
        }
      // The same rows on top of preset fast (issue 20): what each switch is worth on the fast
      // path, against the first row on fast, in the same interleaved run. Not for `vs` tables.
      std::vector<std::vector<Resolved>> onFast(tab.rows.size());
      if (!vsTab)
        for (size_t ri = 0; ri < tab.rows.size(); ++ri)
          for (const ThesisTable::Col& col : tab.cols)
            onFast[ri].push_back(
                plan({tab.base, {"preset=fast"}, col.sets, tab.rows[ri].sets},
                     "Tab " + tab.id + " " + tab.rows[ri].name + "/" + col.name + " on fast"));
      runInterleaved(cells, opt.runs, opt.warmup, progress);
      std::map<std::string, CellTimes> measured;
      for (size_t i = 0; i < cells.size(); ++i) {
        CellTimes m;
        if (!cells[i].setupError.empty()) m.missing = cells[i].setupError;
        m.ms = cells[i].ms;
        m.stats = cells[i].stats;
        m.image = std::move(cells[i].image);
        measured[cellKeys[i]] = std::move(m);
      }
      auto lookup = [&](const Resolved& r) -> const CellTimes* {
        return r.missing.empty() ? &measured[r.key] : nullptr;
      };
      std::vector<std::vector<const CellTimes*>> got(tab.rows.size());
      std::vector<std::vector<CellTimes>> missingCells(tab.rows.size());
      for (size_t ri = 0; ri < tab.rows.size(); ++ri) {
        missingCells[ri].resize(tab.cols.size());
        for (size_t ci = 0; ci < tab.cols.size(); ++ci) {
          got[ri].push_back(lookup(grid[ri][ci]));
          missingCells[ri][ci].missing = grid[ri][ci].missing;
        }
      }
      // Print: per column the thesis's seconds, ours in ms, and both speed-ups.
      std::fprintf(out, "\nTable %s  %s  [backend %s]%s\n", tab.id.c_str(), tab.title.c_str(),
                   backend.c_str(),
                   tab.vs.empty() ? "  (% = 1 - row/first row)"
                                  : ("  (% = 1 - row/same row of Tab " + tab.vs + ")").c_str());
      std::fprintf(out, "%-24s", "");
      for (const auto& c : tab.cols) std::fprintf(out, " | %-41.41s", c.name.c_str());
      std::fprintf(out, "\n%-24s", "");
      for (size_t c = 0; c < tab.cols.size(); ++c)
        std::fprintf(out, " | %6s %9s %7s %7s %7s ", "2004 s", "ours ms", "2004 %", "ours %",
                     "fast %");
      std::fprintf(out, "\n");
      std::vector<std::string> reasons;
      for (size_t ri = 0; ri < tab.rows.size(); ++ri) {
        std::fprintf(out, "%-24.24s", tab.rows[ri].name.c_str());
        for (size_t ci = 0; ci < tab.cols.size(); ++ci) {
          const CellTimes* m = got[ri][ci];
          const double pub = tab.rows[ri].published[ci];
          // The baseline of this cell: first row of this table, or the same cell of `vs`.
          double pubBase = kNaN;
          const CellTimes* base = nullptr;
          if (vsTab) {
            if (ri < vsTab->rows.size() && ci < vsTab->rows[ri].published.size())
              pubBase = vsTab->rows[ri].published[ci];
            if (ci < vsCells[ri].size()) base = lookup(vsCells[ri][ci]);
          } else if (ri > 0) {
            pubBase = tab.rows[0].published[ci];
            base = got[0][ci];
          }
          const double pubPct = std::isfinite(pubBase) ? 1.0 - pub / pubBase : kNaN;
          char ours[16] = "", ourPct[16] = "", thPct[16] = "";
          if (std::isfinite(pubPct)) std::snprintf(thPct, sizeof thPct, "%.1f%%", 100 * pubPct);
          if (!m || !m->missing.empty()) {
            const std::string why = m ? m->missing : missingCells[ri][ci].missing;
            if (std::find(reasons.begin(), reasons.end(), why) == reasons.end())
              reasons.push_back(why);
            std::fprintf(out, " | %6.2f %-33s", pub, "n/a (switch missing)");
            continue;
          }
          std::snprintf(ours, sizeof ours, "%.2f", median(m->ms));
          if (base && base->missing.empty() && !base->ms.empty()) {
            const double s = pairedSpeedup(m->ms, base->ms);  // same run: paired round by round
            const bool same = base != m && base->stats.objectTests == m->stats.objectTests &&
                              base->stats.shadowRays == m->stats.shadowRays &&
                              base->stats.primaryRays == m->stats.primaryRays &&
                              base->stats.boundTests == m->stats.boundTests &&
                              base->image.pixels() == m->image.pixels();
            std::snprintf(ourPct, sizeof ourPct, "%.1f%%%s", 100 * s, same ? "=" : "");
          }
          char fastPct[16] = "-";
          const CellTimes* mf = ri > 0 && !onFast[ri].empty() ? lookup(onFast[ri][ci]) : nullptr;
          const CellTimes* bf = mf ? lookup(onFast[0][ci]) : nullptr;
          if (mf && bf && mf->missing.empty() && bf->missing.empty() && !mf->ms.empty() &&
              !bf->ms.empty())
            std::snprintf(fastPct, sizeof fastPct, "%.1f%%", 100 * pairedSpeedup(mf->ms, bf->ms));
          std::fprintf(out, " | %6.2f %9s %7s %7s %7s ", pub, ours, thPct, ourPct, fastPct);
        }
        std::fprintf(out, "\n");
      }
      for (const std::string& r : reasons) std::fprintf(out, "  n/a: %s\n", r.c_str());
      if (!tab.note.empty()) std::fprintf(out, "  note: %s\n", tab.note.c_str());
    }
  }
  std::fprintf(out,
               "\n  '=' after a percentage: same ray/test counts and image as its baseline, so the "
               "switch may not be wired yet (or, for §3.1/§3.2, changes only arithmetic).\n"
               "  fast %%: the row's switches on top of preset fast against the first row on fast, "
               "in the same run (what the switch is worth on the fast path).\n");
}

}  // namespace tt::bench
