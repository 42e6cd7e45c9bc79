// The window's state shared by its input handling, drawing and panel.
#pragma once

#include <deque>
#include <future>
#include <optional>
#include <string>

#include "view/budget.h"
#include "view/compose.h"
#include "view/frame_loop.h"
#include "view/window/window.h"

struct GLFWwindow;

namespace tt::view {

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;  // framebuffer pixels, y down
};

struct WindowState {
  WindowState(FrameLoop& l, const WindowOptions& o) : loop(l), options(o) {}
  FrameLoop& loop;
  WindowOptions options;
  GLFWwindow* window = nullptr;
  std::optional<Frame> frame;  // the newest finished frame
  ComposeOptions compose;
  uint64_t differing = 0;     // A vs B, of the newest frame
  std::deque<float> frameMs;  // the last frames' times (graph)
  double fps = 0, lastFrameAt = 0, lastReloadCheck = 0;
  int framesShown = 0, screenshots = 0;
  std::string pendingScreenshot;  // written at the next draw
  Rect imageRect;
  bool panelOpen = true;  // the panel beside the image (Tab hides it: the image takes the width)
  int panelW = 0;         // its width in framebuffer pixels (HiDPI: scaled)
  int sizedW = 0, sizedH = 0;  // the render size asked for last (it follows the window)
  double sizeChangedAt = 0;    // when the image area last changed size
  bool draggingDivider = false, orbiting = false;
  // The pointer as of the last cursor event (not a query of the server: see onMouseButton).
  double mouseX = 0, mouseY = 0;
  bool cursorSeen = false;
  bool fullscreen = false;
  int windowedX = 0, windowedY = 0, windowedW = 0, windowedH = 0;
  bool quit = false;
  unsigned texture = 0;
  uint64_t uploadedId = 0;  // the frame and view in the texture
  ComposeOptions uploadedCompose;
  uint64_t progressSeen = 0;
  bool showingTiles = false;  // the texture holds the frame in flight
  int textureW = 0, textureH = 0;
  // view --budget: the ladder, the picker, the rung the model has and the one being built
  std::vector<Rung> ladder;
  std::optional<RungPicker> picker;
  Config budgetBase;  // the model's switches before any rung
  int appliedRung = 0, pendingRung = -1;
  double budgetHeardAt = 0;  // when the picker last heard a time
  // At rest, the rung's error where the camera stopped: its last frame against the lossless one
  // (FLIP on a thread of its own); -1 until measured, reset by moving.
  std::optional<Frame> lastRungFrame;
  std::optional<std::future<double>> restFlipJob;
  double restFlip = -1.0;
  int lastRungRung = 0;
  std::optional<Camera> lastStepCamera;
};

void drawPanel(WindowState& s);

}  // namespace tt::view
