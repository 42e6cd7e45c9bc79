// Child processes without a shell: an argv array started with posix_spawn, its stdout read
// through a pipe.
#pragma once

#include <string>
#include <vector>

namespace tt::util {

struct ChildOutput {
  std::string out;   // everything the child wrote to stdout
  int exitCode = 0;  // its exit status; 128 + N when signal N ended it
};

// Runs argv[0] (a path, not looked up in PATH) with `argv`; stdin and stderr are this process's.
// Throws std::runtime_error when it cannot be started.
ChildOutput runChild(const std::vector<std::string>& argv);

}  // namespace tt::util
