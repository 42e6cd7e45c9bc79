// Per-frame light reach (thesis §3.3): which lights can reach which object at all, so shading
// skips lights whose far range ends before the object, and objects no light reaches are shaded
// by their ambient terms alone.
#pragma once

#include <cstdint>
#include <vector>

#include "core/color.h"
#include "scene/scene.h"

namespace tt {

class LightReach {
 public:
  LightReach() = default;
  explicit LightReach(const Scene& scene);
  bool enabled() const { return !reaches_.empty(); }
  bool reaches(uint32_t object, size_t light) const { return reaches_[object * lights_ + light]; }
  bool anyLight(uint32_t object) const { return any_[object]; }
  // With at most 32 lights: bit l set when light l reaches the object (0 when none does).
  uint32_t mask(uint32_t object) const { return mask_[object]; }
  // sum over lights of La*Ma in light order: the whole shading of an object no light reaches
  const Color& ambientOnly(uint32_t object) const { return ambient_[object]; }
  uint64_t unlitCount() const;

 private:
  size_t lights_ = 0;
  std::vector<uint8_t> reaches_, any_;
  std::vector<uint32_t> mask_;
  std::vector<Color> ambient_;
};

}  // namespace tt
