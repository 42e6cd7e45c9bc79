#include "view/camera_control.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tt::view {

static vec3 rotateAbout(const vec3& v, const vec3& axis, float angle) {
  // Rodrigues' formula, axis of unit length.
  const float c = std::cos(angle), s = std::sin(angle);
  return v * c + glm::cross(axis, v) * s + axis * (glm::dot(axis, v) * (1.0f - c));
}

static vec3 rightAxis(const Camera& cam) {
  return glm::normalize(glm::cross(glm::normalize(cam.up), glm::normalize(cam.eye - cam.target)));
}

void CameraController::orbit(float yaw, float pitch) {
  const vec3 up = glm::normalize(cam_.up);
  vec3 offset = rotateAbout(cam_.eye - cam_.target, up, yaw);
  const float length = glm::length(offset);
  const float angleToUp = std::acos(std::clamp(glm::dot(offset / length, up), -1.0f, 1.0f));
  const float kMargin = 0.02f;
  const float tilt = std::clamp(angleToUp - pitch, kMargin, 3.14159265f - kMargin) - angleToUp;
  Camera turned = cam_;
  turned.eye = cam_.target + offset;
  offset = rotateAbout(offset, rightAxis(turned), tilt);  // +angle: away from up
  cam_.eye = cam_.target + offset;
}

void CameraController::fly(float forward, float right, float up) {
  const vec3 view = cam_.target - cam_.eye;
  const float distance = glm::length(view);
  const vec3 move = (view / distance) * forward + rightAxis(cam_) * right + glm::normalize(cam_.up) * up;
  cam_.eye += move * distance;
  cam_.target += move * distance;
}

void CameraController::dolly(float steps) {
  const vec3 offset = cam_.eye - cam_.target;
  const float scale = std::pow(0.9f, steps);
  const float distance = std::max(glm::length(offset) * scale, 1e-3f);
  cam_.eye = cam_.target + glm::normalize(offset) * distance;
}

static std::string vecXml(const char* name, const vec3& v) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "<%s x=\"%.9g\" y=\"%.9g\" z=\"%.9g\"/>", name, double(v.x), double(v.y),
                double(v.z));
  return buf;
}

std::string cameraXml(const Camera& cam) {
  char tail[200];
  std::snprintf(tail, sizeof tail, "  <plane near=\"%.9g\" far=\"%.9g\"/>\n  <fov value=\"%.9g\"/>\n",
                double(cam.nearPlane), double(cam.farPlane), double(cam.fovDegrees));
  return "<camera>\n  " + vecXml("eye", cam.eye) + " " + vecXml("target", cam.target) + " " +
         vecXml("up", cam.up) + "\n" + tail + "</camera>\n";
}

}  // namespace tt::view
