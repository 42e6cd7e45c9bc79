#include "util/modules.h"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

#ifndef TT_MODULE_RELDIR
#define TT_MODULE_RELDIR "../lib/twintrace"
#endif

namespace tt::util {

namespace fs = std::filesystem;

std::string folderOf(const void* code) {
  Dl_info info{};
  std::error_code ec;
  // The main executable's dli_fname is argv[0] (relative, maybe not a path at all): use
  // /proc/self/exe for it; a shared object's name is the path it was opened by.
  if (dladdr(code, &info) && info.dli_fname &&
      fs::path(info.dli_fname).filename().string().find(".so") != std::string::npos)
    return fs::absolute(fs::path(info.dli_fname), ec).parent_path().string();
  return fs::read_symlink("/proc/self/exe", ec).parent_path().string();
}

std::vector<std::string> moduleCandidates(const std::string& file, const void* code) {
  const fs::path here = folderOf(code);
  std::vector<std::string> paths{(here / file).string(),
                                 (here / TT_MODULE_RELDIR / file).lexically_normal().string()};
#ifdef TT_MODULE_BUILDDIR
  paths.push_back((fs::path(TT_MODULE_BUILDDIR) / file).string());
#endif
  return paths;
}

void* openModule(const std::string& file, const void* code) {
  std::string tried;
  for (const std::string& path : moduleCandidates(file, code)) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      tried += "\n  " + path + ": not found";
      continue;
    }
    if (void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) return h;
    const char* err = dlerror();
    tried += "\n  " + path + ": " + (err ? err : "cannot open");
  }
  throw std::runtime_error("cannot load the module " + file + ":" + tried);
}

void* moduleSymbol(void* module, const char* name, const std::string& file) {
  if (void* s = dlsym(module, name)) return s;
  throw std::runtime_error(file + ": no symbol " + name);
}

}  // namespace tt::util
