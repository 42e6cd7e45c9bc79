#include "view/window/window.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl2.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <stdexcept>
#include <string>

#include "metrics/image_metrics.h"
#include "view/window/state.h"

namespace tt::view {

static std::string glfwMessage;

static void onGlfwError(int, const char* description) {
  glfwMessage = description;
}

static WindowState& stateOf(GLFWwindow* w) {
  return *static_cast<WindowState*>(glfwGetWindowUserPointer(w));
}

// ---- input ------------------------------------------------------------------------------------

static void printCamera(const WindowState& s) {
  std::printf("%s", cameraXml(s.loop.controller().camera()).c_str());
  std::fflush(stdout);
}

static void toggleFullscreen(WindowState& s) {
  GLFWmonitor* monitor = glfwGetPrimaryMonitor();
  if (!monitor) return;
  s.fullscreen = !s.fullscreen;
  if (s.fullscreen) {
    glfwGetWindowPos(s.window, &s.windowedX, &s.windowedY);
    glfwGetWindowSize(s.window, &s.windowedW, &s.windowedH);
    const GLFWvidmode* mode = glfwGetVideoMode(monitor);
    glfwSetWindowMonitor(s.window, monitor, 0, 0, mode->width, mode->height, mode->refreshRate);
  } else {
    glfwSetWindowMonitor(s.window, nullptr, s.windowedX, s.windowedY, s.windowedW, s.windowedH, 0);
  }
}

static void cycleView(WindowState& s) {
  if (!s.loop.model()->b) return;
  s.compose.mode = ViewMode((int(s.compose.mode) + 1) % kViewModes);
}

// One step of a fly key (a tap moves this much; holding it moves on each frame too).
static bool flyStep(WindowState& s, int key, float step) {
  CameraController& c = s.loop.controller();
  switch (key) {
    case GLFW_KEY_W:
    case GLFW_KEY_UP:
      c.fly(step, 0, 0);
      return true;
    case GLFW_KEY_S:
    case GLFW_KEY_DOWN:
      c.fly(-step, 0, 0);
      return true;
    case GLFW_KEY_D:
    case GLFW_KEY_RIGHT:
      c.fly(0, step, 0);
      return true;
    case GLFW_KEY_A:
    case GLFW_KEY_LEFT:
      c.fly(0, -step, 0);
      return true;
    case GLFW_KEY_E:
      c.fly(0, 0, step);
      return true;
    case GLFW_KEY_Q:
      c.fly(0, 0, -step);
      return true;
  }
  return false;
}

static void onKey(GLFWwindow* w, int key, int, int action, int) {
  WindowState& s = stateOf(w);
  if (action != GLFW_PRESS || ImGui::GetIO().WantCaptureKeyboard) return;
  if (flyStep(s, key, 0.02f)) return;
  switch (key) {
    case GLFW_KEY_ESCAPE:
      s.quit = true;
      break;
    case GLFW_KEY_R:
      s.loop.controller().reset();
      break;
    case GLFW_KEY_C:
      printCamera(s);
      break;
    case GLFW_KEY_SPACE:
    case GLFW_KEY_P:
      s.pendingScreenshot = numberedScreenshotName(++s.screenshots);
      break;
    case GLFW_KEY_F:
    case GLFW_KEY_F11:
      toggleFullscreen(s);
      break;
    case GLFW_KEY_V:
      cycleView(s);
      break;
    case GLFW_KEY_TAB:
      s.panelOpen = !s.panelOpen;
      break;
  }
}

static int dividerX(const WindowState& s) {
  return s.imageRect.x + int(s.compose.divider * float(s.imageRect.w));
}

static void onMouseButton(GLFWwindow* w, int button, int action, int) {
  WindowState& s = stateOf(w);
  if (button != GLFW_MOUSE_BUTTON_LEFT) return;
  if (action == GLFW_RELEASE) {
    s.orbiting = s.draggingDivider = false;
    return;
  }
  if (ImGui::GetIO().WantCaptureMouse) return;
  // The press happened where the last cursor event left the pointer. Asking the X server instead
  // (glfwGetCursorPos) gives where the pointer is now: a viewer busy on a frame gets press, move
  // and release in one poll, and would see a drag of length zero.
  if (!s.cursorSeen) glfwGetCursorPos(w, &s.mouseX, &s.mouseY);
  const bool split = s.loop.model()->b && s.compose.mode == ViewMode::Split;
  s.draggingDivider = split && std::abs(s.mouseX - dividerX(s)) < 8;
  s.orbiting = !s.draggingDivider;
}

static void onCursor(GLFWwindow* w, double x, double y) {
  WindowState& s = stateOf(w);
  const double dx = x - s.mouseX, dy = y - s.mouseY;
  s.mouseX = x, s.mouseY = y, s.cursorSeen = true;
  if (s.draggingDivider && s.imageRect.w > 0)
    s.compose.divider = std::clamp(float(x - s.imageRect.x) / float(s.imageRect.w), 0.0f, 1.0f);
  else if (s.orbiting)
    s.loop.controller().orbit(float(-dx) * 0.01f, float(dy) * 0.01f);
}

static void onScroll(GLFWwindow* w, double, double dy) {
  if (ImGui::GetIO().WantCaptureMouse) return;
  stateOf(w).loop.controller().dolly(float(dy));
}

static void flyHeldKeys(WindowState& s, float dt) {
  if (ImGui::GetIO().WantCaptureKeyboard) return;
  for (int key : {GLFW_KEY_W, GLFW_KEY_UP, GLFW_KEY_S, GLFW_KEY_DOWN, GLFW_KEY_A, GLFW_KEY_LEFT,
                  GLFW_KEY_D, GLFW_KEY_RIGHT, GLFW_KEY_Q, GLFW_KEY_E})
    if (glfwGetKey(s.window, key) == GLFW_PRESS) flyStep(s, key, 0.5f * dt);
}

// ---- frames -----------------------------------------------------------------------------------

static bool sameCompose(const ComposeOptions& a, const ComposeOptions& b) {
  return a.mode == b.mode && a.divider == b.divider && a.flickerShowsB == b.flickerShowsB &&
         a.gain == b.gain;
}

static void uploadImage(WindowState& s, const Image& img) {
  const std::vector<uint8_t> rgba = toRgba8(img);
  glBindTexture(GL_TEXTURE_2D, s.texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, img.width(), img.height(), 0, GL_RGBA, GL_UNSIGNED_BYTE,
               rgba.data());
  s.textureW = img.width(), s.textureH = img.height();
}

// Uploads the composed frame when the frame or the view changed since the last upload; on a slow
// frame (over 0.2 s), the tiles of the frame in flight as they finish.
static void upload(WindowState& s) {
  const bool slow =
      s.pendingScreenshot.empty() && s.loop.rendering() && glfwGetTime() - s.lastFrameAt > 0.2;
  if (slow) {
    if (std::optional<Image> tiles = s.loop.progress(s.progressSeen)) {
      uploadImage(s, *tiles);
      s.uploadedId = 0;  // the finished frame replaces it
      s.showingTiles = true;
    }
    if (s.showingTiles) return;
  }
  if (s.uploadedId == s.frame->id && sameCompose(s.uploadedCompose, s.compose)) return;
  s.uploadedId = s.frame->id;
  s.uploadedCompose = s.compose;
  s.showingTiles = false;
  uploadImage(s, screenshotImage(*s.frame, s.compose));
}

static void takeFrame(WindowState& s, Frame f) {
  const double now = glfwGetTime();
  if (s.lastFrameAt > 0) s.fps = 1.0 / std::max(now - s.lastFrameAt, 1e-6);
  s.lastFrameAt = now;
  s.frameMs.push_back(float(f.msA()));
  while (s.frameMs.size() > 240) s.frameMs.pop_front();
  s.differing = differingPixels(f.a, f.b);
  s.frame = std::move(f);
  ++s.framesShown;
  if (s.framesShown == 1 && s.frame->model->config.options().view.screenshot)
    s.pendingScreenshot = numberedScreenshotName(++s.screenshots);
}

static void followWindowSize(WindowState& s);

// The error of the rung held, measured where the camera stopped: when the lossless frame at rest
// arrives at the camera of the rung's last frame, FLIP between them runs on its own thread.
static void measureAtRest(WindowState& s, const Frame* fresh, bool moving) {
  if (moving) s.restFlip = -1.0;
  if (s.restFlipJob &&
      s.restFlipJob->wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    s.restFlip = s.restFlipJob->get();
    s.restFlipJob.reset();
  }
  if (!fresh) return;
  if (s.appliedRung > 0) {
    s.lastRungFrame = *fresh, s.lastRungRung = s.appliedRung;
  } else if (s.picker->resting() && s.lastRungFrame && !s.restFlipJob && s.restFlip < 0 &&
             sameCamera(fresh->camera, s.lastRungFrame->camera) &&
             fresh->a.width() == s.lastRungFrame->a.width() &&
             fresh->a.height() == s.lastRungFrame->a.height()) {
    s.restFlipJob = std::async(
        std::launch::async,
        [lossless = fresh->a, rung = s.lastRungFrame->a] { return meanFlip(lossless, rung); });
  }
}

// view --budget, each step: the picker hears of the new frame (its rung's, when its model is the
// rung's) and of whether the camera moved; a rung it asks for is built in the background.
static void holdBudget(WindowState& s, const Frame* fresh) {
  if (!s.picker) return;
  const Camera& cam = s.loop.controller().camera();
  const bool moving = s.lastStepCamera && !sameCamera(cam, *s.lastStepCamera);
  s.lastStepCamera = cam;
  const bool ofApplied = fresh && s.pendingRung < 0 && fresh->model == s.loop.model();
  const double now = glfwGetTime(), waited = (now - std::max(s.lastFrameAt, s.budgetHeardAt)) * 1e3;
  if (ofApplied) {
    s.picker->frame(s.appliedRung, fresh->msA(), moving, now);
  } else if (moving && s.pendingRung < 0 && waited > 2 * s.options.budgetMs) {
    // flying cancels every frame that outlasts a step: no frame finishes, and the time waited
    // for one is what this rung costs at least
    s.picker->frame(s.appliedRung, waited, true, now);
  } else {
    s.picker->frame(-1, 0.0, moving, now);
  }
  if (ofApplied || waited > 2 * s.options.budgetMs) s.budgetHeardAt = now;
  measureAtRest(s, ofApplied ? fresh : nullptr, moving);
  const int want = s.picker->rung();
  if (want == s.appliedRung || s.pendingRung >= 0) return;
  if (s.loop.setOverrides(rungSwitches(s.ladder, size_t(want), s.budgetBase))) s.pendingRung = want;
}

static void stepLoop(WindowState& s, float dt) {
  flyHeldKeys(s, dt);
  if (s.loop.finishBuild() &&
      s.pendingRung >= 0)  // a rebuild done off this thread: its model renders next
    s.appliedRung = s.pendingRung, s.pendingRung = -1;
  followWindowSize(s);
  const double now = glfwGetTime();
  s.compose.flickerShowsB = std::fmod(now, 1.0) >= 0.5;
  if (now - s.lastReloadCheck > 0.2) {
    s.lastReloadCheck = now;
    if (s.loop.checkReload()) s.loop.request();
  }
  const bool continuous = s.options.doloop || s.frame->model->config.options().view.loop;
  if (continuous && !s.loop.rendering())
    s.loop.request();
  else
    s.loop.requestIfChanged();
  std::optional<Frame> f = s.loop.poll();
  holdBudget(s, f ? &*f : nullptr);
  if (f) takeFrame(s, std::move(*f));
  if (s.options.loop.frames > 0 && s.framesShown >= s.options.loop.frames) {
    if (!s.options.loop.screenshot.empty()) s.pendingScreenshot = s.options.loop.screenshot;
    s.quit = true;
  }
}

// ---- drawing ----------------------------------------------------------------------------------

// The framebuffer left of the panel: where the image goes.
static Rect imageArea(const WindowState& s, int fbW, int fbH) {
  const int panel = s.panelOpen ? std::min(s.panelW, fbW - 1) : 0;
  return {0, 0, std::max(1, fbW - panel), fbH};
}

// The image in `area`: 1:1 and centred when it fits, else scaled down with its aspect kept.
static Rect fitRect(const Rect& area, int imgW, int imgH) {
  if (area.w >= imgW && area.h >= imgH)
    return {area.x + (area.w - imgW) / 2, area.y + (area.h - imgH) / 2, imgW, imgH};
  const double scale = std::min(double(area.w) / imgW, double(area.h) / imgH);
  const int w = std::max(1, int(imgW * scale)), h = std::max(1, int(imgH * scale));
  return {area.x + (area.w - w) / 2, area.y + (area.h - h) / 2, w, h};
}

// Without --width/--height the render takes the image area's size, once it has held still for
// 0.2 s (a drag of the window's border asks for one frame, not one per pixel).
static void followWindowSize(WindowState& s) {
  if (s.options.fixedSize) return;
  int fbW = 0, fbH = 0;
  glfwGetFramebufferSize(s.window, &fbW, &fbH);
  if (fbW < 16 || fbH < 16) return;  // minimised or shrunk to nothing: keep the render
  const Rect area = imageArea(s, fbW, fbH);
  const double now = glfwGetTime();
  if (area.w != s.sizedW || area.h != s.sizedH) {
    if (s.sizeChangedAt == 0) s.sizeChangedAt = now;
    if (now - s.sizeChangedAt < 0.2) return;
    s.sizedW = area.w, s.sizedH = area.h, s.sizeChangedAt = 0;
    if (s.loop.model()->config.options().render.width == area.w &&
        s.loop.model()->config.options().render.height == area.h)
      return;
    if (s.loop.setOverrides({{"resolution.width", std::to_string(area.w)},
                             {"resolution.height", std::to_string(area.h)}}))
      s.loop.request();
  }
}

static void drawImage(WindowState& s, int fbW, int fbH) {
  s.imageRect = fitRect(imageArea(s, fbW, fbH), s.textureW, s.textureH);
  const Rect& r = s.imageRect;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, fbW, fbH, 0, -1, 1);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glEnable(GL_TEXTURE_2D);
  glBindTexture(GL_TEXTURE_2D, s.texture);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
  glBegin(GL_QUADS);
  glTexCoord2f(0, 0), glVertex2i(r.x, r.y);
  glTexCoord2f(1, 0), glVertex2i(r.x + r.w, r.y);
  glTexCoord2f(1, 1), glVertex2i(r.x + r.w, r.y + r.h);
  glTexCoord2f(0, 1), glVertex2i(r.x, r.y + r.h);
  glEnd();
  glDisable(GL_TEXTURE_2D);
}

static void drawDivider(const WindowState& s) {
  if (!s.frame->model->b || s.compose.mode != ViewMode::Split) return;
  const int x = dividerX(s);
  glColor3f(1.0f, 1.0f, 1.0f);
  glBegin(GL_LINES);
  glVertex2f(float(x) + 0.5f, float(s.imageRect.y));
  glVertex2f(float(x) + 0.5f, float(s.imageRect.y + s.imageRect.h));
  glEnd();
}

// The screenshot: the window's own pixels of the image (read back before the overlay is drawn)
// when it is shown 1:1 and the file is PNG; otherwise the frame itself.
static void writePendingScreenshot(WindowState& s, int fbH) {
  const std::string path = std::move(s.pendingScreenshot);
  s.pendingScreenshot.clear();
  const Rect& r = s.imageRect;
  const bool exact = r.w == s.textureW && r.h == s.textureH && path.ends_with(".png");
  if (!exact) return writeScreenshot(*s.frame, s.compose, path);
  std::vector<uint8_t> rgb(size_t(r.w) * r.h * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(r.x, fbH - r.y - r.h, r.w, r.h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  Image img(r.w, r.h);
  for (int y = 0; y < r.h; ++y)
    for (int x = 0; x < r.w; ++x) {
      const uint8_t* p = &rgb[(size_t(r.h - 1 - y) * r.w + x) * 3];
      img.at(x, y) = Color(p[0], p[1], p[2]) / 255.0f;
    }
  writeImage(img, path);
  std::printf("screenshot: %s (read back from the window)\n", path.c_str());
  std::fflush(stdout);  // seen at once by whoever reads the output (a pipe, a file)
}

// A reload error over the image's top-left corner, whether the panel is open or folded; while a
// rebuild runs, "building..." (the last frame stays).
static void drawErrorOverImage(const WindowState& s) {
  if (s.loop.error().empty() && !s.loop.building()) return;
  const std::string text = s.loop.building() ? std::string("building... (showing the last frame)")
                                             : s.loop.error() + " (showing the last good frame)";
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  const ImVec2 at(float(s.imageRect.x) + 8.0f, float(s.imageRect.y) + 8.0f);
  const float wrap = std::max(100.0f, float(s.imageRect.w) - 16.0f);
  const ImVec2 size = ImGui::CalcTextSize(text.c_str(), nullptr, false, wrap);
  dl->AddRectFilled(ImVec2(at.x - 4, at.y - 4), ImVec2(at.x + size.x + 4, at.y + size.y + 4),
                    IM_COL32(0, 0, 0, 200));
  const ImU32 colour =
      s.loop.building() ? IM_COL32(255, 220, 120, 255) : IM_COL32(255, 110, 110, 255);
  dl->AddText(nullptr, 0.0f, at, colour, text.c_str(), nullptr, wrap);
}

// view --budget: the rung held, its frame time and its FLIP, at the image's bottom-left.
static void drawBudget(const WindowState& s) {
  if (!s.picker || !s.frame) return;
  std::string text = budgetLine(s.options.budgetMs, s.ladder, s.appliedRung, s.frame->msA());
  if (s.picker->resting()) {
    char at[120];
    if (s.restFlip >= 0)
      std::snprintf(at, sizeof at, "  (at rest: lossless; rung %d measured F%.3f here)",
                    s.lastRungRung, s.restFlip);
    else
      std::snprintf(at, sizeof at, "  (at rest: lossless)");
    text += at;
  }
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  const ImVec2 size = ImGui::CalcTextSize(text.c_str());
  const ImVec2 at(float(s.imageRect.x) + 8.0f,
                  float(s.imageRect.y + s.imageRect.h) - size.y - 8.0f);
  dl->AddRectFilled(ImVec2(at.x - 4, at.y - 4), ImVec2(at.x + size.x + 4, at.y + size.y + 4),
                    IM_COL32(0, 0, 0, 200));
  dl->AddText(at, IM_COL32(140, 230, 140, 255), text.c_str());
}

static void drawWindow(WindowState& s) {
  int fbW = 0, fbH = 0;
  glfwGetFramebufferSize(s.window, &fbW, &fbH);
  fbW = std::max(fbW, 1), fbH = std::max(fbH, 1);  // minimised or 1x1: still a valid viewport
  glViewport(0, 0, fbW, fbH);
  glClearColor(0.1f, 0.1f, 0.1f, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  if (!s.frame->a.width()) return;
  upload(s);
  drawImage(s, fbW, fbH);
  if (!s.pendingScreenshot.empty()) writePendingScreenshot(s, fbH);
  drawDivider(s);
  ImGui_ImplOpenGL2_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  drawPanel(s);
  drawErrorOverImage(s);
  drawBudget(s);
  ImGui::Render();
  ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
  glfwSwapBuffers(s.window);
}

// ---- setup ------------------------------------------------------------------------------------

// The panel's width at the monitor's content scale (HiDPI: 2 on a 4K laptop), and the font scale.
static float contentScale() {
  float xs = 1, ys = 1;
  if (GLFWmonitor* m = glfwGetPrimaryMonitor()) glfwGetMonitorContentScale(m, &xs, &ys);
  return std::clamp(std::max(xs, ys), 1.0f, 4.0f);
}
constexpr int kPanelWidth = 340;  // at scale 1

// The window: the image's size, and the panel beside it.
static GLFWwindow* openWindow(const Pipeline& a, bool fullscreen, int panelW) {
  GLFWmonitor* monitor = fullscreen ? glfwGetPrimaryMonitor() : nullptr;
  const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr;
  const int w = mode ? mode->width : std::clamp(a.settings().width, 64, 16384) + panelW;
  const int h = mode ? mode->height : std::clamp(a.settings().height, 64, 16384);
  const std::string title = "twintrace view: " + a.backend().name();
  GLFWwindow* window = glfwCreateWindow(w, h, title.c_str(), monitor, nullptr);
  if (!window) {
    glfwTerminate();
    throw std::runtime_error("cannot open a window (" + glfwMessage +
                             "): use --headless to render without one");
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0);
  return window;
}

static void installInput(WindowState& s) {
  glfwSetWindowUserPointer(s.window, &s);
  glfwSetKeyCallback(s.window, onKey);  // before ImGui's: it chains to these
  glfwSetMouseButtonCallback(s.window, onMouseButton);
  glfwSetCursorPosCallback(s.window, onCursor);
  glfwSetScrollCallback(s.window, onScroll);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsDark();
  const float scale = contentScale();
  ImGui::GetStyle().ScaleAllSizes(scale);
  ImGui::GetIO().FontGlobalScale = scale;
  ImGui_ImplGlfw_InitForOpenGL(s.window, true);
  ImGui_ImplOpenGL2_Init();
  glGenTextures(1, &s.texture);
  glBindTexture(GL_TEXTURE_2D, s.texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
}

static void closeWindow(WindowState& s) {
  glDeleteTextures(1, &s.texture);
  ImGui_ImplOpenGL2_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(s.window);
  glfwTerminate();
}

static void updateTitle(WindowState& s, double& lastTitle) {
  const double now = glfwGetTime();
  if (now - lastTitle < 0.5) return;
  lastTitle = now;
  char title[200];
  const std::string backend = s.frame->model->a->backend().name();
  std::snprintf(title, sizeof title, "twintrace view: %s  %.1f fps", backend.c_str(), s.fps);
  glfwSetWindowTitle(s.window, title);
}

int runWindow(FrameLoop& loop, const WindowOptions& options) {
  const bool fullscreen = options.fullscreen || loop.model()->config.options().view.fullscreen;
  WindowState s(loop, options);
  if (options.budgetMs > 0) {  // the ladder measured and rung 0 applied before the window opens
    s.ladder = measuredLadder(loop);
    s.budgetBase = loop.model()->config;
    s.picker.emplace(options.budgetMs, int(s.ladder.size()));
    if (!loop.setOverrides(rungSwitches(s.ladder, 0, s.budgetBase)))
      throw std::runtime_error(loop.error());
  }
  glfwSetErrorCallback(onGlfwError);
  if (!glfwInit())
    throw std::runtime_error("cannot open a window (" + glfwMessage +
                             "): no display? use --headless to render without one");
  s.panelW = int(float(kPanelWidth) * contentScale());
  s.window = openWindow(*loop.model()->a, fullscreen, s.panelW);
  s.sizedW = loop.model()->a->settings().width, s.sizedH = loop.model()->a->settings().height;
  s.fullscreen = fullscreen;
  s.compose = options.loop.compose;
  installInput(s);
  loop.trackProgress(true);
  loop.buildInBackground(true);
  loop.request();
  s.frame = loop.wait();  // the first frame before the window shows anything
  if (!s.frame) throw std::runtime_error("the first frame did not finish");
  takeFrame(s, std::move(*s.frame));
  double last = glfwGetTime(), lastTitle = 0;
  while (!s.quit && !glfwWindowShouldClose(s.window)) {
    glfwPollEvents();
    const double now = glfwGetTime();
    stepLoop(s, float(now - last));
    last = now;
    drawWindow(s);
    updateTitle(s, lastTitle);
    if (!s.loop.rendering() && s.pendingScreenshot.empty()) glfwWaitEventsTimeout(0.01);
  }
  if (!s.pendingScreenshot.empty()) drawWindow(s);
  closeWindow(s);
  return 0;
}

}  // namespace tt::view
