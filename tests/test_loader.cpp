// Scene and config loaders: the thesis's own files load unchanged, bad input names file:line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/config.h"
#include "scene/loader.h"
#include "scene/materials.h"
#include "support.h"

namespace tt {
namespace {

std::string dataPath(const std::string& rel) {
  return std::string(TT_SOURCE_DIR) + "/tests/data/" + rel;
}

std::string scenePath(const std::string& name) {
  return std::string(TT_SOURCE_DIR) + "/scenes/" + name;
}

struct Collector {
  std::vector<std::string> messages;
  WarningSink sink() {
    return [this](const std::string& m) { messages.push_back(m); };
  }
};

// The message of the InputError that loading `rel` throws, or "(no error)".
std::string sceneError(const std::string& rel) {
  Collector warnings;
  try {
    loadScene(dataPath(rel), warnings.sink());
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string configError(const std::string& rel) {
  Collector warnings;
  Config config;
  try {
    loadConfig(dataPath(rel), config, warnings.sink());
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

#define EXPECT_HAS(text, part) EXPECT_TRUE(has(text, part)) << "message: " << (text)

// ---------------------------------------------------------------------------------------------
// The thesis §7.2 files

TEST(Loader, ThesisSceneLoadsWithoutWarnings) {
  Collector warnings;
  const Scene s = loadScene(scenePath("thesis_example.xml"), warnings.sink());
  EXPECT_TRUE(warnings.messages.empty()) << warnings.messages.front();
  EXPECT_EQ(s.camera.eye, vec3(0, 130, -300));
  EXPECT_EQ(s.camera.target, vec3(0, 0, 0));
  EXPECT_EQ(s.camera.up, vec3(0, 1, 1));
  EXPECT_FLOAT_EQ(s.camera.nearPlane, 1.0f);
  EXPECT_FLOAT_EQ(s.camera.farPlane, 2000.0f);
  EXPECT_FLOAT_EQ(s.camera.fovDegrees, 60.0f);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].position, vec3(0, 200, -200));
  EXPECT_EQ(s.lights[0].diffuse, Color(0.3f));
  EXPECT_EQ(s.lights[0].specular, Color(0.8f));
  EXPECT_FLOAT_EQ(s.lights[0].attConstant, 1.0f);
  EXPECT_FLOAT_EQ(s.lights[0].range, 1000.0f);
  EXPECT_TRUE(s.spheres.empty());
  ASSERT_EQ(s.planes.size(), 1u);
  EXPECT_EQ(s.planes[0].point, vec3(0, -10, 0));
  EXPECT_EQ(s.planes[0].normal, vec3(0, 1, 0));
  EXPECT_EQ(s.materials.at(s.planes[0].material).name, "gold");
  EXPECT_EQ(s.path, scenePath("thesis_example.xml"));
}

TEST(Loader, ThesisConfigLoadsWithoutWarnings) {
  Collector warnings;
  Config config;
  loadConfig(scenePath("thesis_example_config.xml"), config, warnings.sink());
  EXPECT_TRUE(warnings.messages.empty()) << warnings.messages.front();
  EXPECT_EQ(config.options().render.width, 400);
  EXPECT_EQ(config.options().render.height, 300);
  EXPECT_EQ(config.str("system.name"), "Rayman Engine");
  EXPECT_EQ(config.str("path.data"), "data/");
  EXPECT_TRUE(config.options().render.sampling.adaptive);
  EXPECT_EQ(config.options().render.sampling.size, 4);
  EXPECT_EQ(std::stoi(config.str("sampling.numbers")), 3);
  EXPECT_TRUE(config.options().render.shadowCaching);
  EXPECT_FALSE(config.options().render.skipPixels);
  EXPECT_EQ(config.options().render.reflectionDepth, 1);
  EXPECT_TRUE(config.options().frame.extents);
  EXPECT_EQ(config.str("scene.name"), scenePath("thesis_example.xml"));
  EXPECT_EQ(config.path, scenePath("thesis_example_config.xml"));
  // The scene it names loads too.
  EXPECT_EQ(loadScene(config.str("scene.name"), warnings.sink()).planes.size(), 1u);
}

TEST(Loader, IsConfigFile) {
  EXPECT_TRUE(isConfigFile(scenePath("thesis_example_config.xml")));
  EXPECT_TRUE(isConfigFile(dataPath("good/config_unknown.xml")));
  EXPECT_FALSE(isConfigFile(scenePath("thesis_example.xml")));
  EXPECT_FALSE(isConfigFile(dataPath("bad/bad_malformed.xml")));
  EXPECT_FALSE(isConfigFile(dataPath("no_such_file.xml")));
}

TEST(Loader, ConfigSceneNameRelativeToConfigFolder) {
  Config config;
  parseConfig("<rayman><system><scene name=\"../x/s.xml\"/></system></rayman>",
              "/a/b/c.xml", config);
  EXPECT_EQ(config.str("scene.name"), "/a/x/s.xml");
  parseConfig("<rayman><system><scene name=\"/abs/s.xml\"/></system></rayman>",
              "/a/b/c.xml", config);
  EXPECT_EQ(config.str("scene.name"), "/abs/s.xml");
  parseConfig("<rayman><system><scene name=\"s.xml\"/></system></rayman>", "c.xml", config);
  EXPECT_EQ(config.str("scene.name"), "s.xml");
}

// ---------------------------------------------------------------------------------------------
// Good scenes

TEST(Materials, BuiltinTable) {
  const std::optional<Material> gold = findBuiltinMaterial("gold");
  ASSERT_TRUE(gold);
  EXPECT_EQ(gold->ambient, Color(0.24725f, 0.1995f, 0.0745f));
  EXPECT_EQ(gold->diffuse, Color(0.75164f, 0.60648f, 0.22648f));
  EXPECT_EQ(gold->specular, Color(0.628281f, 0.555802f, 0.366065f));
  EXPECT_FLOAT_EQ(gold->shininess, 0.4f * 128.0f);
  EXPECT_FLOAT_EQ(gold->reflection, 0.3f);
  EXPECT_FLOAT_EQ(findBuiltinMaterial("chrome")->reflection, 0.5f);
  EXPECT_FLOAT_EQ(findBuiltinMaterial("silver")->reflection, 0.4f);
  EXPECT_FLOAT_EQ(findBuiltinMaterial("copper")->reflection, 0.2f);
  EXPECT_FLOAT_EQ(findBuiltinMaterial("ruby")->reflection, 0.0f);
  EXPECT_FLOAT_EQ(findBuiltinMaterial("mirror")->reflection, 0.8f);
  EXPECT_FLOAT_EQ(findBuiltinMaterial("black_plastic")->shininess, 32.0f);
  for (const char* name : {"emerald", "jade", "obsidian", "pearl", "turquoise", "brass", "bronze",
                           "red", "green", "blue", "white", "yellow_rubber"})
    EXPECT_TRUE(findBuiltinMaterial(name)) << name;
  EXPECT_FALSE(findBuiltinMaterial("unobtanium"));
  for (const Material& m : builtinMaterials()) {
    EXPECT_GE(m.shininess, 0.0f) << m.name;
    EXPECT_GE(m.reflection, 0.0f) << m.name;
    EXPECT_LE(m.reflection, 1.0f) << m.name;
  }
}

TEST(Loader, Materials) {
  Collector warnings;
  const Scene s = loadScene(dataPath("good/materials.xml"), warnings.sink());
  EXPECT_TRUE(warnings.messages.empty());
  ASSERT_EQ(s.spheres.size(), 4u);
  ASSERT_EQ(s.materials.size(), 3u);  // glass, gold (once), default grey
  const Material& glass = s.materials[s.spheres[0].material];
  EXPECT_EQ(glass.name, "glass");
  EXPECT_EQ(glass.diffuse, Color(0.1f, 0.2f, 0.3f));
  EXPECT_FLOAT_EQ(glass.shininess, 64.0f);
  EXPECT_FLOAT_EQ(glass.reflection, 0.25f);
  EXPECT_EQ(s.materials[s.spheres[1].material].name, "gold");
  EXPECT_EQ(s.spheres[1].material, s.spheres[2].material);
  EXPECT_FALSE(s.spheres[2].castShadow);
  EXPECT_TRUE(s.spheres[2].receiveShadow);
  EXPECT_TRUE(s.spheres[1].castShadow);
  const Material& grey = s.materials[s.spheres[3].material];
  EXPECT_EQ(grey.diffuse.r, grey.diffuse.g);
  EXPECT_GT(grey.diffuse.r, 0.0f);
  EXPECT_EQ(s.spheres[3].line, 13);
}

TEST(Loader, Groups) {
  Collector warnings;
  const Scene s = loadScene(dataPath("good/groups.xml"), warnings.sink());
  EXPECT_TRUE(warnings.messages.empty());
  ASSERT_EQ(s.spheres.size(), 6u);
  for (uint32_t i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(s.spheres[i].center.x, float(i));
  ASSERT_EQ(s.groups.size(), 4u);
  ASSERT_EQ(s.rootGroups, (std::vector<uint32_t>{0, 3}));
  EXPECT_EQ(s.groups[0].bound, BoundKind::Aabb);
  EXPECT_EQ(s.groups[0].spheres, (std::vector<uint32_t>{1}));
  EXPECT_EQ(s.groups[0].groups, (std::vector<uint32_t>{1, 2}));
  EXPECT_EQ(s.groups[1].bound, BoundKind::Sphere);  // the default
  EXPECT_EQ(s.groups[1].spheres, (std::vector<uint32_t>{2, 3}));
  EXPECT_TRUE(s.groups[1].groups.empty());
  EXPECT_EQ(s.groups[2].spheres, (std::vector<uint32_t>{4}));
  EXPECT_EQ(s.groups[3].spheres, (std::vector<uint32_t>{5}));
  EXPECT_EQ(s.groups[3].line, 16);
}

TEST(Loader, PlanesAbcAndXyzNormals) {
  Collector warnings;
  const Scene s = loadScene(dataPath("good/planes.xml"), warnings.sink());
  EXPECT_TRUE(warnings.messages.empty());
  ASSERT_EQ(s.planes.size(), 3u);
  EXPECT_EQ(s.planes[0].normal, vec3(0, 1, 0));
  EXPECT_EQ(s.materials[s.planes[0].material].name, "silver");
  EXPECT_EQ(s.planes[1].normal, vec3(0, 0, -1));
  EXPECT_FALSE(s.planes[1].castShadow);
  EXPECT_FALSE(s.planes[1].receiveShadow);
  EXPECT_NEAR(s.planes[2].normal.x, std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(s.planes[2].normal.y, std::sqrt(0.5f), 1e-6f);
  EXPECT_TRUE(s.planes[2].castShadow);
  EXPECT_EQ(s.objectCount(), 3u);
}

TEST(Loader, UnknownElementsAndAttributesWarn) {
  Collector warnings;
  const Scene s = loadScene(dataPath("good/warnings.xml"), warnings.sink());
  EXPECT_EQ(s.spheres.size(), 1u);
  EXPECT_EQ(s.lights.size(), 1u);
  ASSERT_EQ(warnings.messages.size(), 4u);
  EXPECT_HAS(warnings.messages[0], "warnings.xml:3: unknown attribute 'w' in <eye>");
  EXPECT_HAS(warnings.messages[1], "warnings.xml:5: unknown element <cone> in <scene>");
  EXPECT_HAS(warnings.messages[2], "warnings.xml:6: unknown attribute 'colour' in <sphere>");
  EXPECT_HAS(warnings.messages[3], "warnings.xml:7: unknown element <flicker> in <light>");
}

TEST(Loader, ConfigUnknownSettingsWarn) {
  Collector warnings;
  Config config;
  loadConfig(dataPath("good/config_unknown.xml"), config, warnings.sink());
  EXPECT_EQ(config.options().render.width, 64);
  EXPECT_FALSE(config.options().render.shadows);
  ASSERT_EQ(warnings.messages.size(), 3u);
  EXPECT_HAS(warnings.messages[0],
             "config_unknown.xml:3: unknown setting 'resolution.depth' ignored");
  EXPECT_HAS(warnings.messages[1], "config_unknown.xml:6: unknown element <frobnicate> in <raytracer>");
  EXPECT_HAS(warnings.messages[2], "config_unknown.xml:9: unknown element <display> in <config>");
}

TEST(Loader, DefaultSinkAcceptsMessages) {
  // Prints "warning: ..." to stderr; must not throw.
  ::testing::internal::CaptureStderr();
  defaultWarningSink("x.xml:1: test");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "warning: x.xml:1: test\n");
}

// ---------------------------------------------------------------------------------------------
// Bad scenes: file name, line and element in every message

TEST(BadScene, MissingFile) {
  const std::string m = sceneError("bad/no_such_file.xml");
  EXPECT_HAS(m, "no_such_file.xml: cannot open");
}

TEST(BadScene, MalformedXml) {
  const std::string m = sceneError("bad/bad_malformed.xml");
  EXPECT_HAS(m, "bad_malformed.xml:6: malformed XML");
}

TEST(BadScene, WrongRoot) {
  EXPECT_HAS(sceneError("bad/bad_root.xml"), "bad_root.xml:1: <world>: root element must be <scene>");
}

TEST(BadScene, MissingAttribute) {
  EXPECT_HAS(sceneError("bad/bad_missing_attr.xml"),
             "bad_missing_attr.xml:3: <eye>: missing attribute 'z'");
}

TEST(BadScene, MissingChild) {
  EXPECT_HAS(sceneError("bad/bad_missing_radius.xml"),
             "bad_missing_radius.xml:5: <sphere>: missing <radius>");
}

TEST(BadScene, NotANumber) {
  EXPECT_HAS(sceneError("bad/bad_not_number.xml"),
             "bad_not_number.xml:5: <radius>: attribute 'value' is not a number (got 'big')");
}

TEST(BadScene, NaN) {
  EXPECT_HAS(sceneError("bad/bad_nan.xml"),
             "bad_nan.xml:5: <position>: attribute 'x' must be a finite number (got 'nan')");
}

TEST(BadScene, Inf) {
  EXPECT_HAS(sceneError("bad/bad_inf.xml"),
             "bad_inf.xml:5: <fov>: attribute 'value' must be a finite number (got 'inf')");
}

TEST(BadScene, Radius) {
  EXPECT_HAS(sceneError("bad/bad_radius.xml"),
             "bad_radius.xml:5: <radius>: radius must be > 0 (got -1)");
}

TEST(BadScene, ZeroNormal) {
  EXPECT_HAS(sceneError("bad/bad_zero_normal.xml"),
             "bad_zero_normal.xml:5: <normal>: normal must not be zero");
}

TEST(BadScene, EyeEqualsTarget) {
  EXPECT_HAS(sceneError("bad/bad_eye_target.xml"),
             "bad_eye_target.xml:2: <camera>: eye and target must differ");
}

TEST(BadScene, UpParallelToView) {
  EXPECT_HAS(sceneError("bad/bad_up_parallel.xml"),
             "bad_up_parallel.xml:2: <camera>: up must not be parallel to the view direction");
}

TEST(BadScene, Fov) {
  EXPECT_HAS(sceneError("bad/bad_fov.xml"), "bad_fov.xml:5: <fov>: fov must be in (0, 180)");
}

TEST(BadScene, Near) {
  EXPECT_HAS(sceneError("bad/bad_near.xml"), "bad_near.xml:5: <plane>: near must be > 0 (got 0)");
}

TEST(BadScene, FarNotBeyondNear) {
  EXPECT_HAS(sceneError("bad/bad_far.xml"), "bad_far.xml:5: <plane>: far must be > near");
}

TEST(BadScene, NegativeColour) {
  EXPECT_HAS(sceneError("bad/bad_colour.xml"),
             "bad_colour.xml:5: <background>: colour component 'g' must be >= 0 (got -0.5)");
}

TEST(BadScene, NegativeAttenuation) {
  EXPECT_HAS(sceneError("bad/bad_attenuation_negative.xml"),
             "bad_attenuation_negative.xml:7: <attenuation>: attenuation terms must be >= 0");
}

TEST(BadScene, ZeroAttenuation) {
  EXPECT_HAS(sceneError("bad/bad_attenuation_zero.xml"),
             "bad_attenuation_zero.xml:7: <attenuation>: attenuation terms must not all be zero");
}

TEST(BadScene, Range) {
  EXPECT_HAS(sceneError("bad/bad_range.xml"), "bad_range.xml:7: <range>: range must be > 0 (got 0)");
}

TEST(BadScene, Reflection) {
  EXPECT_HAS(sceneError("bad/bad_reflection.xml"),
             "bad_reflection.xml:6: <reflection>: reflection must be in [0, 1] (got 1.5)");
}

TEST(BadScene, Shininess) {
  EXPECT_HAS(sceneError("bad/bad_shininess.xml"),
             "bad_shininess.xml:6: <shininess>: shininess must be >= 0 (got -1)");
}

TEST(BadScene, UnknownBound) {
  EXPECT_HAS(sceneError("bad/bad_bound.xml"),
             "bad_bound.xml:5: <group>: bound must be 'sphere' or 'aabb' (got 'box')");
}

TEST(BadScene, MissingCamera) {
  EXPECT_HAS(sceneError("bad/bad_no_camera.xml"), "bad_no_camera.xml:1: <scene>: missing <camera>");
}

TEST(BadScene, UnknownMaterial) {
  EXPECT_HAS(sceneError("bad/bad_unknown_material.xml"),
             "bad_unknown_material.xml:5: <material>: unknown material 'unobtanium'");
}

TEST(BadScene, MaterialDefinedAfterUse) {
  EXPECT_HAS(sceneError("bad/bad_material_later.xml"),
             "bad_material_later.xml:5: <material>: unknown material 'late'");
}

TEST(BadScene, DuplicateCamera) {
  const std::string xml =
      "<scene>\n<camera><eye x='0' y='0' z='-1'/><target x='0' y='0' z='0'/></camera>\n"
      "<camera><eye x='0' y='0' z='-1'/><target x='0' y='0' z='0'/></camera>\n</scene>";
  try {
    parseScene(xml, "dup.xml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "dup.xml:3: <camera>: only one <camera> allowed");
  }
}

TEST(BadScene, TooManySpheres) {
  // The limit is checked on the raw text, before the document is built.
  std::string xml = "<scene>\n";
  xml.reserve(2000001 * 10 + 32);
  for (int i = 0; i < 2000001; ++i) xml += "<sphere/>\n";
  xml += "</scene>\n";
  try {
    parseScene(xml, "big.xml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()),
               "big.xml:2000002: <sphere>: too many spheres (the limit is 2000000)");
  }
}

TEST(BadScene, SphereLimitIgnoresOtherTags) {
  // "<spheres>" or "<sphereX>" are not spheres: they only warn.
  Collector warnings;
  parseScene("<scene><camera><eye x='0' y='0' z='-1'/><target x='0' y='0' z='0'/></camera>"
             "<spheres/></scene>", "s.xml", warnings.sink());
  EXPECT_EQ(warnings.messages.size(), 1u);
}

// ---------------------------------------------------------------------------------------------
// Bad configs

TEST(BadConfig, MissingFile) {
  EXPECT_HAS(configError("bad/no_such_config.xml"), "no_such_config.xml: cannot open");
}

TEST(BadConfig, WrongRoot) {
  EXPECT_HAS(configError("bad/bad_config_root.xml"),
             "bad_config_root.xml:1: <settings>: root element must be <rayman> or <config>");
}

TEST(BadConfig, WidthZero) {
  EXPECT_HAS(configError("bad/bad_config_width.xml"),
             "bad_config_width.xml:3: <resolution>: 'resolution.width' must be an integer in "
             "[1, 16384] (got '0')");
}

TEST(BadConfig, HeightTooLarge) {
  EXPECT_HAS(configError("bad/bad_config_height.xml"),
             "bad_config_height.xml:3: <resolution>: 'resolution.height' must be an integer in "
             "[1, 16384] (got '20000')");
}

TEST(BadConfig, WidthNotInteger) {
  EXPECT_HAS(configError("bad/bad_config_fraction.xml"),
             "bad_config_fraction.xml:3: <resolution>: 'resolution.width' must be an integer");
}

TEST(BadConfig, ReflectionDepth) {
  EXPECT_HAS(configError("bad/bad_config_depth.xml"),
             "bad_config_depth.xml:4: <reflection>: 'reflection.depth' must be an integer in "
             "[0, 64] (got '65')");
}

TEST(BadConfig, NegativeThreads) {
  EXPECT_HAS(configError("bad/bad_config_threads.xml"),
             "bad_config_threads.xml:3: <threads>: 'threads.value' must be an integer in [0,");
}

TEST(BadConfig, NotANumber) {
  EXPECT_HAS(configError("bad/bad_config_number.xml"),
             "bad_config_number.xml:3: <shadow>: 'shadow.caching' needs 0 or 1 (got 'yes')");
}

// ---------------------------------------------------------------------------------------------
// Config::set

TEST(ConfigSet, UnknownKeyIsAnError) {
  Config config;
  try {
    config.set("shadow.cashing", "1", "cli");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "cli: unknown setting 'shadow.cashing'");
  }
  EXPECT_FALSE(config.has("shadow.cashing"));
}

TEST(ConfigSet, NotANumberIsAnError) {
  Config config;
  EXPECT_THROW(config.set("resolution.width", "wide"), InputError);
  EXPECT_THROW(config.set("sampling.threshold", "nan"), InputError);
  config.set("resolution.width", "640");
  EXPECT_EQ(config.options().render.width, 640);
  config.set("backend.name", "embree");  // a text key takes any text
  EXPECT_EQ(config.str("backend.name"), "embree");
}

}  // namespace
}  // namespace tt

// ---------------------------------------------------------------------------------------------
// One read, one parse: loadSceneOrConfig

namespace tt {
namespace {

// A temporary folder (tests/support.h) that writes small files.
struct TempFolder : tt::testing::TempDir {
  TempFolder() : TempDir("loader") {}
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream((*this) / name) << text;
    return (*this) / name;
  }
};

const char* kTinyScene =
    "<scene><camera><eye x='0' y='0' z='-5'/><target x='0' y='0' z='0'/></camera>"
    "<sphere><position x='0' y='0' z='0'/><radius value='1'/></sphere></scene>\n";

// Bytes this process has read through read(2) and its kin so far (/proc/self/io's rchar).
static unsigned long long bytesRead() {
  std::ifstream io("/proc/self/io");
  std::string key;
  unsigned long long value = 0;
  while (io >> key >> value)
    if (key == "rchar:") return value;
  ADD_FAILURE() << "/proc/self/io has no rchar";
  return 0;
}

TEST(LoadInput, OversizedFileIsRefusedBeforeAnyRead) {
  // A sparse 8 GiB file: reading it (as isConfigFile once did) would take minutes or fail to
  // allocate; the size limit refuses it at once, before a byte is read or parsed. The process's
  // own read count says so (no clock: a loaded machine cannot make this fail).
  TempFolder dir;
  const std::string big = dir.write("huge.xml", "");
  std::filesystem::resize_file(big, std::uintmax_t(8) << 30);
  const unsigned long long before = bytesRead();
  EXPECT_FALSE(isConfigFile(big));
  try {
    loadSceneOrConfig(big);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "huge.xml: file too large (8192 MiB; the limit is 512 MiB)");
  }
  EXPECT_THROW(loadScene(big), InputError);
  EXPECT_LT(bytesRead() - before, 64u * 1024u);  // a few small reads at most, never the file
}

TEST(LoadInput, SphereLimitBeforeTheParse) {
  TempFolder dir;
  std::string xml = "<scene>\n";
  for (int i = 0; i < 2000001; ++i) xml += "<sphere/>\n";
  const std::string path = dir.write("many.xml", xml + "</scene>\n");
  try {
    loadSceneOrConfig(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "many.xml:2000002: <sphere>: too many spheres");
  }
}

TEST(LoadInput, SceneFileGivesTheDefaultConfig) {
  TempFolder dir;
  const std::string path = dir.write("s.xml", std::string(kTinyScene) + "<!-- trailing -->");
  Collector warnings;
  const SceneInput in = loadSceneOrConfig(path, warnings.sink());
  EXPECT_FALSE(in.isConfig);
  EXPECT_EQ(in.scene.spheres.size(), 1u);
  EXPECT_EQ(in.scene.path, path);
  EXPECT_TRUE(in.config.path.empty());
  EXPECT_EQ(in.config.values(), Config().values());
  EXPECT_TRUE(warnings.messages.empty());
}

TEST(LoadInput, ConfigFileLoadsItsSceneAndWarnsOnce) {
  TempFolder dir;
  dir.write("s.xml", kTinyScene);
  const std::string path = dir.write(
      "c.xml", "<?xml version='1.0'?>\n<!-- a config -->\n<rayman><system><scene name='s.xml'/>"
               "<resolution width='64' height='48'/></system><mystery/></rayman>\n");
  EXPECT_TRUE(isConfigFile(path));
  Collector warnings;
  const SceneInput in = loadSceneOrConfig(path, warnings.sink());
  EXPECT_TRUE(in.isConfig);
  EXPECT_EQ(in.config.path, path);
  EXPECT_EQ(in.config.options().render.width, 64);
  EXPECT_EQ(in.scene.spheres.size(), 1u);
  EXPECT_EQ(in.scene.path, (dir.path() / "s.xml").lexically_normal().string());
  ASSERT_EQ(warnings.messages.size(), 1u);  // the unknown <mystery>, once
  EXPECT_HAS(warnings.messages[0], "c.xml:3: unknown element <mystery>");
}

TEST(LoadInput, ErrorsNameTheFile) {
  TempFolder dir;
  auto error = [](const std::string& path) -> std::string {
    try {
      loadSceneOrConfig(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_HAS(error(dir.write("w.xml", "<foo/>")), "w.xml:1: <foo>: root element must be <scene>, <rayman> or <config>");
  EXPECT_HAS(error(dir.write("n.xml", "<rayman><system/></rayman>")), "n.xml: the config names no <scene name=...>");
  EXPECT_HAS(error(dir.write("m.xml", "<config><system>")), "m.xml:1: malformed XML");
  EXPECT_HAS(error((dir.path() / "none.xml").string()), "none.xml: cannot open");
  EXPECT_TRUE(isConfigFile(dir.write("bom.xml", "\xEF\xBB\xBF<config/>")));
  EXPECT_FALSE(isConfigFile(dir.write("comment.xml", "<!-- <config> -->\n<scene/>")));
}

}  // namespace
}  // namespace tt

// ---------------------------------------------------------------------------------------------
// Boundary values of every loader limit (issue 14): 0, the smallest positive float, the limit
// itself and one past it, on each side a limit has. Radius: tests/test_mutants.cpp.

namespace tt {
namespace {

constexpr float kTiny = std::numeric_limits<float>::denorm_min();  // 1.4e-45
constexpr float kFloatMax = std::numeric_limits<float>::max();

// Nine significant digits: the float comes back exactly from the text.
std::string f9(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", double(v));
  return b;
}

// A scene with the camera's <fov> and <plane near far> and one light, a material and a sphere,
// each part replaceable.
struct Parts {
  std::string fov = "60", near = "1", far = "1000", shininess = "10", reflection = "0.5";
  std::string attenuation = "constant='1' linear='0' quadric='0'", range = "1000", x = "0";
};

std::string sceneXml(const Parts& p) {
  return "<scene><camera><eye x='0' y='0' z='-10'/><target x='0' y='0' z='0'/><up x='0' y='1' "
         "z='0'/>"
         "<plane near='" +
         p.near + "' far='" + p.far + "'/><fov value='" + p.fov +
         "'/></camera>"
         "<material name='m'><shininess value='" +
         p.shininess + "'/><reflection value='" + p.reflection +
         "'/></material>"
         "<light><position x='0' y='5' z='-5'/><attenuation " +
         p.attenuation + "/><range value='" + p.range +
         "'/></light>"
         "<sphere><position x='" +
         p.x +
         "' y='0' z='0'/><radius value='1'/><material name='m'/></sphere>"
         "</scene>";
}

// "" when the scene loads, else the InputError's message.
std::string refusal(const Parts& p) {
  Collector warnings;
  try {
    parseScene(sceneXml(p), "b.xml", warnings.sink());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

template <class Set>
void expectLimits(const char* what, Set set, std::initializer_list<std::string> good,
                  std::initializer_list<std::string> bad, const std::string& message) {
  for (const std::string& v : good) {
    Parts p;
    set(p, v);
    EXPECT_EQ(refusal(p), "") << what << " = " << v;
  }
  for (const std::string& v : bad) {
    Parts p;
    set(p, v);
    EXPECT_HAS(refusal(p), message) << what << " = " << v;
  }
}

}  // namespace

TEST(LoaderLimits, TheBaseSceneLoads) {
  EXPECT_EQ(refusal(Parts{}), "");
}

TEST(LoaderLimits, FovIsOpenAtZeroAnd180) {
  expectLimits(
      "fov", [](Parts& p, const std::string& v) { p.fov = v; },
      {f9(kTiny), "90", f9(std::nextafter(180.0f, 0.0f))},
      {"0", "-0", f9(-kTiny), "180", f9(std::nextafter(180.0f, 360.0f))},
      "fov must be in (0, 180) degrees");
}

TEST(LoaderLimits, NearIsAboveZeroAndFarAboveNear) {
  expectLimits(
      "near", [](Parts& p, const std::string& v) { p.near = v; }, {f9(kTiny), "1", "999.99994"},
      {"0", "-0", f9(-kTiny)}, "near must be > 0");
  // far: the limit is near itself (refused), one float past it loads.
  expectLimits(
      "far", [](Parts& p, const std::string& v) { p.far = v; },
      {f9(std::nextafter(1.0f, 2.0f)), f9(kFloatMax)}, {"1", f9(std::nextafter(1.0f, 0.0f)), "0"},
      "far must be > near");
}

TEST(LoaderLimits, ShininessFromZeroUp) {
  expectLimits(
      "shininess", [](Parts& p, const std::string& v) { p.shininess = v; },
      {"0", "-0", f9(kTiny), f9(kFloatMax)}, {f9(-kTiny), "-1"}, "shininess must be >= 0");
}

TEST(LoaderLimits, ReflectionInZeroToOne) {
  expectLimits(
      "reflection", [](Parts& p, const std::string& v) { p.reflection = v; },
      {"0", "-0", f9(kTiny), "1", f9(std::nextafter(1.0f, 0.0f))},
      {f9(-kTiny), f9(std::nextafter(1.0f, 2.0f)), "2"}, "reflection must be in [0, 1]");
}

TEST(LoaderLimits, RangeAboveZero) {
  expectLimits(
      "range", [](Parts& p, const std::string& v) { p.range = v; }, {f9(kTiny), "1", f9(kFloatMax)},
      {"0", "-0", f9(-kTiny)}, "range must be > 0");
}

TEST(LoaderLimits, AttenuationTermsFromZeroUpNotAllZero) {
  auto att = [](Parts& p, const std::string& v) { p.attenuation = v; };
  expectLimits("attenuation", att,
               {"constant='" + f9(kTiny) + "' linear='0' quadric='0'",
                "constant='0' linear='" + f9(kTiny) + "' quadric='0'",
                "constant='0' linear='0' quadric='" + f9(kTiny) + "'",
                "constant='-0' linear='-0' quadric='1'", "constant='" + f9(kFloatMax) + "'"},
               {"constant='" + f9(-kTiny) + "' linear='1'", "linear='" + f9(-kTiny) + "'",
                "quadric='" + f9(-kTiny) + "'"},
               "attenuation terms must be >= 0");
  expectLimits("attenuation", att, {}, {"constant='0' linear='0' quadric='0'", "constant='-0'"},
               "attenuation terms must not all be zero");
}

TEST(LoaderLimits, NumbersUpToTheLargestFloat) {
  // The limit is what a float holds: FLT_MAX, exactly or as printed with 9 digits (a little above
  // it as a double), and every double that rounds to it; refused from FLT_MAX + half an ulp
  // (2^128 - 2^103, which rounds to infinity) on.
  auto text = [](double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", v);
    return std::string(b);
  };
  const double overflow = std::ldexp(1.0, 128) - std::ldexp(1.0, 103);
  const std::string atMax = text(kFloatMax), lastBelow = text(std::nextafter(overflow, 0.0));
  expectLimits(
      "position x", [](Parts& p, const std::string& v) { p.x = v; },
      {"0", "-0", f9(kTiny), f9(-kTiny), atMax, "-" + atMax, f9(kFloatMax), "-" + f9(kFloatMax),
       lastBelow, "-" + lastBelow},
      {text(overflow), "-" + text(overflow), "3.5e38", "1e39"}, "must be a finite number");
  Parts p;
  p.x = lastBelow;
  EXPECT_EQ(parseScene(sceneXml(p), "b.xml").spheres.at(0).center.x, kFloatMax);
}

TEST(LoaderLimits, SphereCountUpToTheLimitItself) {
  // The count reads the raw text, so commented-out spheres count too: a cheap way to put exactly
  // the limit (2000000) and one past it in front of the check without building 2 M elements.
  auto withSpheres = [](int n) {
    std::string many;
    many.reserve(size_t(n) * 10);
    for (int i = 0; i < n; ++i) many += "<sphere/>\n";
    return "<scene>\n<!--\n" + many +
           "-->\n<camera><eye x='0' y='0' z='-1'/><target x='0' y='0' z='0'/>"
           "</camera></scene>\n";
  };
  Collector warnings;
  EXPECT_NO_THROW(parseScene(withSpheres(2000000), "limit.xml", warnings.sink()));
  try {
    parseScene(withSpheres(2000001), "past.xml", warnings.sink());
    ADD_FAILURE() << "one past the sphere limit loaded";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()),
               "past.xml:2000003: <sphere>: too many spheres (the limit is 2000000)");
  }
}

TEST(LoaderLimits, FileSizeOnePastTheLimit) {
  // 512 MiB + 1 byte (sparse): refused before a byte is read. The limit itself (512 MiB) is read
  // whole, so that side is left to the comment at readFile: a test would read 512 MiB.
  TempFolder dir;
  const std::string big = dir.write("past.xml", "");
  std::filesystem::resize_file(big, (std::uintmax_t(512) << 20) + 1);
  try {
    loadSceneOrConfig(big);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "past.xml: file too large (512 MiB; the limit is 512 MiB)");
  }
}

}  // namespace tt

namespace tt {

// ---------------------------------------------------------------------------------------------
// Required children, as a class: a scene with every element and every child of each, then each
// child left out in turn. Leaving out a required one is refused naming its parent's line; any
// other leaves a loadable scene (so the list below is the loader's whole contract both ways).

namespace {

// One element per line; a child's line starts with two spaces (its parent is the last line
// before it without them). Parents and children are closed on their own lines.
const std::vector<std::string> kFullScene = {
    "<scene>",
    "<camera>",
    "  <eye x=\"0\" y=\"1\" z=\"-10\"/>",
    "  <target x=\"0\" y=\"0\" z=\"0\"/>",
    "  <up x=\"0\" y=\"1\" z=\"0\"/>",
    "  <plane near=\"1\" far=\"1000\"/>",
    "  <fov value=\"60\"/>",
    "</camera>",
    "<background r=\"0.1\" g=\"0.1\" b=\"0.1\"/>",
    "<material name=\"mine\">",
    "  <ambient r=\"0.1\" g=\"0.1\" b=\"0.1\"/>",
    "  <diffuse r=\"0.5\" g=\"0.5\" b=\"0.5\"/>",
    "  <specular r=\"0.5\" g=\"0.5\" b=\"0.5\"/>",
    "  <shininess value=\"20\"/>",
    "  <reflection value=\"0.3\"/>",
    "</material>",
    "<light>",
    "  <position x=\"0\" y=\"10\" z=\"-10\"/>",
    "  <ambient r=\"0.1\" g=\"0.1\" b=\"0.1\"/>",
    "  <diffuse r=\"1\" g=\"1\" b=\"1\"/>",
    "  <specular r=\"1\" g=\"1\" b=\"1\"/>",
    "  <attenuation constant=\"1\" linear=\"0\" quadric=\"0\"/>",
    "  <range value=\"100\"/>",
    "</light>",
    "<sphere>",
    "  <position x=\"0\" y=\"0\" z=\"0\"/>",
    "  <radius value=\"1\"/>",
    "  <material name=\"mine\"/>",
    "  <shadow cast=\"1\" receive=\"1\"/>",
    "</sphere>",
    "<plane>",
    "  <position x=\"0\" y=\"-1\" z=\"0\"/>",
    "  <normal a=\"0\" b=\"1\" c=\"0\"/>",
    "  <material name=\"mine\"/>",
    "  <shadow cast=\"1\" receive=\"1\"/>",
    "</plane>",
    "</scene>",
};

// What the loader must refuse to go without: parent -> its required children.
const std::map<std::string, std::vector<std::string>> kRequired = {
    {"camera", {"eye", "target"}},
    {"light", {"position"}},
    {"sphere", {"position", "radius"}},
    {"plane", {"position", "normal"}},
};

std::string tagOf(const std::string& line) {
  const size_t open = line.find('<') + 1;
  return line.substr(open, line.find_first_of(" />", open) - open);
}

std::string without(size_t skip) {
  std::string xml;
  for (size_t i = 0; i < kFullScene.size(); ++i)
    if (i != skip) xml += kFullScene[i] + "\n";
  return xml;
}

}  // namespace

TEST(LoaderClass, EveryRequiredChildIsRequiredAndNoOtherIs) {
  Collector warnings;
  ASSERT_NO_THROW(parseScene(without(kFullScene.size()), "full.xml", warnings.sink()));
  std::string parent;
  int parentLine = 0, children = 0;
  for (size_t i = 0; i < kFullScene.size(); ++i) {
    const std::string& line = kFullScene[i];
    if (line.rfind("  ", 0) != 0) {
      parent = tagOf(line);
      parentLine = int(i) + 1;
      continue;
    }
    ++children;
    const std::string child = tagOf(line);
    const auto req = kRequired.find(parent);
    const bool required = req != kRequired.end() &&
                          std::find(req->second.begin(), req->second.end(), child) != req->second.end();
    const std::string what = "<" + parent + "> without <" + child + ">";
    if (required) {
      try {
        parseScene(without(i), "cut.xml", warnings.sink());
        ADD_FAILURE() << what << " loaded";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("cut.xml:" + std::to_string(parentLine)), std::string::npos)
            << what << ": " << e.what();
        EXPECT_NE(std::string(e.what()).find("<" + child + ">"), std::string::npos) << what << ": " << e.what();
      }
    } else {
      EXPECT_NO_THROW(parseScene(without(i), "cut.xml", warnings.sink())) << what;
    }
  }
  EXPECT_EQ(children, 24);
}

// Every attribute of a leaf child is required: each left out in turn is refused.
TEST(LoaderClass, EveryAttributeOfAPositionColourOrValueIsRequired) {
  Collector warnings;
  int cases = 0;
  for (size_t i = 0; i < kFullScene.size(); ++i) {
    const std::string& line = kFullScene[i];
    const std::string tag = tagOf(line);
    if (line.rfind("  ", 0) != 0 || tag == "shadow" || tag == "attenuation" || tag == "material" || tag == "plane")
      continue;  // optional attributes with defaults (shadow, attenuation, clip plane) or a name
    size_t at = line.find('"');
    while (at != std::string::npos) {
      const size_t nameStart = line.rfind(' ', at) + 1, close = line.find('"', at + 1);
      std::vector<std::string> doc = kFullScene;
      doc[i] = line.substr(0, nameStart - 1) + line.substr(close + 1);
      std::string xml;
      for (const std::string& l : doc) xml += l + "\n";
      EXPECT_THROW(parseScene(xml, "attr.xml", warnings.sink()), InputError) << doc[i];
      ++cases;
      at = line.find('"', close + 1);
    }
  }
  EXPECT_GE(cases, 40);
}

}  // namespace tt
