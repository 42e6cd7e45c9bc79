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
#ifndef TT_SOURCE_TREE  // this build's source and build folders, set by CMake; "" for the fuzzers
#define TT_SOURCE_TREE ""
#define TT_BUILD_TREE ""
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

namespace {

// The running executable's folder ("" when /proc/self/exe cannot be read).
fs::path executableFolder() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// True when `dir` is `tree` or lies beneath it (both made canonical as far as they exist).
bool isWithin(const fs::path& dir, const fs::path& tree) {
  std::error_code ed, et;
  const fs::path d = fs::weakly_canonical(dir, ed), t = fs::weakly_canonical(tree, et);
  if (ed || et || d.empty() || t.empty()) return false;
  const fs::path rel = d.lexically_relative(t);
  return !rel.empty() && *rel.begin() != "..";
}

// The build's record of its source tree (TT_SOURCE_TREE), consulted only by an executable that
// still runs from that build's folder (TT_BUILD_TREE), wherever the build folder is: an
// installed or copied binary uses its share/twintrace instead.
std::optional<fs::path> inSourceTree(const std::string& relative, const fs::path& exeDir) {
  const fs::path source(TT_SOURCE_TREE), build(TT_BUILD_TREE);
  if (source.empty() || build.empty() || !isWithin(exeDir, build)) return std::nullopt;
  std::error_code ec;
  if (fs::exists(source / relative, ec)) return source / relative;
  return std::nullopt;
}

// From the executable up: a source tree (build/<preset>/src/twintrace) or an install prefix
// (bin/twintrace beside share/twintrace).
std::optional<fs::path> aboveExecutable(const std::string& relative, fs::path dir) {
  std::error_code ec;
  for (int i = 0; i < 6 && !dir.empty(); ++i) {
    if (fs::exists(dir / relative, ec)) return dir / relative;
    if (fs::exists(dir / TT_DATA_SUBDIR / relative, ec)) return dir / TT_DATA_SUBDIR / relative;
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  return std::nullopt;
}

}  // namespace

std::string findDataFile(const std::string& relative) {
  if (fs::exists(relative) || fs::path(relative).is_absolute()) return relative;
  std::error_code ec;
  if (const char* root = std::getenv("TWINTRACE_DATA"); root && fs::exists(fs::path(root) / relative, ec))
    return (fs::path(root) / relative).string();
  const fs::path exeDir = executableFolder();
  if (const auto p = inSourceTree(relative, exeDir)) return p->string();
  if (const auto p = aboveExecutable(relative, exeDir)) return p->string();
  return relative;
}

}  // namespace tt::util
