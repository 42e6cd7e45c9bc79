// `twintrace render`'s work once its arguments are parsed (src/app/render.cpp): --repeat frames
// timed through one Pipeline, the last written atomically, then the summary line or the JSON
// document, the counters, the time split and the explanation asked for. And --list-settings.
#pragma once

#include <cstdint>
#include <string>

#include "scene/config.h"
#include "scene/scene.h"

namespace tt {

struct RenderRequest {
  std::string input, output;  // the scene or config file (for messages), the image written
  bool stats = false, explain = false, json = false, profile = false;
  int repeat = 1;
  bool quiet = false;  // no progress line on stderr
};

// Renders and reports as asked. Returns the non-finite pixels of the last frame (written black).
uint64_t renderFrames(const Scene& scene, const Config& config, const RenderRequest& request);

// Every config switch with its default, kind, values and help, one line each.
void printSettings();
// render --list-backends: the backend table (capabilities, structures, own settings, help).
void printBackends();

}  // namespace tt
