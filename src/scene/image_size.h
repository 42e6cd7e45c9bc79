// The image sizes a config takes, for the checks of other inputs that set one (the regression
// manifest's width= and height=): the range of the registry's resolution settings.
#pragma once

namespace tt {

struct SideRange {
  int lo = 1, hi = 1;
};
// resolution.width's range (resolution.height's is the same).
SideRange imageSideRange();

}  // namespace tt
