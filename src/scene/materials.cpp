#include "scene/materials.h"

namespace tt {

namespace {

// One row of the classic OpenGL material table (teapots.c, Mark J. Kilgard 1994, as published
// by F. Devernay): shininess is the table value, multiplied by 128 here.
Material row(const char* name, Color ambient, Color diffuse, Color specular, float shininess,
             float reflection = 0.0f) {
  Material m;
  m.name = name;
  m.ambient = ambient;
  m.diffuse = diffuse;
  m.specular = specular;
  m.shininess = shininess * 128.0f;
  m.reflection = reflection;
  return m;
}

std::vector<Material> makeTable() {
  using C = Color;
  return {
      row("emerald", C(0.0215f, 0.1745f, 0.0215f), C(0.07568f, 0.61424f, 0.07568f),
          C(0.633f, 0.727811f, 0.633f), 0.6f),
      row("jade", C(0.135f, 0.2225f, 0.1575f), C(0.54f, 0.89f, 0.63f),
          C(0.316228f, 0.316228f, 0.316228f), 0.1f),
      row("obsidian", C(0.05375f, 0.05f, 0.06625f), C(0.18275f, 0.17f, 0.22525f),
          C(0.332741f, 0.328634f, 0.346435f), 0.3f),
      row("pearl", C(0.25f, 0.20725f, 0.20725f), C(1.0f, 0.829f, 0.829f),
          C(0.296648f, 0.296648f, 0.296648f), 0.088f),
      row("ruby", C(0.1745f, 0.01175f, 0.01175f), C(0.61424f, 0.04136f, 0.04136f),
          C(0.727811f, 0.626959f, 0.626959f), 0.6f),
      row("turquoise", C(0.1f, 0.18725f, 0.1745f), C(0.396f, 0.74151f, 0.69102f),
          C(0.297254f, 0.30829f, 0.306678f), 0.1f),
      row("brass", C(0.329412f, 0.223529f, 0.027451f), C(0.780392f, 0.568627f, 0.113725f),
          C(0.992157f, 0.941176f, 0.807843f), 0.21794872f),
      row("bronze", C(0.2125f, 0.1275f, 0.054f), C(0.714f, 0.4284f, 0.18144f),
          C(0.393548f, 0.271906f, 0.166721f), 0.2f),
      row("chrome", C(0.25f), C(0.4f), C(0.774597f), 0.6f, 0.5f),
      row("copper", C(0.19125f, 0.0735f, 0.0225f), C(0.7038f, 0.27048f, 0.0828f),
          C(0.256777f, 0.137622f, 0.086014f), 0.1f, 0.2f),
      row("gold", C(0.24725f, 0.1995f, 0.0745f), C(0.75164f, 0.60648f, 0.22648f),
          C(0.628281f, 0.555802f, 0.366065f), 0.4f, 0.3f),
      row("silver", C(0.19225f), C(0.50754f), C(0.508273f), 0.4f, 0.4f),
      row("black_plastic", C(0.0f), C(0.01f), C(0.5f), 0.25f),
      row("cyan_plastic", C(0.0f, 0.1f, 0.06f), C(0.0f, 0.50980392f, 0.50980392f),
          C(0.50196078f), 0.25f),
      row("green_plastic", C(0.0f), C(0.1f, 0.35f, 0.1f), C(0.45f, 0.55f, 0.45f), 0.25f),
      row("red_plastic", C(0.0f), C(0.5f, 0.0f, 0.0f), C(0.7f, 0.6f, 0.6f), 0.25f),
      row("white_plastic", C(0.0f), C(0.55f), C(0.7f), 0.25f),
      row("yellow_plastic", C(0.0f), C(0.5f, 0.5f, 0.0f), C(0.6f, 0.6f, 0.5f), 0.25f),
      row("black_rubber", C(0.02f), C(0.01f), C(0.4f), 0.078125f),
      row("cyan_rubber", C(0.0f, 0.05f, 0.05f), C(0.4f, 0.5f, 0.5f), C(0.04f, 0.7f, 0.7f),
          0.078125f),
      row("green_rubber", C(0.0f, 0.05f, 0.0f), C(0.4f, 0.5f, 0.4f), C(0.04f, 0.7f, 0.04f),
          0.078125f),
      row("red_rubber", C(0.05f, 0.0f, 0.0f), C(0.5f, 0.4f, 0.4f), C(0.7f, 0.04f, 0.04f),
          0.078125f),
      row("white_rubber", C(0.05f), C(0.5f), C(0.7f), 0.078125f),
      row("yellow_rubber", C(0.05f, 0.05f, 0.0f), C(0.5f, 0.5f, 0.4f), C(0.7f, 0.7f, 0.04f),
          0.078125f),
      // Simple colours (not from the table).
      row("red", C(0.1f, 0.0f, 0.0f), C(0.7f, 0.0f, 0.0f), C(1.0f), 0.25f),
      row("green", C(0.0f, 0.1f, 0.0f), C(0.0f, 0.7f, 0.0f), C(1.0f), 0.25f),
      row("blue", C(0.0f, 0.0f, 0.1f), C(0.0f, 0.0f, 0.7f), C(1.0f), 0.25f),
      row("white", C(0.1f), C(0.8f), C(1.0f), 0.25f),
      row("mirror", C(0.0f), C(0.05f), C(0.9f), 0.75f, 0.8f),
  };
}

}  // namespace

const std::vector<Material>& builtinMaterials() {
  static const std::vector<Material> table = makeTable();
  return table;
}

std::optional<Material> findBuiltinMaterial(const std::string& name) {
  for (const Material& m : builtinMaterials())
    if (m.name == name) return m;
  return std::nullopt;
}

}  // namespace tt
