#include "util/files.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#ifndef TT_DATA_SUBDIR  // set by CMake (the install layout); the fuzzers build without it
#define TT_DATA_SUBDIR "share/twintrace"
#endif

namespace tt::util {

namespace fs = std::filesystem;

std::optional<std::string> readText(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string tempPathFor(const std::string& path) {
  const fs::path target(path);
  std::string name(1, '.');
  name.append(target.stem().string()).append(".tmp").append(std::to_string(::getpid()));
  name.append(target.extension().string());
  return (target.parent_path() / name).string();
}

void writeAtomically(const std::string& path, const std::function<void(const std::string& tmp)>& write) {
  const std::string tmp = tempPathFor(path);
  try {
    write(tmp);
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

void writeTextAtomically(const std::string& path, std::string_view text) {
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  writeAtomically(path, [&](const std::string& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    f.close();
    if (!f) throw std::runtime_error(path + ": cannot write");
  });
}

std::string findDataFile(const std::string& relative) {
  if (fs::exists(relative) || fs::path(relative).is_absolute()) return relative;
  std::error_code ec;
  if (const char* root = std::getenv("TWINTRACE_DATA"); root && fs::exists(fs::path(root) / relative, ec))
    return (fs::path(root) / relative).string();
  // From the executable up: a source tree (build/<preset>/src/twintrace) or an install prefix
  // (bin/twintrace beside share/twintrace).
  fs::path dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (int i = 0; i < 6 && !ec && !dir.empty(); ++i) {
    if (fs::exists(dir / relative, ec)) return (dir / relative).string();
    if (fs::exists(dir / TT_DATA_SUBDIR / relative, ec)) return (dir / TT_DATA_SUBDIR / relative).string();
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  return relative;
}

}  // namespace tt::util
