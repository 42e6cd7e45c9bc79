// src/util: string helpers (trim, split, key=value, escaping, unsigned numbers), the atomic
// file writer and the data-file lookup; and the util layer's place in tools/check_layers.py.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "support.h"
#include "util/files.h"
#include "util/process.h"
#include "util/strings.h"

namespace tt {
namespace {

using V = std::vector<std::string>;
using tt::testing::TempDir;

TEST(UtilStrings, Trim) {
  EXPECT_EQ(util::trim("  a b \t\r\n"), "a b");
  EXPECT_EQ(util::trim(" \t "), "");
  EXPECT_EQ(util::trim(""), "");
}

TEST(UtilStrings, SplitLikeGetline) {
  EXPECT_EQ(util::split("", '|'), V{});
  EXPECT_EQ(util::split("a|", '|'), V{"a"});
  EXPECT_EQ(util::split("a||b", '|'), (V{"a", "", "b"}));
  EXPECT_EQ(util::split(" a | b ", '|', true), (V{"a", "b"}));
  EXPECT_EQ(util::split("|x", '|'), (V{"", "x"}));
}

TEST(UtilStrings, SplitListDropsEmptyItems) {
  EXPECT_EQ(util::splitList("a,,b,"), (V{"a", "b"}));
  EXPECT_EQ(util::splitList(""), V{});
  EXPECT_EQ(util::splitList(",thesis"), V{"thesis"});
}

TEST(UtilStrings, WordsAndFirstWord) {
  EXPECT_EQ(util::words("  row\tA  b "), (V{"row", "A", "b"}));
  EXPECT_EQ(util::words(" "), V{});
  EXPECT_EQ(util::firstWord("  row  A | b "), std::make_pair(std::string("row"), std::string("A | b")));
  EXPECT_EQ(util::firstWord("vs"), std::make_pair(std::string("vs"), std::string()));
}

TEST(UtilStrings, KeyValue) {
  const auto kv = util::splitKeyValue("shadow.use=0=1");
  ASSERT_TRUE(kv);
  EXPECT_EQ(kv->key, "shadow.use");
  EXPECT_EQ(kv->value, "0=1");
  EXPECT_EQ(util::splitKeyValue("a=")->value, "");
  EXPECT_FALSE(util::splitKeyValue("=1"));
  EXPECT_FALSE(util::splitKeyValue("novalue"));
}

TEST(UtilStrings, ContentLinesSkipBlankAndComments) {
  const auto lines = util::contentLines("# head\n\n  a: b  \r\n   # indented comment\nc");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].number, 3);
  EXPECT_EQ(lines[0].text, "a: b");
  EXPECT_EQ(lines[1].number, 5);
  EXPECT_EQ(lines[1].text, "c");
}

TEST(UtilStrings, HtmlEscapeCoversBothQuotes) {
  EXPECT_EQ(util::htmlEscape("a<b>&\"c\"'d'"), "a&lt;b&gt;&amp;&quot;c&quot;&#39;d&#39;");
  EXPECT_EQ(util::htmlEscape("plain"), "plain");
  // Inside a single-quoted attribute nothing can close the quote.
  EXPECT_EQ(util::htmlEscape("x' onerror='y").find('\''), std::string::npos);
}

TEST(UtilStrings, CsvFieldQuotesPerRfc4180) {
  EXPECT_EQ(util::csvField("plain"), "plain");
  EXPECT_EQ(util::csvField(""), "");
  EXPECT_EQ(util::csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(util::csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(util::csvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(util::csvField("cr\r"), "\"cr\r\"");
}

TEST(UtilStrings, ParseUnsigned) {
  EXPECT_EQ(util::parseUnsigned("0"), 0u);
  EXPECT_EQ(util::parseUnsigned("18446744073709551615"), UINT64_MAX);
  EXPECT_FALSE(util::parseUnsigned("18446744073709551616"));
  EXPECT_FALSE(util::parseUnsigned("-1"));
  EXPECT_FALSE(util::parseUnsigned("+1"));
  EXPECT_FALSE(util::parseUnsigned(" 1"));
  EXPECT_FALSE(util::parseUnsigned("1x"));
  EXPECT_FALSE(util::parseUnsigned(""));
}

TEST(UtilFiles, ReadText) {
  TempDir dir("util_read");
  std::ofstream(dir / "a.txt") << "one\ntwo";
  EXPECT_EQ(util::readText(dir / "a.txt"), "one\ntwo");
  EXPECT_FALSE(util::readText(dir / "missing.txt"));
  EXPECT_FALSE(util::readText(dir.str()));
}

TEST(UtilFiles, WriteTextAtomicallyReplacesAndCreatesFolders) {
  TempDir dir("util_write");
  const std::string path = dir / "sub/deeper/out.json";
  util::writeTextAtomically(path, "first");
  util::writeTextAtomically(path, "second");
  EXPECT_EQ(util::readText(path), "second");
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "sub/deeper")) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);  // no temporary left behind
}

TEST(UtilFiles, FailedWriteLeavesTargetAndNoTemporary) {
  TempDir dir("util_fail");
  const std::string path = dir / "keep.txt";
  util::writeTextAtomically(path, "old");
  EXPECT_THROW(util::writeAtomically(path,
                                     [](const std::string& tmp) {
                                       std::ofstream(tmp) << "partial";
                                       throw std::runtime_error("disk full");
                                     }),
               std::runtime_error);
  EXPECT_EQ(util::readText(path), "old");
  EXPECT_FALSE(std::filesystem::exists(util::tempPathFor(path)));
}

TEST(UtilFiles, TempPathKeepsFolderAndExtension) {
  const std::filesystem::path t(util::tempPathFor("out/dir/image.png"));
  EXPECT_EQ(t.parent_path(), "out/dir");
  EXPECT_EQ(t.extension(), ".png");
  EXPECT_EQ(t.filename().string().rfind(".image.tmp", 0), 0u);
}

// ---- data files (issue 23): any build folder, any working folder --------------------------------

namespace {

// Runs the test body in another working folder, without $TWINTRACE_DATA (or with it set to
// `data`); both are restored afterwards.
class Elsewhere {
 public:
  explicit Elsewhere(const std::filesystem::path& cwd, const char* data = nullptr)
      : cwd_(std::filesystem::current_path()) {
    if (const char* d = std::getenv("TWINTRACE_DATA")) data_ = d;
    data ? ::setenv("TWINTRACE_DATA", data, 1) : ::unsetenv("TWINTRACE_DATA");
    std::filesystem::current_path(cwd);
  }
  ~Elsewhere() {
    std::filesystem::current_path(cwd_);
    data_ ? ::setenv("TWINTRACE_DATA", data_->c_str(), 1) : ::unsetenv("TWINTRACE_DATA");
  }
  Elsewhere(const Elsewhere&) = delete;
  Elsewhere& operator=(const Elsewhere&) = delete;

 private:
  std::filesystem::path cwd_;
  std::optional<std::string> data_;
};

bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec);
}

}  // namespace

// A test binary runs from its build folder, wherever that is (in the source tree or outside it):
// from an empty working folder the build's own source tree supplies the data.
TEST(UtilDataFiles, FoundInTheBuildsSourceTreeFromAnyWorkingFolder) {
  TempDir empty("util_data_cwd");
  Elsewhere here(empty.path());
  for (const std::string f : {"tools/presets.txt", "tools/thesis_tables.txt", "scenes/scene1.xml",
                              "reference/manifest.txt"}) {
    const std::string found = util::findDataFile(f);
    EXPECT_TRUE(std::filesystem::path(found).is_absolute()) << f << ": " << found;
    EXPECT_TRUE(sameFile(found, std::string(TT_SOURCE_DIR) + "/" + f)) << f << ": " << found;
  }
}

// The working folder comes first, then $TWINTRACE_DATA, then the source tree; a file found
// nowhere comes back as given.
TEST(UtilDataFiles, WorkingFolderThenTwintraceDataThenTheSourceTree) {
  TempDir cwd("util_data_here"), data("util_data_env");
  std::filesystem::create_directories(cwd.path() / "tools");
  std::filesystem::create_directories(data.path() / "tools");
  std::ofstream(cwd / "tools/presets.txt") << "here";
  std::ofstream(data / "tools/presets.txt") << "env";
  std::ofstream(data / "tools/thesis_tables.txt") << "env";
  Elsewhere here(cwd.path(), data.str().c_str());
  EXPECT_EQ(util::findDataFile("tools/presets.txt"), "tools/presets.txt");
  EXPECT_TRUE(sameFile(util::findDataFile("tools/thesis_tables.txt"), data / "tools/thesis_tables.txt"));
  EXPECT_TRUE(sameFile(util::findDataFile("scenes/scene2.xml"), std::string(TT_SOURCE_DIR) + "/scenes/scene2.xml"));
  EXPECT_EQ(util::findDataFile("tools/no_such_file.txt"), "tools/no_such_file.txt");
}

// util is the bottom layer: it includes only itself; every layer may include it.
TEST(UtilLayer, UtilIncludesOnlyItselfAndEveryLayerMayIncludeIt) {
  const std::string check = std::string("python3 ") + TT_SOURCE_DIR + "/tools/check_layers.py ";
  auto one = [&](const std::string& file, const std::string& line) {
    TempDir dir("util_layer");
    std::filesystem::create_directories(std::filesystem::path(dir / ("src/" + file)).parent_path());
    std::ofstream(dir / ("src/" + file)) << line << "\n";
    return tt::testing::runShell(check + dir.str()).code;
  };
  EXPECT_EQ(one("util/x.h", "#include \"core/image.h\""), 1);
  EXPECT_EQ(one("util/x.h", "#include \"util/strings.h\""), 0);
  for (const char* layer : {"core", "scene", "backends/common", "backends/thesis", "render", "metrics", "bench",
                            "studies", "regress", "view", "app"})
    EXPECT_EQ(one(std::string(layer) + "/x.cpp", "#include \"util/files.h\""), 0) << layer;
}

// runChild: an argv array, no shell (so a quote or a ';' is one argument), stdout read back.
TEST(Process, RunChildPassesArgvAsIsAndReadsStdout) {
  const util::ChildOutput c = util::runChild({"/bin/echo", "it's", "a;b", "$HOME"});
  EXPECT_EQ(c.out, "it's a;b $HOME\n");
  EXPECT_EQ(c.exitCode, 0);
  EXPECT_EQ(util::runChild({"/bin/sh", "-c", "exit 3"}).exitCode, 3);
  EXPECT_THROW(util::runChild({"/no/such/program"}), std::runtime_error);
}

}  // namespace
}  // namespace tt
