// The typed settings registry: one declaration per switch; every refusal comes from it, naming
// where the value came from; --explain's "does not apply" notes are read from it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "render/pipeline.h"
#include "backends/table.h"
#include "scene/config.h"
#include "scene/loader.h"
#include "scene/settings.h"
#include "support.h"

using namespace tt;

namespace {

std::string refusal(const std::string& key, const std::string& value) {
  try {
    checkSetting(key, value, "here");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Settings, EveryDefaultIsAValueOfItsSetting) {
  for (const Setting& s : settingsRegistry()) EXPECT_EQ(refusal(s.key, s.defaultValue), "") << s.key;
}

TEST(Settings, KeysAreDeclaredOnce) {
  for (const Setting& s : settingsRegistry()) EXPECT_EQ(findSetting(s.key), &s) << s.key;
}

TEST(Settings, TypesRangesAndChoicesAreChecked) {
  EXPECT_EQ(refusal("shadow.use", "2"), "here: 'shadow.use' needs 0 or 1 (got '2')");
  EXPECT_EQ(refusal("octree.depth", "17"), "here: 'octree.depth' must be an integer in [1, 16] (got '17')");
  EXPECT_EQ(refusal("octree.depth", "2.5"), "here: 'octree.depth' must be an integer in [1, 16] (got '2.5')");
  EXPECT_EQ(refusal("sampling.threshold", "-1"), "here: 'sampling.threshold' must be a number in [0, inf] (got '-1')");
  EXPECT_EQ(refusal("reflection.depth", "deep"), "here: 'reflection.depth' needs a number (got 'deep')");
  EXPECT_EQ(refusal("hierarchy.type", "kdtree"),
            "here: 'hierarchy.type' must be one of none | scene | spheres | aabb | octree | bvh (got 'kdtree')");
  EXPECT_EQ(refusal("embree.packet", "3"), "here: 'embree.packet' must be one of 0 | 1 | 4 | 8 | 16 (got '3')");
  EXPECT_EQ(refusal("embree.flags", "compact,robust"), "");
  EXPECT_EQ(refusal("embree.flags", "compact,fast"),
            "here: 'embree.flags' must be none or a comma list of compact, robust (got 'compact,fast')");
  EXPECT_EQ(refusal("shadow.cashing", "1"),
            "here: unknown setting 'shadow.cashing' (see 'twintrace render --list-settings')");
}

TEST(Settings, ConfigSetRefusesThroughTheRegistry) {
  Config c;
  EXPECT_THROW(c.set("offset.method", "magic"), InputError);
  EXPECT_EQ(c.str("offset.method"), "pbrt");  // unchanged after a refusal
  c.set("offset.method", "ulp");
  EXPECT_EQ(c.str("offset.method"), "ulp");
  EXPECT_FALSE(c.isDefault("offset.method"));
}

TEST(Settings, AssignTakesWhatSetTakes) {
  // Config::assign is --set's path (app/cli.cpp applySet, fuzzed by tests/fuzz/fuzz_config_set).
  Config c;
  EXPECT_TRUE(c.assign("offset.method=ulp"));
  EXPECT_EQ(c.str("offset.method"), "ulp");
  EXPECT_TRUE(c.assign("system.name=a=b"));  // the first '=' splits: the value keeps the rest
  EXPECT_EQ(c.str("system.name"), "a=b");
  EXPECT_FALSE(c.assign("offset.method"));  // no '=': nothing set, the CLI calls it usage
  EXPECT_FALSE(c.assign("=ulp"));
  EXPECT_EQ(c.str("offset.method"), "ulp");
  try {
    c.assign("octree.depth=17", "--set");
    ADD_FAILURE() << "octree.depth=17 accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--set: 'octree.depth' must be an integer in [1, 16] (got '17')");
  }
  EXPECT_THROW(c.assign("shadow.cashing=1"), InputError);
  EXPECT_TRUE(c.isDefault("octree.depth"));
}

TEST(Settings, TargetsNameTheStructure) {
  EXPECT_EQ(targetName(findBackend("thesis"), Structure::None), "thesis (flat)");
  EXPECT_EQ(targetName(findBackend("thesis"), Structure::Octree), "thesis (octree)");
  EXPECT_EQ(targetName(findBackend("embree-native"), Structure::Bvh), "embree-native");
  EXPECT_EQ(describeAppliesTo(*findSetting("octree.depth")), "thesis (octree)");
  EXPECT_EQ(describeAppliesTo(*findSetting("embree.quality")), "embree, embree-native");
  EXPECT_EQ(describeAppliesTo(*findSetting("primary.precompute")), "thesis");
  EXPECT_EQ(describeAppliesTo(*findSetting("shadow.use")), "every backend");
}

// An integer given in another spelling is stored as digits, so the text and the typed field agree
// (the fuzzer's finding: "1e3" was kept as text while the field held 1000).
TEST(Settings, AnIntegerInAnotherSpellingIsStoredAsDigits) {
  Config c;
  c.set("resolution.width", "1e3");
  EXPECT_EQ(c.str("resolution.width"), "1000");
  EXPECT_EQ(c.options().render.width, 1000);
  c.set("resolution.width", "320.0");
  EXPECT_TRUE(c.isDefault("resolution.width"));
  c.set("sampling.threshold", "2.5e-1");
  EXPECT_EQ(c.str("sampling.threshold"), "2.5e-1");  // a float keeps its text
}

// Every setting lands in its typed field when it is set (the registry's bindings).
TEST(Settings, EverySetValueReachesItsTypedField) {
  Config c;
  c.set("resolution.width", "640");
  c.set("shadow.caching", "1");
  c.set("shadow.cachesize", "5");
  c.set("hierarchy.type", "octree");
  c.set("octree.depth", "6");
  c.set("embree.quality", "high");
  c.set("embree.flags", "robust");
  c.set("embree.packet", "8");
  c.set("projectionextents.binned", "auto");
  c.set("offset.method", "ulp");
  c.set("sampling.type", "1");
  c.set("sampling.threshold", "0.25");
  c.set("misc.doloop", "1");
  c.set("backend.name", "embree");
  const Options& o = c.options();
  EXPECT_EQ(o.render.width, 640);
  EXPECT_EQ(o.render.shadowCache(), 5);
  EXPECT_EQ(o.structure.type, Structure::Octree);
  EXPECT_EQ(o.structure.octreeDepth, 6);
  EXPECT_EQ(o.embree.quality, EmbreeQuality::High);
  EXPECT_TRUE(o.embree.robust);
  EXPECT_FALSE(o.embree.compact);
  EXPECT_EQ(o.embree.packet, 8);
  EXPECT_EQ(o.frame.binned, BinnedExtents::Auto);
  EXPECT_EQ(o.render.offset, OffsetMethod::IntegerUlp);
  EXPECT_TRUE(o.render.sampling.adaptive);
  EXPECT_FLOAT_EQ(o.render.sampling.threshold, 0.25f);
  EXPECT_TRUE(o.view.loop);
  EXPECT_EQ(o.backend, "embree");
  // Defaults land too, and every setting but the thesis's unread display ones has a field.
  const Options d = Config().options();
  EXPECT_EQ(d.render.width, 320);
  EXPECT_EQ(d.embree.packet, 16);
  EXPECT_TRUE(d.frame.cone);
  for (const Setting& s : settingsRegistry()) {
    EXPECT_TRUE(s.kind == SettingKind::Thesis || bool(s.store)) << s.key;
  }
}

TEST(Settings, ExplainNotesWhatDoesNotApplyFromTheRegistry) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/scene1.xml");
  Config c;
  c.set("backend.name", "embree");
  c.set("hierarchy.type", "bvh");
  c.set("octree.depth", "5");
  c.set("embree.quality", "high");
  const auto notes = Pipeline(scene, c).analysis().notApplicable;
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0], "hierarchy.type=bvh: applies to thesis, not to embree");
  EXPECT_EQ(notes[1], "octree.depth=5: applies to thesis (octree), not to embree");
  Config bvh;
  bvh.set("hierarchy.type", "bvh");
  bvh.set("primary.precompute", "1");  // per-frame terms serve every hand-written structure
  EXPECT_TRUE(Pipeline(scene, bvh).analysis().notApplicable.empty());
}

TEST(Settings, ListSettingsPrintsEveryKeyWithItsValues) {
  const auto r = tt::testing::runTwintrace("render --list-settings");
  ASSERT_EQ(r.code, 0);
  for (const Setting& s : settingsRegistry()) EXPECT_NE(r.out.find(s.key), std::string::npos) << s.key;
  EXPECT_NE(r.out.find("none | scene | spheres | aabb | octree | bvh"), std::string::npos);
  EXPECT_NE(r.out.find("int [1, 16]"), std::string::npos);
}

// Every range and choice of the registry, as a class: each bound accepted (what --list-settings
// shows is what set() takes), one step past each refused; every choice accepted, a near miss
// refused. Generated from the registry, so a new setting is covered when it is declared.
TEST(SettingsClass, EveryBoundIsAcceptedAndOneStepPastRefused) {
  auto text = [](double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  int cases = 0;
  for (const Setting& s : settingsRegistry()) {
    Config c;
    const std::string& k = s.key;
    switch (s.type) {
      case SettingType::Bool:
        EXPECT_NO_THROW(c.set(k, "0")) << k;
        EXPECT_NO_THROW(c.set(k, "1")) << k;
        EXPECT_THROW(c.set(k, "2"), InputError) << k;
        break;
      case SettingType::Int:
        EXPECT_NO_THROW(c.set(k, text(s.lo))) << k << "=" << s.lo;
        EXPECT_NO_THROW(c.set(k, text(s.hi))) << k << "=" << s.hi;
        EXPECT_THROW(c.set(k, text(s.lo - 1)), InputError) << k << "=" << s.lo - 1;
        EXPECT_THROW(c.set(k, text(s.hi + 1)), InputError) << k << "=" << s.hi + 1;
        EXPECT_THROW(c.set(k, text(s.lo + 0.5)), InputError) << k << ": not an integer";
        break;
      case SettingType::Float:
        EXPECT_NO_THROW(c.set(k, text(s.lo))) << k << "=" << s.lo;
        EXPECT_NO_THROW(c.set(k, text(s.hi))) << k << "=" << s.hi;
        EXPECT_THROW(c.set(k, text(std::nextafter(s.lo, -1e300))), InputError) << k;
        EXPECT_THROW(c.set(k, text(std::nextafter(s.hi, 1e300))), InputError) << k;
        EXPECT_THROW(c.set(k, "nan"), InputError) << k;
        break;
      case SettingType::Choice:
      case SettingType::List:
        for (const std::string& choice : s.choices) EXPECT_NO_THROW(c.set(k, choice)) << k << "=" << choice;
        EXPECT_THROW(c.set(k, s.choices.front() + "x"), InputError) << k;
        break;
      case SettingType::Text:
        EXPECT_NO_THROW(c.set(k, s.defaultValue)) << k;
        break;
    }
    // The default itself is a value of the setting.
    EXPECT_NO_THROW(checkSetting(k, s.defaultValue, "default")) << k;
    ++cases;
  }
  EXPECT_EQ(cases, int(settingsRegistry().size()));
}
