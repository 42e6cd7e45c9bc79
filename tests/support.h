// Shared by the tests that run the twintrace command or write files: running a shell command
// and a temporary folder removed at the end of the test.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace tt::testing {

struct CmdResult {
  int code = -1;    // exit code, -1 when the command did not exit normally
  std::string out;  // stdout and stderr together
};

// Runs a shell command line, capturing stdout and stderr.
inline CmdResult runShell(const std::string& command) {
  CmdResult r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// `twintrace ARGS`, the binary this build made.
inline CmdResult runTwintrace(const std::string& args) {
  return runShell(std::string(TT_BINARY) + " " + args);
}

// A fresh folder under the system temp folder, named by tag and process id; removed when the
// object goes out of scope.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "test")
      : path_(std::filesystem::temp_directory_path() /
              ("tt_" + tag + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace tt::testing
