#include "scene/image_size.h"

#include "scene/settings.h"

namespace tt {

SideRange imageSideRange() {
  const Setting& width = *findSetting("resolution.width");
  return {int(width.lo), int(width.hi)};
}

}  // namespace tt
