// The layers: tools/check_layers.py (run by every build) passes on the tree and refuses an
// include that reaches up a layer, into a backend's internals, or to Embree outside its backend.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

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

TEST(Layers, TheTreePasses) { EXPECT_EQ(runShell(kCheck + TT_SOURCE_DIR).code, 0); }

TEST(Layers, UpwardIncludeFails) {
  TempDir dir("layers_up");
  EXPECT_EQ(checkOneFile(dir, "core/x.h", "#include \"render/camera.h\""), 1);
}

TEST(Layers, RenderMayNotSeeBackendInternals) {
  TempDir dir("layers_internal");
  EXPECT_EQ(checkOneFile(dir, "render/x.cpp", "#include \"backends/thesis/bvh.h\""), 1);
}

TEST(Layers, BenchMayNotIncludeEmbree) {
  TempDir dir("layers_embree");
  EXPECT_EQ(checkOneFile(dir, "bench/x.cpp", "#include <embree3/rtcore.h>"), 1);
}

TEST(Layers, DownwardIncludesPass) {
  TempDir dir("layers_down");
  EXPECT_EQ(checkOneFile(dir, "bench/x.cpp", "#include \"render/renderer.h\"\n#include \"metrics/statistics.h\"\n#include \"backends/backend.h\""), 0);
}

TEST(Layers, SiblingsAboveMetricsStayApart) {
  TempDir studies("layers_studies");
  EXPECT_EQ(checkOneFile(studies, "studies/x.cpp", "#include \"regress/regression.h\""), 1);
  TempDir view("layers_view");
  EXPECT_EQ(checkOneFile(view, "view/x.cpp", "#include \"bench/bench.h\""), 1);
}
