#include "scene/xml_read.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tt::xml {

// ---------------------------------------------------------------------------------------------
// Messages

std::string where(const Source& src, const XMLElement* el) {
  return src.file + ":" + std::to_string(el->GetLineNum());
}

std::string tag(const XMLElement* el) {
  return std::string("<") + el->Name() + ">";
}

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
  if (!isOneOf(root->Name(), roots))
    fail(src, root, std::string("root element must be ") + expected);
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
                     ": <sphere>: too many spheres (the limit is " + std::to_string(kMaxSpheres) +
                     ")");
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
      fail(src, el,
           "colour component '" + std::string(names[i]) + "' must be >= 0 (got " + shown(c[i]) +
               ")");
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

}  // namespace tt::xml
