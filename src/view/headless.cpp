#include "view/headless.h"

#include <cstdio>

namespace tt::view {

Image screenshotImage(const Frame& frame, const ComposeOptions& compose) {
  return tt::view::compose(frame.a, frame.b, compose);
}

void writeScreenshot(const Frame& frame, const ComposeOptions& compose, const std::string& path) {
  writeImage(screenshotImage(frame, compose), path);
  std::printf("screenshot: %s\n", path.c_str());
  std::fflush(stdout);
}

std::string numberedScreenshotName(int n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "twintrace_view_%03d.png", n);
  return buf;
}

std::optional<Frame> runHeadless(FrameLoop& loop, const LoopOptions& options) {
  std::optional<Frame> last;
  const int frames = options.frames > 0 ? options.frames : 1;
  for (int i = 0; i < frames; ++i) {
    loop.checkReload();  // a reload error goes to stderr (FrameLoop::checkReload)
    loop.request();
    if (std::optional<Frame> f = loop.wait()) last = std::move(f);
  }
  if (last && !options.screenshot.empty())
    writeScreenshot(*last, options.compose, options.screenshot);
  if (last && last->model->config.options().view.screenshot)
    writeScreenshot(*last, options.compose, numberedScreenshotName(1));
  return last;
}

}  // namespace tt::view
