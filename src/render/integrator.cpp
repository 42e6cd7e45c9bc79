#include "render/integrator.h"

#include "render/reference.h"

namespace tt {

namespace {

class WhittedIntegrator final : public Integrator {
 public:
  Image render(const Scene& scene, const Camera& camera, const Backend& backend,
               const RenderOptions& options, RenderStats* stats,
               const FrameControl* control) const override {
    return tt::render(scene, camera, backend, options, stats, control);
  }
};

class ReferenceIntegrator final : public Integrator {
 public:
  Image render(const Scene& scene, const Camera& camera, const Backend&,
               const RenderOptions& options, RenderStats* stats,
               const FrameControl*) const override {
    return renderReference(scene, camera, options, stats);
  }
};

}  // namespace

IntegratorType integratorFor(IntegratorType type, const BackendEntry& backend) {
  if (type != IntegratorType::Auto) return type;
  return backend.has(kCapDouble) ? IntegratorType::Reference : IntegratorType::Whitted;
}

std::unique_ptr<Integrator> makeIntegrator(IntegratorType type, const BackendEntry& backend) {
  if (integratorFor(type, backend) == IntegratorType::Reference)
    return std::make_unique<ReferenceIntegrator>();
  return std::make_unique<WhittedIntegrator>();
}

}  // namespace tt
