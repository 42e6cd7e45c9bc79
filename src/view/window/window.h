// The viewer's window (GLFW + Dear ImGui on OpenGL 2): shows the frame loop's frames, steers the
// camera, draws the overlay and the switches panel. Only the twintrace executable links it.
#pragma once

#include "view/frame_loop.h"
#include "view/headless.h"

namespace tt::view {

struct WindowOptions {
  LoopOptions loop;
  bool fullscreen = false;  // also resolution.fullscreen
  bool doloop = false;      // render continuously (also misc.doloop and --frames)
  bool fixedSize = false;
  double budgetMs = 0.0;  // view --budget: the rung of the quality ladder that holds it (0: off) //
                          // --width/--height given: the render keeps its size, scaled to the window
};

// Runs until Esc, the close button or --frames. Throws std::runtime_error naming --headless when
// no window can be opened (no display).
int runWindow(FrameLoop& loop, const WindowOptions& options);

}  // namespace tt::view
