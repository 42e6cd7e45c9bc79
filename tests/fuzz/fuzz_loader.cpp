// libFuzzer harness for the scene and config loaders (issue 5). Every input must either load or
// throw InputError; anything else (a crash, a sanitizer report, another exception, a hang) is a
// finding (range limits are checked by Config::set). Built by tools/fuzz.sh with clang -fsanitize=fuzzer,address,undefined.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "scene/config.h"
#include "scene/loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  const auto quiet = [](const std::string&) {};
  try {
    const tt::Scene scene = tt::parseScene(xml, "fuzz.xml", quiet);
    // Everything a loaded scene promises downstream code: finite numbers, valid indices.
    for (const tt::Sphere& s : scene.spheres)
      if (!(s.radius > 0.0f) || s.material >= scene.materials.size()) std::abort();
    for (const tt::Plane& p : scene.planes)
      if (p.material >= scene.materials.size()) std::abort();
    for (const tt::Group& g : scene.groups) {
      for (uint32_t i : g.spheres)
        if (i >= scene.spheres.size()) std::abort();
      for (uint32_t i : g.groups)
        if (i >= scene.groups.size()) std::abort();
    }
  } catch (const tt::InputError&) {
  }
  try {
    tt::Config config;
    tt::parseConfig(xml, "fuzz.xml", config, quiet);
    if (config.options().render.width < 1) std::abort();  // limits are checked on set
  } catch (const tt::InputError&) {
  }
  return 0;
}
