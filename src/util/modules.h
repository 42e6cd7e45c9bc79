// Shared modules opened at run time (dlopen): the OpenImageIO module (core/image.cpp) and, in a
// dispatch build, the per-ISA engine modules (app/launcher.cpp). A module is looked for beside
// the file that holds the caller's code (the executable, or the engine module it runs in), then
// in that folder's TT_MODULE_RELDIR (the installed layout: bin/ -> lib/twintrace/), then in
// TT_MODULE_BUILDDIR (the build tree, for test executables elsewhere in it).
// POSIX (dlfcn) beside the standard library.
#pragma once

#include <string>
#include <vector>

namespace tt::util {

// The folder of the executable or shared object that contains `code` (an address in it).
std::string folderOf(const void* code);

// The paths findModule tries for `file`, in order.
std::vector<std::string> moduleCandidates(const std::string& file, const void* code);

// dlopen(RTLD_NOW | RTLD_LOCAL) of the first candidate that exists; throws std::runtime_error
// naming every path tried and dlerror() when none opens.
void* openModule(const std::string& file, const void* code);

// dlsym that throws std::runtime_error naming the module and the symbol.
void* moduleSymbol(void* module, const char* name, const std::string& file);

}  // namespace tt::util
