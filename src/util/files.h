// File helpers: whole-file reads, atomic writes (a temporary file in the target's folder,
// renamed over the target only when complete) and the lookup of the project's data files.
// Standard library only.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace tt::util {

// The whole file, or nullopt when it cannot be opened (or is a folder).
std::optional<std::string> readText(const std::string& path);

// The temporary name writeAtomically uses: ".<stem>.tmp<pid><extension>" beside `path` (the
// extension kept, so a writer that picks a format by it still can).
std::string tempPathFor(const std::string& path);

// Calls write(temporary path), then renames the temporary over `path`. When `write` or the
// rename throws, the temporary is removed and the exception passes on: `path` is untouched.
void writeAtomically(const std::string& path, const std::function<void(const std::string& tmp)>& write);

// Writes `text` to `path` atomically, creating missing parent folders. Throws
// std::runtime_error("PATH: cannot write") when it cannot.
void writeTextAtomically(const std::string& path, std::string_view text);

// Finds a project data file (tools/presets.txt, scenes/...): as given (the working folder), else
// under $TWINTRACE_DATA, else in the source tree of the build the executable runs from (any build
// folder, in the tree or outside it; not for an installed binary), else under the parents of the
// executable's folder, each also as PARENT/share/twintrace/... (an installed tree). Returns
// `relative` unchanged when not found.
std::string findDataFile(const std::string& relative);

}  // namespace tt::util
