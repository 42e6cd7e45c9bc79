// Random rays for the agreement tests (test_conformance, test_hierarchy): check/cases.h, which
// twintrace check-backend shares.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "check/cases.h"
#include "core/intersect.h"
#include "core/math.h"

namespace tt::testing {

using check::Bounds;
using check::edgeRays;
using check::randomRays;
using check::sceneBounds;

}  // namespace tt::testing
