// The viewer's frame loop, shared by the window and --headless: a render thread that renders the
// latest requested camera through the model's pipelines (a new request cancels the frame in
// flight), the camera, the file watch with reload, and the switches changed live.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "core/image.h"
#include "render/renderer.h"
#include "view/camera_control.h"
#include "view/model.h"

namespace tt::view {

struct Frame {
  std::shared_ptr<const Model> model;  // what it was rendered from
  Camera camera;
  Image a, b;  // b empty unless comparing
  RenderStats statsA, statsB;
  uint64_t id = 0;
  double msA() const { return statsA.seconds * 1e3; }
  double msB() const { return statsB.seconds * 1e3; }
};

// One thread rendering one request at a time; submit() replaces the pending request and cancels
// the one in flight, whose partial frame is dropped.
class RenderWorker {
 public:
  RenderWorker();
  ~RenderWorker();
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;
  void submit(std::shared_ptr<const Model> model, const Camera& camera, uint64_t id);
  std::optional<Frame> take();                // a finished frame, if one is ready
  std::optional<Frame> wait(double seconds);  // waits for one
  bool busy() const;
  // The image being rendered, its finished tiles over the last frame's pixels: a copy when tiles
  // arrived since `seen` (updated), else nullopt.
  std::optional<Image> progress(uint64_t& seen) const;
  void trackProgress(bool on) { track_ = on; }  // off (headless, benchmark): no tile copies

 private:
  struct Request {
    std::shared_ptr<const Model> model;
    Camera camera;
    uint64_t id = 0;
  };
  void run();
  bool renderOne(const Request& r, Frame& out);
  Image renderTracked(const Pipeline& p, const Camera& camera, RenderStats& stats);
  void copyTile(const Image& img, int x0, int y0, int x1, int y1);

  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::optional<Request> pending_;
  std::optional<Frame> finished_;
  bool working_ = false, stop_ = false;
  std::atomic<bool> cancel_{false};
  mutable std::mutex previewMutex_;  // the tiles of the frame in flight
  Image preview_;
  uint64_t previewVersion_ = 0;
  std::atomic<bool> track_{false};
  std::thread thread_;
};

// The same camera: eye, target, up, planes and field of view (the frame loop's test for "moved").
bool sameCamera(const Camera& a, const Camera& b);

class FrameLoop {
 public:
  explicit FrameLoop(ModelSpec spec);  // throws on a bad first load
  CameraController& controller() { return controller_; }
  const ModelSpec& spec() const { return spec_; }
  const std::shared_ptr<const Model>& model() const { return model_; }

  // Asks for a frame of the current camera (cancels the frame in flight). A camera that moved far
  // from the model's origin (Pipeline::farFromOrigin) re-bases the model on its eye first.
  void request();
  // Asks again only when the camera or the model changed since the last request.
  void requestIfChanged();
  // The newest finished frame, if one arrived since the last call.
  std::optional<Frame> poll() { return worker_.take(); }
  std::optional<Frame> wait(double seconds = 600.0) { return worker_.wait(seconds); }
  bool rendering() const { return worker_.busy(); }
  std::optional<Image> progress(uint64_t& seen) const { return worker_.progress(seen); }
  void trackProgress(bool on) { worker_.trackProgress(on); }

  // Reloads when a watched file changed: true when it did (also on failure: see error()).
  bool checkReload();
  // Adds or replaces key=value (the panel's switches) and rebuilds; false (error() set) if refused.
  bool setOverride(const std::string& key, const std::string& value);
  // Several at once, one rebuild (the window's size: resolution.width and .height).
  bool setOverrides(const std::vector<std::pair<std::string, std::string>>& keyValues);
  bool setPreset(const std::string& preset);
  // The last load or switch error ("" none): the last good model keeps rendering meanwhile.
  const std::string& error() const { return error_; }

  // The window's mode (issue 22): a rebuild (switch, preset, size, reload) runs on a thread of its
  // own, the calls above return at once (true: accepted) and the last model keeps rendering. A
  // rebuild asked for while one runs waits for it; only the newest waits. Off (headless, tests):
  // they build before returning.
  void buildInBackground(bool on) { background_ = on; }
  bool building() const { return build_.has_value(); }
  // Takes a finished background build (called by the UI loop every step): true when the model or
  // error() changed. A slow one (over half a second) says how long it took on stderr.
  bool finishBuild();

  // A config file opened without a preset keeps its own switches; the panel offers the fastest
  // lossless set (preset fast) with its frame time: the median of 3 frames at the camera of the
  // first call, measured on a thread of its own, again when the switches or the size changed. NaN
  // until it is ready, when it failed, and for a scene file or a model with a preset.
  double fastestLosslessMs();

 private:
  bool rebuild(const ModelSpec& next, bool reload = false);
  void adopt(std::shared_ptr<const Model> model, const ModelSpec& next, bool reload);
  void refuse(const std::string& error, bool reload);

  struct Build {
    ModelSpec spec;
    bool reload = false;
    std::chrono::steady_clock::time_point started;
    std::future<std::shared_ptr<const Model>> model;
  };
  std::optional<std::future<double>> fastMs_;
  double fastMsValue_ = -1.0;         // -1: not ready
  std::vector<std::string> fastFor_;  // the overrides it was measured with
  bool background_ = false;
  std::optional<Build> build_;
  std::optional<std::pair<ModelSpec, bool>> queued_;  // asked for during build_ (spec, reload)
  void startBuild(const ModelSpec& next, bool reload);
  const ModelSpec& target() const;  // what the model will be: the newest asked for

  ModelSpec spec_;
  std::shared_ptr<const Model> model_;
  CameraController controller_;
  RenderWorker worker_;
  std::filesystem::file_time_type stamp_{};
  std::string error_;
  uint64_t nextId_ = 1;
  std::shared_ptr<const Model> requestedModel_;
  Camera requestedCamera_;
};

}  // namespace tt::view
