#include "render/analysis.h"

#include <algorithm>

#include "core/frustum.h"
#include "render/camera.h"
#include "render/lighting.h"

namespace tt {

namespace {

bool anyReflective(const Scene& s) {
  for (uint32_t o = 0; o < s.objectCount(); ++o)
    if (s.materials[s.materialOf(o)].reflection > 0.0f) return true;
  return false;
}

void skipReflections(const Scene& s, RenderOptions& st, Analysis& a) {
  if (st.reflectionDepth == 0 || anyReflective(s)) return;
  st.reflectionDepth = 0;
  a.skipped.push_back("reflection rays: no object has a reflective material");
}

void skipShadows(const Scene& s, RenderOptions& st, Analysis& a) {
  if (!st.shadows) return;
  bool casts = false, receives = false;
  for (const Sphere& sp : s.spheres) casts |= sp.castShadow, receives |= sp.receiveShadow;
  for (const Plane& p : s.planes) casts |= p.castShadow, receives |= p.receiveShadow;
  if (casts && receives) return;
  st.shadows = false;
  a.skipped.push_back(std::string("shadow rays: no object ") + (casts ? "receives" : "casts") + " shadows");
}

void noteDarkLights(const Scene& s, RenderOptions& st, Analysis& a) {
  // Skip pixels (§4.1.3) keys on "this pixel was shadowed", which a dark light's shadow ray
  // decides too: with it on, skipping that ray would change which pixels are reused.
  if (st.shadows && st.skipPixels) return;
  for (size_t i = 0; i < s.lights.size(); ++i) {
    const Light& l = s.lights[i];
    if (l.diffuse != Color(0.0f) || l.specular != Color(0.0f)) continue;
    st.skipDarkLights = true;
    a.skipped.push_back("shadow rays for light " + std::to_string(i + 1) +
                        ": zero diffuse and specular, it adds only ambient");
  }
}

void rangeCheckUnlit(const Scene& s, RenderOptions& st, Analysis& a) {
  if (st.lightRangeChecking) return;
  const uint64_t unlit = LightReach(s).unlitCount();
  if (unlit == 0) return;
  st.lightRangeChecking = true;
  a.skipped.push_back("light loops for " + std::to_string(unlit) + " of " +
                      std::to_string(s.objectCount()) + " objects: beyond every light's range");
}

// Only under the flat structure: a hierarchy answers primary rays faster than the visible set.
void cullInvisible(const Scene& s, const BackendEntry& b, Config& c, const RenderOptions& st, Analysis& a) {
  const Options& o = c.options();
  if (o.frame.cull || !b.has(kCapFrameData) || o.structure.type != Structure::None) return;
  const CameraFrame cam(s.camera, st.width, st.height);
  const Frustum f(cam.view());
  size_t culled = 0;
  for (const Sphere& sp : s.spheres) culled += f.planesCull(sp.center, sp.radius);
  if (culled == 0) return;
  c.setFrustumCulling(true, "analysis");
  a.skipped.push_back("primary-ray tests of " + std::to_string(culled) +
                      " spheres outside the view frustum (kept for secondary rays)");
}

// From the registry: a switch set away from its default that means nothing for this backend
// and structure, or that only the thesis's display loop used.
void notApplicable(const BackendEntry& b, const Config& c, Analysis& a) {
  const Structure structure = c.options().structure.type;
  for (const Setting& s : settingsRegistry()) {
    if (c.isDefault(s.key)) continue;
    const std::string set = s.key + "=" + c.str(s.key);
    if (s.kind == SettingKind::Thesis)
      a.notApplicable.push_back(set + ": accepted for the thesis's config files, no effect here");
    else if (!settingApplies(s, b, structure))
      a.notApplicable.push_back(set + ": applies to " + describeAppliesTo(s) + ", not to " +
                                targetName(b, structure));
  }
}

}  // namespace

Analysis analyseScene(const Scene& scene, const BackendEntry& backend, Config& config, RenderOptions& settings) {
  Analysis a;
  notApplicable(backend, config, a);
  if (!config.options().render.analysis) return a;
  skipReflections(scene, settings, a);
  skipShadows(scene, settings, a);
  noteDarkLights(scene, settings, a);
  rangeCheckUnlit(scene, settings, a);
  cullInvisible(scene, backend, config, settings, a);
  return a;
}

}  // namespace tt
