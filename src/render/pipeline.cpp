#include "render/pipeline.h"

#include <chrono>

namespace tt {

dvec3 Pipeline::originFor(const Scene& scene, const Config& config) {
  if (!config.options().render.eyeRelative) return dvec3(0.0);
  return exactPosition(scene.camera.eye, scene.camera.eyeExact);
}

Pipeline::Pipeline(const Scene& scene, Config config)
    : Pipeline(scene, config, originFor(scene, config)) {}

Pipeline::Pipeline(const Scene& scene, Config config, const dvec3& origin)
    : origin_(origin),
      scene_(relativeTo(scene, origin_)),
      config_(std::move(config)),
      settings_(config_.options().render),
      entry_(&findBackend(config_.options().backend)) {
  analysis_ = analyseScene(scene_, *entry_, config_, settings_);
  integrator_ = makeIntegrator(settings_.integrator, *entry_);
  build();
}

void Pipeline::build() {
  const auto t0 = std::chrono::steady_clock::now();
  backend_ = buildBackend(*entry_, scene_, config_.options());
  buildMs_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // The scene is static: which lights reach which object (§3.3) once, not every frame (on 1e5
  // spheres it was 8 ms of a 19 ms frame).
  reach_ = settings_.lightRangeChecking ? std::make_unique<LightReach>(scene_) : nullptr;
}

void Pipeline::rebase(const dvec3& origin) {
  scene_ = relativeTo(scene_, origin - origin_);
  origin_ = origin;
  build();
}

bool Pipeline::farFromOrigin(const Camera& camera) const {
  if (!settings_.eyeRelative) return false;
  const dvec3 eye = exactPosition(camera.eye, camera.eyeExact);
  const double view = glm::length(exactPosition(camera.target, camera.targetExact) - eye);
  return glm::length(eye - origin_) > kRebaseFactor * view;
}

Image Pipeline::render(RenderStats* stats) const {
  return renderLocal(scene_.camera, stats, nullptr);
}

Image Pipeline::render(RenderStats* stats, const FrameControl& control) const {
  return renderLocal(scene_.camera, stats, &control);
}

Image Pipeline::render(const Camera& camera, RenderStats* stats) const {
  return renderLocal(relativeTo(camera, origin_), stats, nullptr);
}

Image Pipeline::render(const Camera& camera, RenderStats* stats,
                       const FrameControl& control) const {
  return renderLocal(relativeTo(camera, origin_), stats, &control);
}

// `camera` is eye-centred like scene_.
Image Pipeline::renderLocal(const Camera& camera, RenderStats* stats,
                            const FrameControl* control) const {
  FrameControl c = control ? *control : FrameControl{};
  c.reach = reach_.get();
  return integrator_->render(scene_, camera, *backend_, settings_, stats, &c);
}

}  // namespace tt
