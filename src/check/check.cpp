#include "check/check.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include "check/cases.h"
#include "render/camera.h"
#include "scene/config.h"

namespace tt::check {

namespace {

constexpr int kSizes[] = {1, 2, 15, 16, 17, 255, 256};
constexpr float kTolerance = 1e-4f;  // against the double-precision reference: relative |dt|
const Hit kUntouched{-1.0f, 424242u};

struct Answer {
  bool found = false;
  Hit hit = kUntouched;
};

// One kind of ray on one scene, with the reference's and the float brute force's answers.
struct Family {
  std::string name;
  std::vector<Ray> rays;
  std::vector<Answer> ref, brute;
  std::vector<uint8_t> refBlocked, bruteBlocked;
};

struct Fixture {
  std::string name;
  Scene scene;
  std::vector<Family> families;
};

// A backend configuration: the entry under one structure.
struct Target {
  std::string label;
  Sets sets;
};

Answer closest(const Backend& b, const Ray& r) {
  Answer a;
  a.found = b.intersect(r, a.hit);
  return a;
}

Family makeFamily(const Scene& s, const Backend& ref, std::string name, std::vector<Ray> rays) {
  Family f{std::move(name), std::move(rays), {}, {}, {}, {}};
  for (const Ray& r : f.rays) {
    f.ref.push_back(closest(ref, r));
    Answer brute;
    brute.found = bruteIntersect(s, r, brute.hit);
    f.brute.push_back(brute);
    f.refBlocked.push_back(ref.occluded(r));
    f.bruteBlocked.push_back(bruteOccluded(s, r));
  }
  return f;
}

Fixture makeFixture(std::string name, Scene scene) {
  Fixture fx{std::move(name), std::move(scene), {}};
  const Scene& s = fx.scene;
  const auto ref = referenceBackend().make(s, Config().options());
  fx.families.push_back(makeFamily(s, *ref, "random", randomRays(s, 3000, 11)));
  fx.families.push_back(makeFamily(s, *ref, "clustered", clusteredRays(s, 2000, 12)));
  fx.families.push_back(makeFamily(s, *ref, "grazing", edgeRays(s, 2000, 13)));
  fx.families.push_back(makeFamily(s, *ref, "inside", insideRays(s, 1000, 14)));
  fx.families.push_back(makeFamily(s, *ref, "far", farRays(s, 1000, 15)));
  return fx;
}

const std::vector<Fixture>& fixtures() {
  static const std::vector<Fixture> f = [] {
    std::vector<Fixture> out;
    out.push_back(makeFixture("random1000", randomScene(1000, 1007)));
    out.push_back(makeFixture("clusters", clusteredScene(1000, 1008)));
    return out;
  }();
  return f;
}

std::vector<Target> targets(const BackendEntry& e) {
  if (!e.has(kCapStructures) || e.structures.empty()) return {{e.name, {}}};
  std::vector<Target> out;
  for (Structure s : e.structures)
    out.push_back({targetName(e, s), {{"hierarchy.type", structureName(s)}}});
  return out;
}

std::unique_ptr<Backend> build(const BackendEntry& e, const Scene& scene, const Sets& a,
                               const Sets& b = {}) {
  Config c;
  for (const Sets* sets : {&a, &b})
    for (const auto& [key, value] : *sets) c.set(key, value);
  return e.make(scene, c.options());
}

std::string describe(const Ray& r) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "org (%.9g %.9g %.9g) dir (%.9g %.9g %.9g) t (%g, %g)", r.org.x,
                r.org.y, r.org.z, r.dir.x, r.dir.y, r.dir.z, r.tMin, r.tMax);
  return buf;
}

std::string show(const Answer& a) {
  if (!a.found) return "miss";
  char buf[64];
  std::snprintf(buf, sizeof buf, "object %u t %.9g", a.hit.object, a.hit.t);
  return buf;
}

// Counts the answers of one case and keeps the first that differs.
class Tally {
 public:
  Tally(std::string name, std::string where) {
    result_.name = std::move(name), result_.where = std::move(where);
  }
  void add(bool same, const Ray& r, const std::string& got, const std::string& want) {
    ++result_.answers;
    if (!same && result_.differ++ == 0)
      result_.first = describe(r) + ": got " + got + ", expected " + want;
  }
  const CaseResult& result() const { return result_; }

 private:
  CaseResult result_;
};

bool sameBits(const Answer& a, const Answer& b) {
  return a.found == b.found && a.hit.object == b.hit.object &&
         std::bit_cast<uint32_t>(a.hit.t) == std::bit_cast<uint32_t>(b.hit.t);
}

bool close(float a, float b) {
  return std::fabs(a - b) <= kTolerance * std::max(1.0f, std::fabs(b));
}

// The float formula's answer exactly (a tie at the same t may name either object), or the
// reference's within kTolerance. A miss must leave the hit untouched.
bool agrees(const Scene& s, const Ray& r, const Answer& got, const Answer& ref,
            const Answer& brute) {
  if (!got.found) return sameBits(got, Answer{}) && (!ref.found || !brute.found);
  const float tOfGot = bruteHitOf(s, r, got.hit.object);
  if (brute.found && std::bit_cast<uint32_t>(got.hit.t) == std::bit_cast<uint32_t>(brute.hit.t) &&
      (got.hit.object == brute.hit.object || tOfGot == brute.hit.t))
    return true;
  return ref.found && close(got.hit.t, ref.hit.t) &&
         (got.hit.object == ref.hit.object || close(tOfGot, ref.hit.t));
}

// The backend's own single-ray answers, per family.
struct Singles {
  std::vector<Answer> hits;
  std::vector<uint8_t> blocked;
};

Singles singles(const Backend& b, const std::vector<Ray>& rays) {
  Singles out;
  for (const Ray& r : rays) {
    out.hits.push_back(closest(b, r));
    out.blocked.push_back(b.occluded(r));
  }
  return out;
}

CaseResult closestCase(const Fixture& fx, const Family& f, const Singles& got,
                       const std::string& where) {
  Tally tl("closest " + f.name, where);
  for (size_t i = 0; i < f.rays.size(); ++i)
    tl.add(agrees(fx.scene, f.rays[i], got.hits[i], f.ref[i], f.brute[i]), f.rays[i],
           show(got.hits[i]), show(f.ref[i]) + " (reference)");
  return tl.result();
}

CaseResult anyCase(const Family& f, const Singles& got, const std::string& where) {
  Tally tl("any " + f.name, where);
  auto word = [](bool b) { return std::string(b ? "blocked" : "clear"); };
  for (size_t i = 0; i < f.rays.size(); ++i)
    tl.add(got.blocked[i] == f.refBlocked[i] || got.blocked[i] == f.bruteBlocked[i], f.rays[i],
           word(got.blocked[i]), word(f.refBlocked[i]) + " (reference)");
  return tl.result();
}

// intersectMany and occludedMany over consecutive batches of every size, against single rays.
CaseResult batchCase(const Backend& b, const Scene& s, const std::vector<Ray>& rays,
                     const Singles& one, const std::string& where) {
  Tally tl("batches", where);
  const std::unique_ptr<FrameData> frame = b.beginFrame(CameraFrame(s.camera, 64, 48).view());
  const RayBatch kind{RayBatch::Kind::Incoherent, frame.get()};
  size_t next = 0;
  for (int round = 0; round < 3; ++round)
    for (int n : kSizes) {
      if (next + size_t(n) > rays.size()) next = 0;
      std::vector<Hit> hits(size_t(n), kUntouched);
      bool found[256], blocked[256];
      b.intersectMany(rays.data() + next, hits.data(), found, n, kind);
      b.occludedMany(rays.data() + next, blocked, n);
      for (size_t i = 0; i < size_t(n); ++i) {
        const Answer a{found[i], hits[i]};
        const size_t k = next + i;
        tl.add(sameBits(a, one.hits[k]), rays[k], show(a) + " (intersectMany)",
               show(one.hits[k]) + " (intersect)");
        tl.add(blocked[i] == bool(one.blocked[k]), rays[k],
               blocked[i] ? "blocked (occludedMany)" : "clear (occludedMany)",
               one.blocked[k] ? "blocked (occluded)" : "clear (occluded)");
      }
      next += size_t(n);
    }
  return tl.result();
}

// Primary tiles of a 64x48 frame through beginFrame, against the single rays of `plain`.
CaseResult frameCase(const Backend& b, const Backend& plain, const Scene& s,
                     const std::string& name, const std::string& where) {
  Tally tl(name, where);
  const CameraFrame cam(s.camera, 64, 48);
  const std::unique_ptr<FrameData> frame = b.beginFrame(cam.view());
  const RayBatch kind{RayBatch::Kind::PrimaryTile, frame.get()};
  for (int y0 = 0; y0 < 48; y0 += 16)
    for (int x0 = 0; x0 < 64; x0 += 16)
      for (int n : kSizes) {
        std::vector<Ray> rays;
        for (int i = 0; i < n; ++i) rays.push_back(cam.primary(x0 + i % 16, y0 + i / 16));
        std::vector<Hit> hits(size_t(n), kUntouched);
        bool found[256];
        b.intersectMany(rays.data(), hits.data(), found, n, kind);
        for (size_t i = 0; i < size_t(n); ++i) {
          const Answer want = closest(plain, rays[i]);
          tl.add(sameBits({found[i], hits[i]}, want), rays[i],
                 show({found[i], hits[i]}) + " (tile)", show(want) + " (intersect)");
        }
      }
  return tl.result();
}

// `threads` threads answer every ray at once; each must give the one-thread answers.
CaseResult threadCase(const Backend& b, const std::vector<Ray>& rays, const Singles& one,
                      int threads, const std::string& where) {
  std::vector<Singles> got(size_t(std::max(threads, 1)));
  std::vector<std::thread> pool;
  for (Singles& g : got) pool.emplace_back([&b, &rays, &g] { g = singles(b, rays); });
  for (std::thread& t : pool) t.join();
  Tally tl(std::to_string(got.size()) + " threads", where);
  for (const Singles& g : got)
    for (size_t i = 0; i < rays.size(); ++i) {
      tl.add(sameBits(g.hits[i], one.hits[i]), rays[i], show(g.hits[i]) + " (a thread)",
             show(one.hits[i]));
      tl.add(g.blocked[i] == one.blocked[i], rays[i],
             g.blocked[i] ? "blocked (a thread)" : "clear (a thread)",
             one.blocked[i] ? "blocked" : "clear");
    }
  return tl.result();
}

// Rays at the float test's edges are decided by the formula: held exactly to the float formula
// (or the reference) where the backend uses the shared one (a built-in with kCapSphereFormula, the
// double reference, and any plugin: the host's hit_sphere is that formula), as tests/ do.
bool skipEdges(const BackendEntry& e, const Family& f) {
  return f.name == "grazing" && e.file.empty() && !e.has(kCapSphereFormula) && !e.has(kCapDouble);
}

CaseResult skipped(const std::string& kind, const Family& f, const std::string& where) {
  CaseResult r;
  r.name = kind + " " + f.name;
  r.where = where;
  r.skipped = "its own sphere formula decides rays at the edges";
  return r;
}

void checkTarget(const BackendEntry& e, const Fixture& fx, const Target& t, const CheckOptions& o,
                 std::vector<CaseResult>& out) {
  auto report = [&](CaseResult r) {
    if (o.onCase) o.onCase(r);
    out.push_back(std::move(r));
  };
  const std::string where = fx.name + ", " + t.label;
  const auto b = build(e, fx.scene, t.sets);
  std::vector<Singles> got;
  for (const Family& f : fx.families) got.push_back(singles(*b, f.rays));
  for (size_t i = 0; i < got.size(); ++i)
    report(skipEdges(e, fx.families[i]) ? skipped("closest", fx.families[i], where)
                                        : closestCase(fx, fx.families[i], got[i], where));
  for (size_t i = 0; i < got.size(); ++i)
    report(skipEdges(e, fx.families[i]) ? skipped("any", fx.families[i], where)
                                        : anyCase(fx.families[i], got[i], where));
  std::vector<Ray> mixed = fx.families[0].rays;
  mixed.insert(mixed.end(), fx.families[1].rays.begin(), fx.families[1].rays.end());
  const Singles one = singles(*b, mixed);
  report(batchCase(*b, fx.scene, mixed, one, where));
  if (e.has(kCapFrameData)) {
    report(frameCase(*b, *b, fx.scene, "frame data", where));
    for (const auto& [option, sets] : perFrameOptions())
      report(frameCase(*build(e, fx.scene, t.sets, sets), *b, fx.scene, "frame data " + option,
                       where));
  }
  report(threadCase(*b, mixed, one, o.threads, where));
}

}  // namespace

const std::vector<std::pair<std::string, Sets>>& perFrameOptions() {
  static const std::vector<std::pair<std::string, Sets>> o = {
      {"precompute", {{"primary.precompute", "1"}}},
      {"frustum", {{"viewfrustumculling.use", "1"}}},
      {"extents_sorted", {{"projectionextents.value", "1"}, {"projectionextents.sorted", "1"}}},
      {"extents_binned", {{"projectionextents.value", "1"}, {"projectionextents.binned", "1"}}},
      {"extents_binned_sorted",
       {{"projectionextents.value", "1"},
        {"projectionextents.binned", "1"},
        {"projectionextents.sorted", "1"}}},
  };
  return o;
}

std::vector<CaseResult> checkBackend(const BackendEntry& entry, const CheckOptions& options) {
  std::vector<CaseResult> out;
  for (const Fixture& fx : fixtures())
    for (const Target& t : targets(entry)) checkTarget(entry, fx, t, options, out);
  return out;
}

std::string formatCase(const CaseResult& c) {
  char buf[256];
  if (!c.skipped.empty()) {
    std::snprintf(buf, sizeof buf, "SKIP %-28s [%s] (%s)\n", c.name.c_str(), c.where.c_str(),
                  c.skipped.c_str());
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%s %-28s [%s] %d answers", c.pass() ? "PASS" : "FAIL",
                c.name.c_str(), c.where.c_str(), c.answers);
  std::string s = buf;
  if (!c.pass()) s += ", " + std::to_string(c.differ) + " differ\n     first: " + c.first;
  return s + "\n";
}

}  // namespace tt::check
