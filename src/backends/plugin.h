// Out-of-tree backends: a shared library built against include/twintrace/plugin.h (the plain-C
// ABI in backends/sdk), loaded once and kept in the backend table beside the built-ins.
#pragma once

#include <string_view>

namespace tt {

struct BackendEntry;

// The entry of the plugin `name` names: "plugin:PATH" (a file), or a bare name found as
// libtwintrace_backend_NAME.so or NAME.so in a folder of $TWINTRACE_PLUGIN_PATH (':'-separated);
// a plugin already loaded answers to its own name too. nullptr when `name` is neither. Throws
// InputError naming the file when it cannot be loaded, has no entry point, was built for another
// ABI or declares no intersect/occluded.
const BackendEntry* findPlugin(std::string_view name);

}  // namespace tt
