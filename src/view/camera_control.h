// The viewer's camera: fly (WASD, arrows), orbit the target (mouse drag), dolly (wheel), reset to
// the file's camera, and the <camera> element to paste back into a scene file. Plain math, no
// window: tested on its own.
#pragma once

#include <string>

#include "scene/scene.h"

namespace tt::view {

class CameraController {
 public:
  explicit CameraController(const Camera& home) : home_(home), cam_(home) {}
  const Camera& camera() const { return cam_; }
  const Camera& home() const { return home_; }
  void setHome(const Camera& home) { home_ = home; }
  void reset() { cam_ = home_; }
  void set(const Camera& cam) { cam_ = cam; }

  // Turns the eye around the target: yaw about the camera's up axis, pitch about its right axis
  // (radians). The pitch stops short of the up axis so the view never flips.
  void orbit(float yaw, float pitch);
  // Moves eye and target together along the view (forward), the right axis and the up axis, in
  // units of the eye-target distance.
  void fly(float forward, float right, float up);
  // Moves the eye towards the target (steps > 0) or away: each step scales the distance by 0.9.
  void dolly(float steps);

 private:
  Camera home_;
  Camera cam_;
};

// <camera> with eye, target, up, plane and fov, printed so that loading it gives the same floats.
std::string cameraXml(const Camera& cam);

}  // namespace tt::view
