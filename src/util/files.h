// File helpers: whole-file reads and atomic writes (a temporary file in the target's folder,
// renamed over the target only when complete). Standard library only.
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

}  // namespace tt::util
