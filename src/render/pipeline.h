// One frame pipeline: scene + config -> render settings, the scene analysis (lossless skips),
// the backend built once -> frames. Every verb (render, bench, regress, the auto preset) and the
// tests render through it, so what bench times and regress checks is what render ships.
#pragma once

#include <memory>

#include "backends/table.h"
#include "core/image.h"
#include "render/analysis.h"
#include "render/integrator.h"
#include "render/lighting.h"
#include "render/renderer.h"
#include "scene/config.h"
#include "scene/scene.h"

namespace tt {

class Pipeline {
 public:
  // Reads the settings, runs the analysis (config analysis.use=0 turns its skips off) and builds
  // the backend on the eye-centred scene (relativeTo the camera's eye, in double: issue 12), or
  // on the file's coordinates with coordinates.eyerelative=0 (the thesis's numerics).
  // Throws InputError on a bad setting.
  Pipeline(const Scene& scene, Config config);
  // The same centred on `origin` (in the scene file's coordinates), whatever the switch says.
  Pipeline(const Scene& scene, Config config, const dvec3& origin);
  // Where the first constructor centres `scene`: its camera's eye, or 0 when
  // coordinates.eyerelative is off.
  static dvec3 originFor(const Scene& scene, const Config& config);

  // One frame from the scene's camera, or from another (the viewer's, in the scene file's
  // coordinates: moved by the same origin in double); the backend prepares the per-frame work
  // (§3.1, §5.3, §6.1) for each.
  Image render(RenderStats* stats = nullptr) const;
  Image render(const Camera& camera, RenderStats* stats = nullptr) const;
  // The viewer's frame: cancellable, tile by tile (see tt::FrameControl).
  Image render(const Camera& camera, RenderStats* stats, const FrameControl& control) const;
  // The scene's camera, cancellable (a signal: util/interrupt.h), the same image as render().
  Image render(RenderStats* stats, const FrameControl& control) const;

  // Re-centres the scene on `origin` (a camera that moved far from the one the pipeline was
  // built for) and rebuilds the backend.
  void rebase(const dvec3& origin);
  // render --profile: time the rays traced one at a time too (RenderOptions::profile).
  void setProfiling(bool on) { settings_.profile = on; }
  // The viewer's time split: time the tiles and batched calls (RenderOptions::timeSplit).
  void setTimeSplit(bool on) { settings_.timeSplit = on; }
  // Tests only: the tile lanes' oracle (RenderOptions::shadeTilesPerPixel).
  void setShadeTilesPerPixel(bool on) { settings_.shadeTilesPerPixel = on; }
  const dvec3& origin() const { return origin_; }
  // True when `camera` (file coordinates) has moved so far from origin() that float positions
  // near it lose more than 2^-14 of its view distance |target - eye|: farther than
  // kRebaseFactor x that distance (a point of the eye-centred scene at distance D from the
  // origin carries D 2^-24 of rounding; 2^-14 of the view distance is 1/27 of a pixel at 640
  // wide and 60 degrees). Never with coordinates.eyerelative off. The viewer then centres a new
  // pipeline on the camera's eye (view/frame_loop.cpp).
  static constexpr double kRebaseFactor = 1024.0;
  bool farFromOrigin(const Camera& camera) const;

  // The eye-centred scene the backend was built on (what its hits refer to).
  const Scene& scene() const { return scene_; }
  const Config& config() const { return config_; }  // with the analysis's changes
  const RenderOptions& settings() const { return settings_; }
  const BackendEntry& entry() const { return *entry_; }
  const Integrator& integrator() const { return *integrator_; }
  const Analysis& analysis() const { return analysis_; }
  const Backend& backend() const { return *backend_; }
  double buildMs() const { return buildMs_; }  // backend construction

 private:
  void build();
  Image renderLocal(const Camera& camera, RenderStats* stats, const FrameControl* control) const;
  dvec3 origin_;
  Scene scene_;
  Config config_;
  RenderOptions settings_;
  const BackendEntry* entry_ = nullptr;
  Analysis analysis_;
  std::unique_ptr<Integrator> integrator_;
  std::unique_ptr<Backend> backend_;
  std::unique_ptr<const LightReach> reach_;  // with light.rangechecking, built with the backend
  double buildMs_ = 0.0;
};

}  // namespace tt
