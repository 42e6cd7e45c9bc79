// The numerical stress study (issue 5): generated rays against spheres across scales, each
// float ray/sphere formula checked against a long-double reference, and the shadow-acne rate of
// every secondary-ray origin offset. `twintrace stress` prints the tables; tests run it small.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "backends/table.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace tt {

struct StressOptions {
  uint64_t raysPerRegime = 200000;  // primary rays per regime
  uint64_t seed = 1;
  bool embree = true;  // include Embree's own sphere (RTC_GEOMETRY_TYPE_SPHERE_POINT)
  int threads = 0;     // 0: all cores
  std::vector<std::string> regimes;  // empty: all
  // Called after every regime: its name, regimes done, regimes total, seconds elapsed.
  std::function<void(const std::string& regime, int done, int total, double elapsed)> progress;
};

// One float ray/sphere formula in one regime, against the reference.
struct FormulaResult {
  std::string formula;       // naive | robust | embree
  uint64_t rays = 0;
  uint64_t falseHits = 0;    // float hits, reference misses
  uint64_t falseMisses = 0;  // float misses, reference hits
  uint64_t wrongObject = 0;  // two-sphere regimes: a different sphere is nearest
  uint64_t ambiguous = 0;    // the reference is within the inputs' rounding: not scored
  uint64_t hits = 0;         // rays both call a hit: the t error sample
  double tErrMedian = 0.0, tErrP99 = 0.0, tErrMax = 0.0;  // |t - tRef| / tRef
  double logP99 = 0.0;       // totals: sum of log p99 over regimes (the tie-break)
  int regimes = 0;
  uint64_t misclassified() const { return falseHits + falseMisses + wrongObject; }
};

// One origin-offset method in one regime: shadow and reflection rays from robust float hits.
struct OffsetResult {
  std::string method;     // none | epsilon | ulp | pbrt
  uint64_t rays = 0;      // secondary rays (one shadow + one reflection per hit)
  uint64_t selfHits = 0;  // the ray hit its own surface again (acne)
  uint64_t lost = 0;      // from inside: the ray missed its own sphere's far wall (pushed out)
  double medianOffset = 0.0;  // |origin - p| / max(|p|_inf, 1e-30): how far the origin moved
};

struct RegimeResult {
  std::string name;
  std::string description;
  std::vector<FormulaResult> formulas;
  std::vector<OffsetResult> offsets;
};

struct StressReport {
  std::vector<RegimeResult> regimes;
  uint64_t primaryRays = 0, secondaryRays = 0;
  double seconds = 0.0;
  std::string embreeNote;  // why Embree's formula is missing, if it is
  std::string stoppedBy;   // the signal that stopped the study (its regimes are those finished)
};

// The regimes, in table order: name and one-line description.
std::vector<std::pair<std::string, std::string>> stressRegimes();
// The ray/sphere formulas (not backend names) and the origin-offset methods, in table order.
inline constexpr const char* kStressFormulas[] = {"naive", "robust", "embree"};  // not a backend name: formulas
inline constexpr const char* kStressOffsets[] = {"none", "epsilon", "ulp", "pbrt"};

StressReport runStressStudy(const StressOptions& options);

// Totals over every regime.
FormulaResult formulaTotal(const StressReport& report, const std::string& formula);
OffsetResult offsetTotal(const StressReport& report, const std::string& method);
// The winners by the totals: of the selectable formulas (naive, robust), fewest misclassified// (ties: the smaller p99 t error in the worst regime); fewest self-hits + lost rays (ties: the smaller median offset).
std::string winningFormula(const StressReport& report);
std::string winningOffset(const StressReport& report);

// The two tables (formulas, offsets) and the verdict, as printed by `twintrace stress`.
std::string formatStressReport(const StressReport& report);

// Acne in a rendered scene: from every primary hit, one shadow ray per light the surface faces
// and one reflection ray, offset with `settings.offset` and traced with the backend. A self-hit
// is a hit on the ray's own object closer than it can legitimately be (planes and spheres seen
// from outside: any hit; from inside a sphere: closer than half the chord to the far wall).
struct SelfHitStats {
  uint64_t primaryHits = 0;
  uint64_t shadowRays = 0;
  uint64_t reflectionRays = 0;
  uint64_t selfHits = 0;
};
SelfHitStats countSelfHits(const Scene& scene, const Backend& backend,
                           const RenderOptions& settings);

// Pixels wrong in the stress scenes (issue 12): each scene rendered with the defaults by every
// float backend, counted against the reference backend's image (the truth) and against the
// thesis backend's (the weaker baseline): pixels with a channel over 2/255.
struct SceneError {
  std::string scene, backend;
  uint64_t pixels = 0, vsReference = 0, vsThesis = 0;
};
// What `backend` renders of the scene at width x height with the default config, in 8 bits.
Image renderDefault8(const Scene& scene, const std::string& backend, int width, int height);
// Pixels with a channel more than two 8-bit steps apart (> 2.5/255): issue 12's error count.
uint64_t pixelsOverTwoSteps(const Image& a, const Image& b);

std::vector<SceneError> stressSceneErrors(const std::vector<std::string>& scenePaths, int width, int height);
std::string formatSceneErrors(const std::vector<SceneError>& rows);

// `twintrace stress` once its arguments are parsed: the study, its tables on `out`, the stress
// scenes' errors when `scenes`, and the JSON to `json` unless "". True when the config's
// defaults (intersect.method, offset.method) are the winners.
bool runStressCommand(const StressOptions& options, bool scenes, const std::string& json,
                      std::FILE* out);

}  // namespace tt
