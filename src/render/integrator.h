// The integrator seam: what turns a backend's hits into an image. Whitted is the float tracer
// with the shared shading and the thesis's switches (renderer.h); Reference renders in double,
// brute force (reference.h). integrator.type picks one; on auto a backend that declares double
// precision (kCapDouble in its table entry) gets Reference, every other Whitted.
#pragma once

#include <memory>

#include "backends/table.h"
#include "core/image.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace tt {

class Integrator {
 public:
  virtual ~Integrator() = default;
  // One frame of `scene` from `camera`. Reference ignores `control` (it renders whole frames).
  virtual Image render(const Scene& scene, const Camera& camera, const Backend& backend,
                       const RenderOptions& options, RenderStats* stats,
                       const FrameControl* control) const = 0;
};

// The integrator `type` names, or on Auto the one `backend`'s precision calls for.
IntegratorType integratorFor(IntegratorType type, const BackendEntry& backend);
std::unique_ptr<Integrator> makeIntegrator(IntegratorType type, const BackendEntry& backend);

}  // namespace tt
