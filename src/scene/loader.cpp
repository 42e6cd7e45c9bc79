// tinyxml2 loader for the scene files: one small function per element, dispatched on the
// element's name. Errors carry "file:line: <element>: message"; unknown elements and attributes
// are warnings with file:line, never silently dropped. Config files: config_loader.cpp.
#include "scene/loader.h"

#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "core/error.h"
#include "scene/materials.h"
#include "scene/xml_read.h"

namespace tt {

void defaultWarningSink(const std::string& message) {
  std::cerr << "warning: " << message << '\n';
}

namespace xml {

namespace {

constexpr double kParallelLimit = 1e-6;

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

}  // namespace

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

}  // namespace xml

using namespace xml;  // the shared readers of xml_read.h

Scene parseScene(const std::string& xml, const std::string& nameForMessages,
                 const WarningSink& warn) {
  checkSphereCount(xml, nameForMessages);
  XMLDocument doc;
  const Source src{nameForMessages, warn};
  return xml::sceneFromRoot(parseRoot(doc, xml, src, {"scene"}, "<scene>"), nameForMessages, warn);
}

Scene loadScene(const std::string& path, const WarningSink& warn) {
  const std::string xml = readFile(path);
  Scene scene = guardMemory(path, xml, [&] { return parseScene(xml, path, warn); });
  scene.path = path;
  return scene;
}

}  // namespace tt
