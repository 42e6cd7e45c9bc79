// The XML reading the scene and config loaders share (src/scene internals, not an API): the
// messages ("file:line: <element>: message"), whole-file reads with their size limits, the root
// element, typed attributes, and the memory guard around a parse.
#pragma once

#include <tinyxml2.h>

#include <cstdint>
#include <initializer_list>
#include <new>
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/loader.h"
#include "util/memory.h"

namespace tt::xml {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

constexpr size_t kMaxSpheres = 2000000;

// Where messages go: the file's name and the warning sink.
struct Source {
  std::string file;
  const WarningSink& warn;
};

// Messages
std::string where(const Source& src, const XMLElement* el);  // "file:line"
std::string tag(const XMLElement* el);                       // "<name>"
[[noreturn]] void fail(const Source& src, const XMLElement* el, const std::string& message);
void warnAt(const Source& src, const XMLElement* el, const std::string& message);
void warnUnknownElement(const Source& src, const XMLElement* el, const XMLElement* parent);
std::string shown(double v);  // %g
bool isOneOf(const char* name, std::initializer_list<const char*> names);
// Warns about every attribute not in `names`.
void allowOnly(const Source& src, const XMLElement* el, std::initializer_list<const char*> names);
// A leaf element: only the given attributes, no child elements.
void leaf(const Source& src, const XMLElement* el, std::initializer_list<const char*> names);

// Files and documents
std::string readFile(const std::string& path);  // whole, refused over the size limit
const XMLElement* parseRoot(XMLDocument& doc, const std::string& xml, const Source& src,
                            std::initializer_list<const char*> roots, const char* expected);
// Refuses more than kMaxSpheres "<sphere" tags before tinyxml2 builds the document.
void checkSphereCount(const std::string& xml, const std::string& file);
// The name of the first element of an XML text without parsing it; "" when there is none.
std::string firstElementName(const std::string& xml);

// Attributes
const char* text(const Source& src, const XMLElement* el, const char* name);  // required
float number(const Source& src, const XMLElement* el, const char* name);  // required, finite float
float number(const Source& src, const XMLElement* el, const char* name, float fallback);
vec3 readXyz(const Source& src, const XMLElement* el);
// A position: the float, and the file's digits in double (Scene's exactPosition).
vec3 readPosition(const Source& src, const XMLElement* el, dvec3& exact);
Color readRgb(const Source& src, const XMLElement* el);
float readValue(const Source& src, const XMLElement* el);
// <normal a= b= c=/> as in the thesis, or x= y= z=; returned unit length.
vec3 readNormal(const Source& src, const XMLElement* el);
bool readFlag(const Source& src, const XMLElement* el, const char* name);

// The two documents: a parsed <scene> root (loader.cpp) and a <rayman>/<config> root
// (config_loader.cpp).
Scene sceneFromRoot(const XMLElement* root, const std::string& nameForMessages,
                    const WarningSink& warn);
void configFromRoot(const XMLElement* root, const Source& src, Config& config);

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
  const std::string what = path + ": out of memory loading " + util::megabytes(xml.size()) +
                           " of XML (about " + util::megabytes(needed) + " needed, ";
  if (needed > headroom) throw InputError(what + util::megabytes(headroom) + " available)");
  try {
    return parse();
  } catch (const std::bad_alloc&) {
    throw InputError(what + "the allocation failed)");
  }
}

}  // namespace tt::xml
