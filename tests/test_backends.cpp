// The backend factory and a fact every backend shares (a sphere that casts no shadow is seen but
// does not occlude). Agreement with brute force, for every backend and structure, is in
// test_conformance.cpp.
#include <gtest/gtest.h>

#include <string>

#include "backends/table.h"
#include "conformance_support.h"
#include "scene/settings.h"

using namespace tt;
using tt::testing::allVariants;
using tt::testing::Variant;

TEST(Backends, UnknownNameIsAnError) {
  Scene s;
  EXPECT_THROW(makeBackend("optix", s, Config()), std::exception);
}

TEST(Backends, EveryFactoryNameIsInTheConformanceList) {
  for (const std::string& name : backendNames()) {
    bool listed = false;
    for (const Variant& v : allVariants()) listed |= v.backend == name;
    EXPECT_TRUE(listed) << name << " is not in tests/conformance_support.h";
  }
}

TEST(Backends, EveryHierarchyTypeIsInTheConformanceList) {
  const Setting* type = findSetting("hierarchy.type");
  ASSERT_NE(type, nullptr);
  for (const std::string& choice : type->choices) {
    bool listed = false;
    for (const Variant& v : allVariants())
      for (const auto& [key, value] : v.sets)
        listed |= v.thesis() && key == "hierarchy.type" && value == choice;
    EXPECT_TRUE(listed) << "hierarchy.type=" << choice << " is not in tests/conformance_support.h";
  }
}

TEST(Backends, NonCastingObjectsDoNotOcclude) {
  Scene s;
  s.materials.push_back(Material{});
  Sphere sp;
  sp.center = vec3(0, 0, 5);
  sp.castShadow = false;
  s.spheres.push_back(sp);
  for (const Variant& v : allVariants()) {
    const auto b = tt::testing::makeVariant(v, s);
    Ray r;
    Hit h;
    EXPECT_TRUE(b->intersect(r, h)) << v.label;  // still seen
    EXPECT_FALSE(b->occluded(r)) << v.label;     // but casts no shadow
  }
}
