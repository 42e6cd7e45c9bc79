#include "view/frame_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <future>
#include <limits>
#include <vector>

#include "util/progress.h"

namespace tt::view {

RenderWorker::RenderWorker() : thread_([this] { run(); }) {}

RenderWorker::~RenderWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    cancel_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void RenderWorker::submit(std::shared_ptr<const Model> model, const Camera& camera, uint64_t id) {
  {
    std::lock_guard lock(mutex_);
    pending_ = Request{std::move(model), camera, id};
    if (working_) cancel_ = true;
  }
  wake_.notify_all();
}

std::optional<Frame> RenderWorker::take() {
  std::lock_guard lock(mutex_);
  std::optional<Frame> f = std::move(finished_);
  finished_.reset();
  return f;
}

std::optional<Frame> RenderWorker::wait(double seconds) {
  std::unique_lock lock(mutex_);
  done_.wait_for(lock, std::chrono::duration<double>(seconds),
                 [this] { return finished_.has_value(); });
  std::optional<Frame> f = std::move(finished_);
  finished_.reset();
  return f;
}

bool RenderWorker::busy() const {
  std::lock_guard lock(mutex_);
  return working_ || pending_.has_value();
}

std::optional<Image> RenderWorker::progress(uint64_t& seen) const {
  std::lock_guard lock(previewMutex_);
  if (previewVersion_ == seen) return std::nullopt;
  seen = previewVersion_;
  return preview_;
}

void RenderWorker::copyTile(const Image& img, int x0, int y0, int x1, int y1) {
  std::lock_guard lock(previewMutex_);
  if (preview_.width() != img.width() || preview_.height() != img.height())
    preview_ = Image(img.width(), img.height());
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) preview_.at(x, y) = img.at(x, y);
  ++previewVersion_;
}

// A test hook (issue 22's view --budget tests): TWINTRACE_TEST_TILE_DELAY_US makes every tile
// this long, a slow backend on any machine.
static int tileDelayUs() {
  static const int us = [] {
    const char* v = std::getenv("TWINTRACE_TEST_TILE_DELAY_US");
    return v ? std::max(0, std::atoi(v)) : 0;
  }();
  return us;
}

Image RenderWorker::renderTracked(const Pipeline& p, const Camera& camera, RenderStats& stats) {
  FrameControl control;
  control.cancel = &cancel_;
  const int delay = tileDelayUs();
  if (track_ || delay > 0)
    control.tileDone = [this, delay](const Image& img, int x0, int y0, int x1, int y1) {
      if (delay > 0) std::this_thread::sleep_for(std::chrono::microseconds(delay));
      if (track_) copyTile(img, x0, y0, x1, y1);
    };
  return p.render(camera, &stats, control);
}

bool RenderWorker::renderOne(const Request& r, Frame& out) {
  out.model = r.model;
  out.camera = r.camera;
  out.id = r.id;
  out.a = renderTracked(*r.model->a, r.camera, out.statsA);
  if (cancel_) return false;
  if (r.model->b) out.b = renderTracked(*r.model->b, r.camera, out.statsB);
  return !cancel_;
}

void RenderWorker::run() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
    if (stop_) return;
    const Request r = std::move(*pending_);
    pending_.reset();
    cancel_ = false;
    working_ = true;
    lock.unlock();
    Frame frame;
    const bool complete = renderOne(r, frame);
    lock.lock();
    working_ = false;
    if (complete) finished_ = std::move(frame);
    done_.notify_all();
  }
}

bool sameCamera(const Camera& a, const Camera& b) {
  return a.eye == b.eye && a.target == b.target && a.up == b.up && a.nearPlane == b.nearPlane &&
         a.farPlane == b.farPlane && a.fovDegrees == b.fovDegrees;
}

FrameLoop::FrameLoop(ModelSpec spec)
    : spec_(std::move(spec)), model_(loadModel(spec_)), controller_(model_->scene.camera) {
  stamp_ = newestChange(model_->files);
}

// A camera far from the pipelines' origin gets pipelines centred on its eye first (built here,
// on the caller's thread; frames in flight keep the old model).
void FrameLoop::request() {
  const Camera& c = controller_.camera();
  if (model_->a->farFromOrigin(c))
    model_ = rebasedModel(*model_, spec_, exactPosition(c.eye, c.eyeExact));
  requestedModel_ = model_;
  requestedCamera_ = controller_.camera();
  worker_.submit(model_, requestedCamera_, nextId_++);
}

void FrameLoop::requestIfChanged() {
  const Camera& c = controller_.camera();
  if (requestedModel_ == model_ && sameCamera(c, requestedCamera_)) return;
  request();
}

void FrameLoop::adopt(std::shared_ptr<const Model> model, const ModelSpec& next, bool reload) {
  const Camera oldHome = model_->scene.camera;
  model_ = std::move(model);
  spec_ = next;
  error_.clear();
  if (reload && !sameCamera(oldHome, model_->scene.camera)) {
    controller_.setHome(model_->scene.camera);  // the file's camera changed: show it
    controller_.reset();
  }
}

void FrameLoop::refuse(const std::string& error, bool reload) {
  error_ = error;
  if (reload)  // on stderr too: the window may have its panel folded
    std::fprintf(stderr, "reload: %s (keeping the last good frame)\n", error_.c_str());
}

bool FrameLoop::rebuild(const ModelSpec& next, bool reload) {
  if (background_) {
    if (build_)
      queued_ = std::make_pair(next, reload);
    else
      startBuild(next, reload);
    return true;
  }
  try {
    adopt(loadModel(next), next, reload);
    return true;
  } catch (const std::exception& e) {
    refuse(e.what(), reload);
    return false;
  }
}

void FrameLoop::startBuild(const ModelSpec& next, bool reload) {
  if (reload) util::progressNote("[view] reloading " + next.input + " (the window keeps running)");
  build_ = Build{next, reload, std::chrono::steady_clock::now(),
                 std::async(std::launch::async, [next] { return loadModel(next); })};
}

bool FrameLoop::finishBuild() {
  if (!build_ || build_->model.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return false;
  Build b = std::move(*build_);
  build_.reset();
  try {
    adopt(b.model.get(), b.spec, b.reload);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - b.started).count();
    if (s > 0.5) {
      char line[160];
      std::snprintf(line, sizeof line, "[view] rebuilt in %.1f s (the window kept running)", s);
      util::progressNote(line);
    }
  } catch (const std::exception& e) {
    refuse(e.what(), b.reload);
  }
  if (queued_) {
    auto [next, reload] = std::move(*queued_);
    queued_.reset();
    startBuild(next, reload);
  }
  return true;
}

double FrameLoop::fastestLosslessMs() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!model_->fromConfig || !spec_.preset.empty()) return nan;
  const bool stale = fastMs_ && fastFor_ != spec_.overrides;
  if (stale && (fastMsValue_ >= 0 || std::isnan(fastMsValue_)))
    fastMs_.reset(), fastMsValue_ = -1.0;
  if (!fastMs_) {
    fastFor_ = spec_.overrides;
    ModelSpec fast = spec_;
    fast.preset = "fast", fast.compareBackend.clear(), fast.comparePreset.clear();
    fastMs_ = std::async(std::launch::async, [fast, camera = controller_.camera()] {
      const std::shared_ptr<const Model> m = loadModel(fast);
      std::vector<double> ms;
      for (int i = 0; i < 3; ++i) {
        RenderStats stats;
        m->a->render(camera, &stats);
        ms.push_back(stats.seconds * 1e3);
      }
      std::sort(ms.begin(), ms.end());
      return ms[1];
    });
  }
  if (fastMsValue_ < 0 && fastMs_->wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    try {
      fastMsValue_ = fastMs_->get();
    } catch (const std::exception&) {
      fastMsValue_ = nan;  // e.g. the config's switches refuse the preset: nothing to offer
    }
  }
  return fastMsValue_ < 0 ? nan : fastMsValue_;
}

bool FrameLoop::checkReload() {
  const auto stamp = newestChange(model_->files);
  if (stamp == stamp_) return false;
  stamp_ = stamp;
  rebuild(target(), true);
  return true;
}

bool FrameLoop::setOverride(const std::string& key, const std::string& value) {
  return setOverrides({{key, value}});
}

const ModelSpec& FrameLoop::target() const {
  if (queued_) return queued_->first;
  return build_ ? build_->spec : spec_;
}

bool FrameLoop::setOverrides(const std::vector<std::pair<std::string, std::string>>& keyValues) {
  ModelSpec next = target();
  for (const auto& [key, value] : keyValues) {
    std::erase_if(next.overrides, [&](const std::string& s) { return s.rfind(key + "=", 0) == 0; });
    next.overrides.push_back(key + "=" + value);
  }
  return rebuild(next);
}

bool FrameLoop::setPreset(const std::string& preset) {
  ModelSpec next = target();
  next.preset = preset;
  return rebuild(next);
}

}  // namespace tt::view
