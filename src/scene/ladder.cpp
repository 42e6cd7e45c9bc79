#include "scene/ladder.h"

#include <algorithm>

#include "scene/settings.h"

namespace tt {

Rung onTop(const Rung& base, const Rung& lossy) {
  Rung r = lossy;
  r.name = base.name + "+" + lossy.name;
  r.sets = base.sets;
  r.sets.insert(r.sets.end(), lossy.sets.begin(), lossy.sets.end());
  return r;
}

void orderLadder(std::vector<Rung>& rungs) {
  std::stable_sort(rungs.begin(), rungs.end(), [](const Rung& a, const Rung& b) {
    if (a.tier != b.tier) return a.tier < b.tier;
    if (a.flip != b.flip) return a.flip < b.flip;
    return a.pixelsOver < b.pixelsOver;
  });
}

static Rung lossyRung(std::string name, std::vector<std::pair<std::string, std::string>> sets,
                      int tier) {
  Rung r;
  r.name = std::move(name);
  r.sets = std::move(sets);
  r.lossy = true;
  r.tier = tier;
  return r;
}

static std::vector<std::pair<std::string, std::string>> sampling(int size, const char* threshold) {
  return {{"sampling.type", "1"},
          {"sampling.size", std::to_string(size)},
          {"sampling.threshold", threshold}};
}

// No shadows, no reflections, one primary ray in 16x16 where colours agree within 0.5.
static Rung cheapestRung() {
  Rung r = lossyRung("noshadow+refl0+sub16-t0.5", sampling(16, "0.5"), 1);
  r.sets.insert(r.sets.begin(), {{"shadow.use", "0"}, {"reflection.depth", "0"}});
  r.probeFirst = true;
  return r;
}

static std::vector<Rung> extraRungs() {
  using Sets = std::vector<std::pair<std::string, std::string>>;
  auto plus = [](Sets a, const Sets& b) { return a.insert(a.end(), b.begin(), b.end()), a; };
  const Sets skip{{"shadow.skipnext", "1"}}, refl0{{"reflection.depth", "0"}},
      noShadow{{"shadow.use", "0"}};
  return {lossyRung("sub8", sampling(8, "0.1"), 0),
          lossyRung("sub8-t0.3", sampling(8, "0.3"), 0),
          lossyRung("sub16-t0.3", sampling(16, "0.3"), 0),
          lossyRung("sub16-t0.5+skip", plus(sampling(16, "0.5"), skip), 0),
          lossyRung("refl0", refl0, 1),
          lossyRung("noshadow", noShadow, 1),
          lossyRung("refl0+sub8-t0.3+skip", plus(plus(refl0, sampling(8, "0.3")), skip), 1),
          cheapestRung()};
}

std::vector<Rung> lossyRungs(const std::vector<Preset>& presets) {
  std::vector<Rung> out;
  for (const Preset& p : presets) {
    if (!p.lossy || !p.error.empty()) continue;
    Rung r = lossyRung(p.name, {}, 0);
    for (const auto& kv : p.sets) {
      const Setting* s = findSetting(kv.first);
      if (s && s->kind == SettingKind::Lossy) r.sets.push_back(kv);
    }
    const bool dup =
        std::any_of(out.begin(), out.end(), [&](const Rung& o) { return o.sets == r.sets; });
    if (!r.sets.empty() && !dup) out.push_back(std::move(r));
  }
  for (Rung& r : extraRungs()) out.push_back(std::move(r));
  return out;
}

std::vector<Rung> losslessRungs(const std::vector<Preset>& presets) {
  std::vector<Rung> out;
  for (const Preset& p : presets) {
    if (p.lossy || !p.error.empty()) continue;
    Rung r;
    r.name = p.name;
    r.sets = p.sets;
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace tt
