// tinyxml2 loaders for the scene and config files: one small function per element, dispatched
// on the element's name. Errors carry "file:line: <element>: message"; unknown elements and
// attributes are warnings with file:line, never silently dropped.
#include "util/memory.h"
#include "scene/loader.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "core/error.h"
#include "scene/materials.h"

namespace tt {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

void defaultWarningSink(const std::string& message) {
  std::cerr << "warning: " << message << '\n';
}

namespace {

constexpr size_t kMaxSpheres = 2000000;
constexpr double kParallelLimit = 1e-6;

// ---------------------------------------------------------------------------------------------
// Messages

struct Source {
  std::string file;
  const WarningSink& warn;
};

std::string where(const Source& src, const XMLElement* el) {
  return src.file + ":" + std::to_string(el->GetLineNum());
}

std::string tag(const XMLElement* el) { return std::string("<") + el->Name() + ">"; }

[[noreturn]] void fail(const Source& src, const XMLElement* el, const std::string& message) {
  throw InputError(where(src, el) + ": " + tag(el) + ": " + message);
}

void warnAt(const Source& src, const XMLElement* el, const std::string& message) {
  src.warn(where(src, el) + ": " + message);
}

void warnUnknownElement(const Source& src, const XMLElement* el, const XMLElement* parent) {
  warnAt(src, el, "unknown element " + tag(el) + " in " + tag(parent));
}

std::string shown(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

bool isOneOf(const char* name, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (std::strcmp(n, name) == 0) return true;
  return false;
}

// Warns about every attribute not in `names`.
void allowOnly(const Source& src, const XMLElement* el, std::initializer_list<const char*> names) {
  for (const XMLAttribute* a = el->FirstAttribute(); a; a = a->Next())
    if (!isOneOf(a->Name(), names))
      warnAt(src, el, "unknown attribute '" + std::string(a->Name()) + "' in " + tag(el));
}

// A leaf element: only the given attributes, no child elements.
void leaf(const Source& src, const XMLElement* el, std::initializer_list<const char*> names) {
  allowOnly(src, el, names);
  for (const XMLElement* c = el->FirstChildElement(); c; c = c->NextSiblingElement())
    warnUnknownElement(src, c, el);
}

// ---------------------------------------------------------------------------------------------
// Files and documents

// Scene and config files are read whole: refuse one too big to be a scene before reading it.
constexpr std::uintmax_t kMaxFileBytes = 512u << 20;

std::string readFile(const std::string& path) {
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path, ec)) throw InputError(path + ": cannot open");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxFileBytes)
    throw InputError(path + ": file too large (" + std::to_string(size >> 20) +
                     " MiB; the limit is " + std::to_string(kMaxFileBytes >> 20) + " MiB)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const XMLElement* parseRoot(XMLDocument& doc, const std::string& xml, const Source& src,
                            std::initializer_list<const char*> roots, const char* expected) {
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(src.file + ":" + std::to_string(std::max(1, doc.ErrorLineNum())) +
                     ": malformed XML: " + doc.ErrorStr());
  const XMLElement* root = doc.RootElement();
  if (!root) throw InputError(src.file + ":1: no root element, expected " + expected);
  if (!isOneOf(root->Name(), roots)) fail(src, root, std::string("root element must be ") + expected);
  for (const XMLElement* e = root->NextSiblingElement(); e; e = e->NextSiblingElement())
    warnAt(src, e, "unknown element " + tag(e) + " after the root element");
  return root;
}

// Rejects oversized scenes before tinyxml2 builds the document (about 850 bytes per sphere).
// Counts "<sphere" tags in the raw text, so a commented-out sphere counts too.
void checkSphereCount(const std::string& xml, const std::string& file) {
  size_t count = 0;
  for (size_t at = xml.find("<sphere"); at != std::string::npos; at = xml.find("<sphere", at + 1)) {
    const char next = at + 7 < xml.size() ? xml[at + 7] : '>';
    if (!std::strchr(" \t\r\n/>", next) || ++count <= kMaxSpheres) continue;
    const auto line = 1 + std::count(xml.begin(), xml.begin() + long(at), '\n');
    throw InputError(file + ":" + std::to_string(line) +
                     ": <sphere>: too many spheres (the limit is " + std::to_string(kMaxSpheres) + ")");
  }
}

// ---------------------------------------------------------------------------------------------
// Attributes

const char* text(const Source& src, const XMLElement* el, const char* name) {
  const char* value = el->Attribute(name);
  if (!value) fail(src, el, "missing attribute '" + std::string(name) + "'");
  return value;
}

float toNumber(const Source& src, const XMLElement* el, const char* name, const char* value) {
  char* end = nullptr;
  const double v = std::strtod(value, &end);
  while (end && std::isspace(static_cast<unsigned char>(*end))) ++end;
  const std::string quoted = "attribute '" + std::string(name) + "'";
  if (end == value || *end != '\0')
    fail(src, el, quoted + " is not a number (got '" + value + "')");
  // A float must hold it: refused from FLT_MAX + half an ulp (2^128 - 2^103) on, where rounding
  // to float gives infinity; FLT_MAX as printed ("3.40282347e+38", above it as a double) loads.
  if (!std::isfinite(v) || std::fabs(v) >= 0x1.ffffffp+127)
    fail(src, el, quoted + " must be a finite number (got '" + value + "')");
  return static_cast<float>(v);
}

float number(const Source& src, const XMLElement* el, const char* name) {
  return toNumber(src, el, name, text(src, el, name));
}

float number(const Source& src, const XMLElement* el, const char* name, float fallback) {
  const char* value = el->Attribute(name);
  return value ? toNumber(src, el, name, value) : fallback;
}

vec3 readXyz(const Source& src, const XMLElement* el) {
  leaf(src, el, {"x", "y", "z"});
  return {number(src, el, "x"), number(src, el, "y"), number(src, el, "z")};
}

// A position: the float, and the file's digits in double (Scene's exactPosition).
vec3 readPosition(const Source& src, const XMLElement* el, dvec3& exact) {
  const vec3 v = readXyz(src, el);
  const char* n[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) exact[i] = std::strtod(el->Attribute(n[i]), nullptr);
  return v;
}

Color readRgb(const Source& src, const XMLElement* el) {
  leaf(src, el, {"r", "g", "b"});
  const char* names[3] = {"r", "g", "b"};
  Color c{0.0f};
  for (int i = 0; i < 3; ++i) {
    c[i] = number(src, el, names[i]);
    if (c[i] < 0.0f)
      fail(src, el, "colour component '" + std::string(names[i]) + "' must be >= 0 (got " +
                        shown(c[i]) + ")");
  }
  return c;
}

float readValue(const Source& src, const XMLElement* el) {
  leaf(src, el, {"value"});
  return number(src, el, "value");
}

// <normal a= b= c=/> as in the thesis, or x= y= z=; returned unit length.
vec3 readNormal(const Source& src, const XMLElement* el) {
  leaf(src, el, {"a", "b", "c", "x", "y", "z"});
  const bool abc = el->Attribute("a") || el->Attribute("b") || el->Attribute("c");
  const bool xyz = el->Attribute("x") || el->Attribute("y") || el->Attribute("z");
  if (abc && xyz) fail(src, el, "give the normal as a/b/c or as x/y/z, not both");
  const char* n[3] = {abc ? "a" : "x", abc ? "b" : "y", abc ? "c" : "z"};
  const dvec3 d(number(src, el, n[0]), number(src, el, n[1]), number(src, el, n[2]));
  const double len = glm::length(d);
  if (len == 0.0) fail(src, el, "normal must not be zero");
  return vec3(d / len);
}

bool readFlag(const Source& src, const XMLElement* el, const char* name) {
  const float v = number(src, el, name, 1.0f);
  if (v != 0.0f && v != 1.0f)
    fail(src, el, "attribute '" + std::string(name) + "' must be 0 or 1 (got " + shown(v) + ")");
  return v != 0.0f;
}

// ---------------------------------------------------------------------------------------------
// Scene: dispatch

struct SceneCtx : Source {
  SceneCtx(const std::string& name, const WarningSink& sink) : Source{name, sink} {}
  Scene scene;
  std::map<std::string, uint32_t> defined;     // scene materials by name
  std::map<std::string, int> definedLine;      // where they were defined
  std::map<std::string, uint32_t> builtinUsed;  // built-ins already appended
  uint32_t defaultMaterial = UINT32_MAX;
  int cameraLine = 0;
};

template <class T>
using Handler = void (*)(SceneCtx&, const XMLElement*, T&);
template <class T>
using Handlers = std::initializer_list<std::pair<const char*, Handler<T>>>;

// Runs the handler named like each child; warns about the others. Returns the names handled.
template <class T>
std::vector<std::string> loadChildren(SceneCtx& ctx, const XMLElement* parent, T& target,
                                      Handlers<T> handlers) {
  std::vector<std::string> seen;
  for (const XMLElement* c = parent->FirstChildElement(); c; c = c->NextSiblingElement()) {
    Handler<T> handler = nullptr;
    for (const auto& [name, h] : handlers)
      if (std::strcmp(name, c->Name()) == 0) handler = h;
    if (!handler) {
      warnUnknownElement(ctx, c, parent);
      continue;
    }
    handler(ctx, c, target);
    seen.push_back(c->Name());
  }
  return seen;
}

void require(const Source& src, const XMLElement* el, const std::vector<std::string>& seen,
             const char* child) {
  for (const std::string& s : seen)
    if (s == child) return;
  fail(src, el, "missing <" + std::string(child) + ">");
}

bool contains(const std::vector<std::string>& seen, const char* child) {
  for (const std::string& s : seen)
    if (s == child) return true;
  return false;
}

// ---------------------------------------------------------------------------------------------
// Scene: materials

uint32_t addMaterial(Scene& scene, const Material& m) {
  scene.materials.push_back(m);
  return uint32_t(scene.materials.size() - 1);
}

uint32_t defaultMaterial(SceneCtx& ctx) {
  if (ctx.defaultMaterial == UINT32_MAX) {
    Material grey;
    grey.name = "default";
    grey.ambient = Color(0.1f);
    grey.diffuse = Color(0.6f);
    grey.specular = Color(0.3f);
    grey.shininess = 32.0f;
    ctx.defaultMaterial = addMaterial(ctx.scene, grey);
  }
  return ctx.defaultMaterial;
}

// <material name="..."/> inside an object: a material defined earlier in the file, or a built-in.
uint32_t materialRef(SceneCtx& ctx, const XMLElement* el) {
  leaf(ctx, el, {"name"});
  const std::string name = text(ctx, el, "name");
  if (auto it = ctx.defined.find(name); it != ctx.defined.end()) return it->second;
  if (auto it = ctx.builtinUsed.find(name); it != ctx.builtinUsed.end()) return it->second;
  std::optional<Material> builtin = findBuiltinMaterial(name);
  if (!builtin)
    fail(ctx, el, "unknown material '" + name + "' (not defined earlier in the file, not built in)");
  return ctx.builtinUsed[name] = addMaterial(ctx.scene, *builtin);
}

void loadShininess(SceneCtx& ctx, const XMLElement* el, Material& m) {
  m.shininess = readValue(ctx, el);
  if (m.shininess < 0.0f) fail(ctx, el, "shininess must be >= 0 (got " + shown(m.shininess) + ")");
}

void loadReflection(SceneCtx& ctx, const XMLElement* el, Material& m) {
  m.reflection = readValue(ctx, el);
  if (m.reflection < 0.0f || m.reflection > 1.0f)
    fail(ctx, el, "reflection must be in [0, 1] (got " + shown(m.reflection) + ")");
}

// <material name="..."> at scene level: a definition.
void loadMaterialDef(SceneCtx& ctx, const XMLElement* el, Scene& scene) {
  allowOnly(ctx, el, {"name"});
  Material m;
  m.name = text(ctx, el, "name");
  if (m.name.empty()) fail(ctx, el, "material name must not be empty");
  if (auto it = ctx.definedLine.find(m.name); it != ctx.definedLine.end())
    fail(ctx, el, "material '" + m.name + "' already defined at line " + std::to_string(it->second));
  loadChildren<Material>(ctx, el, m, {
      {"ambient", [](SceneCtx& c, const XMLElement* e, Material& k) { k.ambient = readRgb(c, e); }},
      {"diffuse", [](SceneCtx& c, const XMLElement* e, Material& k) { k.diffuse = readRgb(c, e); }},
      {"specular", [](SceneCtx& c, const XMLElement* e, Material& k) { k.specular = readRgb(c, e); }},
      {"shininess", loadShininess},
      {"reflection", loadReflection},
  });
  ctx.defined[m.name] = addMaterial(scene, m);
  ctx.definedLine[m.name] = el->GetLineNum();
}

// ---------------------------------------------------------------------------------------------
// Scene: camera, background, light

void loadClip(SceneCtx& ctx, const XMLElement* el, Camera& cam) {
  leaf(ctx, el, {"near", "far"});
  cam.nearPlane = number(ctx, el, "near", cam.nearPlane);
  cam.farPlane = number(ctx, el, "far", cam.farPlane);
  if (!(cam.nearPlane > 0.0f)) fail(ctx, el, "near must be > 0 (got " + shown(cam.nearPlane) + ")");
  if (!(cam.farPlane > cam.nearPlane))
    fail(ctx, el, "far must be > near (got near " + shown(cam.nearPlane) + ", far " +
                      shown(cam.farPlane) + ")");
}

void loadFov(SceneCtx& ctx, const XMLElement* el, Camera& cam) {
  cam.fovDegrees = readValue(ctx, el);
  if (!(cam.fovDegrees > 0.0f && cam.fovDegrees < 180.0f))
    fail(ctx, el, "fov must be in (0, 180) degrees (got " + shown(cam.fovDegrees) + ")");
}

void checkView(const SceneCtx& ctx, const XMLElement* el, const Camera& cam) {
  // In the file's digits (double): far from the origin the float positions of a camera a few
  // hundred units long may round to one point.
  const dvec3 eye = exactPosition(cam.eye, cam.eyeExact), target = exactPosition(cam.target, cam.targetExact);
  const dvec3 up(cam.up);
  if (eye == target) fail(ctx, el, "eye and target must differ");
  if (glm::length(up) == 0.0) fail(ctx, el, "up must not be zero");
  const double s = glm::length(glm::cross(glm::normalize(up), glm::normalize(eye - target)));
  if (s < kParallelLimit) fail(ctx, el, "up must not be parallel to the view direction");
}

void loadCamera(SceneCtx& ctx, const XMLElement* el, Scene& scene) {
  if (ctx.cameraLine)
    fail(ctx, el, "only one <camera> allowed (first at line " + std::to_string(ctx.cameraLine) + ")");
  ctx.cameraLine = el->GetLineNum();
  allowOnly(ctx, el, {});
  Camera cam;
  const auto seen = loadChildren<Camera>(ctx, el, cam, {
      {"eye", [](SceneCtx& c, const XMLElement* e, Camera& k) {
         k.eye = readPosition(c, e, k.eyeExact);
       }},
      {"target", [](SceneCtx& c, const XMLElement* e, Camera& k) {
         k.target = readPosition(c, e, k.targetExact);
       }},
      {"up", [](SceneCtx& c, const XMLElement* e, Camera& k) { k.up = readXyz(c, e); }},
      {"plane", loadClip},
      {"fov", loadFov},
  });
  require(ctx, el, seen, "eye");
  require(ctx, el, seen, "target");
  checkView(ctx, el, cam);
  scene.camera = cam;
}

void loadBackground(SceneCtx& ctx, const XMLElement* el, Scene& scene) {
  scene.background = readRgb(ctx, el);
}

void loadAttenuation(SceneCtx& ctx, const XMLElement* el, Light& light) {
  leaf(ctx, el, {"constant", "linear", "quadric"});
  light.attConstant = number(ctx, el, "constant", 1.0f);
  light.attLinear = number(ctx, el, "linear", 0.0f);
  light.attQuadric = number(ctx, el, "quadric", 0.0f);
  if (light.attConstant < 0.0f || light.attLinear < 0.0f || light.attQuadric < 0.0f)
    fail(ctx, el, "attenuation terms must be >= 0");
  if (light.attConstant == 0.0f && light.attLinear == 0.0f && light.attQuadric == 0.0f)
    fail(ctx, el, "attenuation terms must not all be zero");
}

void loadRange(SceneCtx& ctx, const XMLElement* el, Light& light) {
  light.range = readValue(ctx, el);
  if (!(light.range > 0.0f)) fail(ctx, el, "range must be > 0 (got " + shown(light.range) + ")");
}

void loadLight(SceneCtx& ctx, const XMLElement* el, Scene& scene) {
  allowOnly(ctx, el, {});
  Light light;
  const auto seen = loadChildren<Light>(ctx, el, light, {
      {"position", [](SceneCtx& c, const XMLElement* e, Light& k) {
         k.position = readPosition(c, e, k.positionExact);
       }},
      {"ambient", [](SceneCtx& c, const XMLElement* e, Light& k) { k.ambient = readRgb(c, e); }},
      {"diffuse", [](SceneCtx& c, const XMLElement* e, Light& k) { k.diffuse = readRgb(c, e); }},
      {"specular", [](SceneCtx& c, const XMLElement* e, Light& k) { k.specular = readRgb(c, e); }},
      {"attenuation", loadAttenuation},
      {"range", loadRange},
  });
  require(ctx, el, seen, "position");
  scene.lights.push_back(light);
}

// ---------------------------------------------------------------------------------------------
// Scene: objects and groups

template <class Object>
void loadShadow(SceneCtx& ctx, const XMLElement* el, Object& object) {
  leaf(ctx, el, {"cast", "receive"});
  object.castShadow = readFlag(ctx, el, "cast");
  object.receiveShadow = readFlag(ctx, el, "receive");
}

template <class Object>
void loadMaterialRef(SceneCtx& ctx, const XMLElement* el, Object& object) {
  object.material = materialRef(ctx, el);
}

void loadRadius(SceneCtx& ctx, const XMLElement* el, Sphere& s) {
  s.radius = readValue(ctx, el);
  if (!(s.radius > 0.0f)) fail(ctx, el, "radius must be > 0 (got " + shown(s.radius) + ")");
}

uint32_t addSphere(SceneCtx& ctx, const XMLElement* el) {
  allowOnly(ctx, el, {});
  Sphere s;
  s.line = el->GetLineNum();
  const auto seen = loadChildren<Sphere>(ctx, el, s, {
      {"position", [](SceneCtx& c, const XMLElement* e, Sphere& k) {
         k.center = readPosition(c, e, k.centerExact);
       }},
      {"radius", loadRadius},
      {"material", loadMaterialRef<Sphere>},
      {"shadow", loadShadow<Sphere>},
  });
  require(ctx, el, seen, "position");
  require(ctx, el, seen, "radius");
  if (!contains(seen, "material")) s.material = defaultMaterial(ctx);
  ctx.scene.spheres.push_back(s);
  return uint32_t(ctx.scene.spheres.size() - 1);
}

void loadSphere(SceneCtx& ctx, const XMLElement* el, Scene&) { addSphere(ctx, el); }

void loadPlane(SceneCtx& ctx, const XMLElement* el, Scene& scene) {
  allowOnly(ctx, el, {});
  Plane p;
  p.line = el->GetLineNum();
  const auto seen = loadChildren<Plane>(ctx, el, p, {
      {"position", [](SceneCtx& c, const XMLElement* e, Plane& k) {
         k.point = readPosition(c, e, k.pointExact);
       }},
      {"normal", [](SceneCtx& c, const XMLElement* e, Plane& k) { k.normal = readNormal(c, e); }},
      {"material", loadMaterialRef<Plane>},
      {"shadow", loadShadow<Plane>},
  });
  require(ctx, el, seen, "position");
  require(ctx, el, seen, "normal");
  if (!contains(seen, "material")) p.material = defaultMaterial(ctx);
  scene.planes.push_back(p);
}

BoundKind readBound(const SceneCtx& ctx, const XMLElement* el) {
  const char* bound = el->Attribute("bound");
  if (!bound || std::strcmp(bound, "sphere") == 0) return BoundKind::Sphere;
  if (std::strcmp(bound, "aabb") == 0) return BoundKind::Aabb;
  fail(ctx, el, "bound must be 'sphere' or 'aabb' (got '" + std::string(bound) + "')");
}

uint32_t addGroup(SceneCtx& ctx, const XMLElement* el) {
  allowOnly(ctx, el, {"bound"});
  Group g;
  g.bound = readBound(ctx, el);
  g.line = el->GetLineNum();
  uint32_t index = uint32_t(ctx.scene.groups.size());
  ctx.scene.groups.push_back(g);  // children are added by index: the vector may grow
  loadChildren<uint32_t>(ctx, el, index, {
      {"sphere", [](SceneCtx& c, const XMLElement* e, uint32_t& group) {
         const uint32_t s = addSphere(c, e);
         c.scene.groups[group].spheres.push_back(s);
       }},
      {"group", [](SceneCtx& c, const XMLElement* e, uint32_t& group) {
         const uint32_t child = addGroup(c, e);
         c.scene.groups[group].groups.push_back(child);
       }},
  });
  return index;
}

void loadGroup(SceneCtx& ctx, const XMLElement* el, Scene& scene) {
  const uint32_t index = addGroup(ctx, el);
  scene.rootGroups.push_back(index);
}

// ---------------------------------------------------------------------------------------------
// Config

std::string resolveScenePath(const std::string& configFile, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(configFile).parent_path();
  if (dir.empty()) return name;
  return (dir / name).lexically_normal().string();
}

void applySetting(const Source& src, const XMLElement* el, const char* attribute,
                  std::string value, Config& config) {
  const std::string key = std::string(el->Name()) + "." + attribute;
  if (!config.has(key)) {
    warnAt(src, el, "unknown setting '" + key + "' ignored");
    return;
  }
  if (key == "scene.name") value = resolveScenePath(src.file, value);
  config.set(key, value, where(src, el) + ": " + tag(el));  // checks the key's limits too
}

bool anyKeyFor(const std::string& element) {
  for (const Setting& s : settingsRegistry())
    if (s.key.rfind(element + ".", 0) == 0) return true;
  return false;
}

// A child of <system> or <raytracer>: <element attribute="value" .../>.
void loadSetting(const Source& src, const XMLElement* el, const XMLElement* section,
                 Config& config) {
  if (!el->FirstAttribute() && !anyKeyFor(el->Name())) warnUnknownElement(src, el, section);
  for (const XMLAttribute* a = el->FirstAttribute(); a; a = a->Next())
    applySetting(src, el, a->Name(), a->Value(), config);
  for (const XMLElement* c = el->FirstChildElement(); c; c = c->NextSiblingElement())
    warnUnknownElement(src, c, el);
}

void loadSection(const Source& src, const XMLElement* section, Config& config) {
  for (const XMLAttribute* a = section->FirstAttribute(); a; a = a->Next())
    applySetting(src, section, a->Name(), a->Value(), config);
  for (const XMLElement* c = section->FirstChildElement(); c; c = c->NextSiblingElement())
    loadSetting(src, c, section, config);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API

namespace {

// The contents of a parsed <scene> root.
Scene sceneFromRoot(const XMLElement* root, const std::string& nameForMessages, const WarningSink& warn) {
  SceneCtx ctx(nameForMessages, warn);
  allowOnly(ctx, root, {});
  loadChildren<Scene>(ctx, root, ctx.scene, {
      {"camera", loadCamera},
      {"background", loadBackground},
      {"material", loadMaterialDef},
      {"light", loadLight},
      {"sphere", loadSphere},
      {"plane", loadPlane},
      {"group", loadGroup},
  });
  if (!ctx.cameraLine) fail(ctx, root, "missing <camera>");
  return std::move(ctx.scene);
}

// The contents of a parsed <rayman> or <config> root.
void configFromRoot(const XMLElement* root, const Source& src, Config& config) {
  allowOnly(src, root, {});
  for (const XMLElement* c = root->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (isOneOf(c->Name(), {"system", "raytracer"}))
      loadSection(src, c, config);
    else
      warnUnknownElement(src, c, root);
  }
}

// The name of the first element of an XML text (after a BOM, the declaration, comments and
// DOCTYPE), without parsing the document; "" when there is none.
std::string firstElementName(const std::string& xml) {
  size_t at = xml.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  while (true) {
    at = xml.find_first_not_of(" \t\r\n", at);
    if (at == std::string::npos || xml[at] != '<') return "";
    if (xml.compare(at, 4, "<!--") == 0) {
      at = xml.find("-->", at + 4);
      if (at == std::string::npos) return "";
      at += 3;
    } else if (xml.compare(at, 2, "<?") == 0 || xml.compare(at, 2, "<!") == 0) {
      at = xml.find('>', at + 2);
      if (at == std::string::npos) return "";
      at += 1;
    } else {
      const size_t end = xml.find_first_of(" \t\r\n/>", at + 1);
      return xml.substr(at + 1, (end == std::string::npos ? xml.size() : end) - at - 1);
    }
  }
}

}  // namespace

Scene parseScene(const std::string& xml, const std::string& nameForMessages,
                 const WarningSink& warn) {
  checkSphereCount(xml, nameForMessages);
  XMLDocument doc;
  const Source src{nameForMessages, warn};
  return sceneFromRoot(parseRoot(doc, xml, src, {"scene"}, "<scene>"), nameForMessages, warn);
}

// What parsing `bytes` of XML takes at its peak: tinyxml2's document and the scene, measured at
// about 10x the file (a 123 MB file of 1e6 spheres peaked at 1.23 GB).
constexpr uint64_t kLoadBytesPerFileByte = 10;

// Runs `parse` on `xml` read from `path`: refused before it starts when `perByte` bytes per byte
// of XML exceed what the process may still take (0: no estimate, the document is parsed
// already), and an allocation that fails named with the sizes (InputError).
template <class Parse>
auto guardMemory(const std::string& path, const std::string& xml, Parse&& parse,
                 uint64_t perByte = kLoadBytesPerFileByte) {
  const uint64_t needed = perByte * xml.size(), headroom = util::memoryHeadroom();
  const std::string what = path + ": out of memory loading " + util::megabytes(xml.size()) + " of XML (about " +
                           util::megabytes(needed) + " needed, ";
  if (needed > headroom) throw InputError(what + util::megabytes(headroom) + " available)");
  try {
    return parse();
  } catch (const std::bad_alloc&) {
    throw InputError(what + "the allocation failed)");
  }
}

Scene loadScene(const std::string& path, const WarningSink& warn) {
  const std::string xml = readFile(path);
  Scene scene = guardMemory(path, xml, [&] { return parseScene(xml, path, warn); });
  scene.path = path;
  return scene;
}

void parseConfig(const std::string& xml, const std::string& nameForMessages, Config& config,
                 const WarningSink& warn) {
  const Source src{nameForMessages, warn};
  XMLDocument doc;
  configFromRoot(parseRoot(doc, xml, src, {"rayman", "config"}, "<rayman> or <config>"), src, config);
}

void loadConfig(const std::string& path, Config& config, const WarningSink& warn) {
  parseConfig(readFile(path), path, config, warn);
  config.path = path;
}

bool isConfigFile(const std::string& path) {
  std::string xml;
  try {
    xml = readFile(path);  // the size limit first; the loader reports a refused file
  } catch (const InputError&) {
    return false;
  }
  const std::string root = firstElementName(xml);  // no parse: the loader parses it once
  return root == "rayman" || root == "config";
}

SceneInput loadSceneOrConfig(const std::string& path, const WarningSink& warn) {
  const std::string xml = readFile(path);
  checkSphereCount(xml, path);
  XMLDocument doc;
  const Source src{path, warn};
  const XMLElement* root = guardMemory(path, xml, [&] {
    return parseRoot(doc, xml, src, {"scene", "rayman", "config"}, "<scene>, <rayman> or <config>");
  });
  SceneInput in;
  if (isOneOf(root->Name(), {"scene"})) {
    in.scene = guardMemory(path, xml, [&] { return sceneFromRoot(root, path, warn); }, 0);
    in.scene.path = path;
    return in;
  }
  in.isConfig = true;
  configFromRoot(root, src, in.config);
  in.config.path = path;
  const std::string& scenePath = in.config.str("scene.name");
  if (scenePath.empty()) throw InputError(path + ": the config names no <scene name=...>");
  in.scene = loadScene(scenePath, warn);
  return in;
}

}  // namespace tt
