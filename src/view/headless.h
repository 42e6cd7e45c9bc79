// --headless: the frame loop without a window (no display needed): N frames, reloading a changed
// file between them, then the screenshot of the last one.
#pragma once

#include <optional>
#include <string>

#include "view/compose.h"
#include "view/frame_loop.h"

namespace tt::view {

struct LoopOptions {
  int frames = 0;          // quit after this many finished frames (0: no limit; headless: 1)
  std::string screenshot;  // written from the last frame when the loop ends
  ComposeOptions compose;  // what a screenshot shows when comparing
};

// The image a screenshot writes: the frame as the view mode composes it.
Image screenshotImage(const Frame& frame, const ComposeOptions& compose);
// Writes it atomically as render does (PNG or EXR by extension).
void writeScreenshot(const Frame& frame, const ComposeOptions& compose, const std::string& path);
// "twintrace_view_001.png", ...: the screenshot key's and misc.screenshot's file names.
std::string numberedScreenshotName(int n);

// Renders the frames and returns the last one; a reload error goes to stderr, the last good
// frame stays.
std::optional<Frame> runHeadless(FrameLoop& loop, const LoopOptions& options);

}  // namespace tt::view
