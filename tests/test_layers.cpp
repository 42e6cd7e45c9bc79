// The layers: tools/check_layers.py (run by every build) passes on the tree and refuses an
// include that reaches up a layer, into a backend's internals, or to Embree outside its backend.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "backends/table.h"
#include "support.h"

namespace {

using tt::testing::runShell;
using tt::testing::TempDir;

const std::string kCheck = std::string("python3 ") + TT_SOURCE_DIR + "/tools/check_layers.py ";

// A one-file tree: src/<file> holding `line`; returns the checker's exit code.
int checkOneFile(const TempDir& dir, const std::string& file, const std::string& line) {
  std::filesystem::create_directories(std::filesystem::path(dir / ("src/" + file)).parent_path());
  std::ofstream(dir / ("src/" + file)) << line << "\n";
  return runShell(kCheck + dir.str()).code;
}

}  // namespace

TEST(Layers, TheTreePasses) {
  EXPECT_EQ(runShell(kCheck + TT_SOURCE_DIR).code, 0);
}

TEST(Layers, UpwardIncludeFails) {
  TempDir dir("layers_up");
  EXPECT_EQ(checkOneFile(dir, "core/x.h", "#include \"render/camera.h\""), 1);
}

TEST(Layers, RenderMayNotSeeBackendInternals) {
  TempDir dir("layers_internal");
  EXPECT_EQ(checkOneFile(dir, "render/x.cpp", "#include \"backends/thesis/bvh.h\""), 1);
}

// A new backend is a folder of src/backends: its internals are hidden without editing the checker.
TEST(Layers, ANewBackendFolderIsInternals) {
  TempDir dir("layers_newbackend");
  std::filesystem::create_directories(dir / "src/backends/grid");
  std::ofstream(dir / "src/backends/grid/grid.h") << "#include \"backends/backend.h\"\n";
  EXPECT_EQ(checkOneFile(dir, "backends/table.cpp", "#include \"backends/grid/grid.h\""), 0);
  EXPECT_EQ(checkOneFile(dir, "render/x.cpp", "#include \"backends/grid/grid.h\""), 1);
}

TEST(Layers, BenchMayNotIncludeEmbree) {
  TempDir dir("layers_embree");
  EXPECT_EQ(checkOneFile(dir, "bench/x.cpp", "#include <embree3/rtcore.h>"), 1);
}

TEST(Layers, DownwardIncludesPass) {
  TempDir dir("layers_down");
  EXPECT_EQ(checkOneFile(dir, "bench/x.cpp",
                         "#include \"render/renderer.h\"\n#include "
                         "\"metrics/statistics.h\"\n#include \"backends/backend.h\""),
            0);
}

TEST(Layers, SiblingsAboveMetricsStayApart) {
  TempDir studies("layers_studies");
  EXPECT_EQ(checkOneFile(studies, "studies/x.cpp", "#include \"regress/regression.h\""), 1);
  TempDir view("layers_view");
  EXPECT_EQ(checkOneFile(view, "view/x.cpp", "#include \"bench/bench.h\""), 1);
}

// ---------------------------------------------------------------------------------------------
// The seams the greps of issue 21 guard: no backend is named outside src/backends (the table
// names them), and no setting is read by its key string outside src/scene (options() is typed).

namespace {

struct Spelling {
  std::string where;  // src/file:line
  std::string line;
};

// Lines of src/ files outside `skip` (a folder of src) that match `re`, less those marked
// `exempt`.
std::vector<Spelling> grepSrc(const std::regex& re, const std::string& skip,
                              const std::string& exempt) {
  std::vector<Spelling> out;
  const std::filesystem::path src = std::filesystem::path(TT_SOURCE_DIR) / "src";
  for (const auto& e : std::filesystem::recursive_directory_iterator(src)) {
    const std::string rel = std::filesystem::relative(e.path(), src).generic_string();
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".cpp" && ext != ".h") || rel.rfind(skip + "/", 0) == 0)
      continue;
    std::ifstream f(e.path());
    std::string line;
    for (int no = 1; std::getline(f, line); ++no)
      if (std::regex_search(line, re) && line.find(exempt) == std::string::npos)
        out.push_back({"src/" + rel + ":" + std::to_string(no), line});
  }
  return out;
}

std::string listed(const std::vector<Spelling>& found) {
  std::string s;
  for (const Spelling& f : found) s += "\n  " + f.where + ": " + f.line;
  return s;
}

}  // namespace

TEST(Seams, NoBackendIsNamedOutsideSrcBackends) {
  std::string names;
  for (const tt::BackendEntry& e : tt::builtinBackends())
    names += (names.empty() ? "" : "|") + e.name;
  const std::regex quoted("\"(" + names + ")\"");
  const auto found = grepSrc(quoted, "backends", "not a backend name");
  EXPECT_TRUE(found.empty()) << "backend names spelt outside src/backends:" << listed(found);
  // The grep itself finds what it looks for.
  EXPECT_FALSE(grepSrc(quoted, "none", "not a backend name").empty());
}

TEST(Seams, NoSettingIsReadByItsKeyOutsideSrcScene) {
  const std::regex read(
      R"(\.(flag|str|integer|number|choice|isDefault|set|origin)\(\s*"[a-z]+\.[a-z]+")");
  const auto found = grepSrc(read, "scene", "\x01");
  EXPECT_TRUE(found.empty()) << "string-literal key reads outside src/scene:" << listed(found);
  EXPECT_FALSE(grepSrc(read, "none", "\x01").empty());  // src/scene's own set("backend.name", ...)
}

// A misspelt setting is a build error: options are struct fields, not keys.
TEST(Seams, AMisspeltSettingDoesNotCompile) {
  TempDir dir("seams_compile");
  auto compiles =
      [&](const std::string& field) {
        std::ofstream(dir / "t.cpp")
            << "#include \"scene/options.h\"\nint f(const tt::Options& o) { return o." << field
            << "; }\n";
        return runShell("c++ -std=c++20 -fsyntax-only -I" + std::string(TT_SOURCE_DIR) + "/src " +
                        (dir / "t.cpp") + " 2>/dev/null")
                   .code == 0;
      };
  EXPECT_TRUE(compiles("render.width"));
  EXPECT_FALSE(compiles("render.widht"));
}

// Issue 21: files stay small enough to read (no source file over 600 lines).
TEST(Seams, NoSourceFileIsOver600Lines) {
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(std::string(TT_SOURCE_DIR) + "/src")) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".cpp" && ext != ".h" && ext != ".hpp")) continue;
    std::ifstream in(e.path());
    int lines = 0;
    for (std::string line; std::getline(in, line);) ++lines;
    EXPECT_LE(lines, 600) << e.path().string() << ": split it";
  }
}
