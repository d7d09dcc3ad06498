// swarmsim host internals — loading plugin libraries (thesis 5.2.2).
//
// A plugin runs code in the host, so before anything of it runs its file is
// read and checked (docs/plugin.md, "Trust"): it must be a regular file, an
// ELF shared object of this machine's class and architecture, whose dynamic
// symbol table defines the function CreatePluginEntryPoint. Only then is it
// dlopen()ed (which runs its constructors). Where it may come from is decided
// earlier, by resolvePluginPath (config.h).
#pragma once

#include <string>
#include <vector>

#include "sim/plugin.h"

namespace sim::detail {

// Checks the file (see above) and dlopen()s the library once per process,
// returning its entry point (CreatePluginEntryPoint()). Libraries stay loaded
// until the process exits, so objects they created can be destroyed at any
// time. Throws annevo::UserError naming `file`:`line` when the file is not a
// plugin or cannot be loaded.
PluginEntryPointBase* loadPluginLibrary(const std::string& path, const std::string& file, int line);

// Reads `path` and checks that it is a plugin library without loading it;
// returns the SHA-256 of the bytes checked. UserError naming `file`:`line`.
std::string checkPluginFile(const std::string& path, const std::string& file, int line);

struct LoadedPlugin {
  std::string path;    // as loaded
  std::string sha256;  // of the file when it was checked
};
// The libraries loaded so far in this process, in loading order.
std::vector<LoadedPlugin> loadedPlugins();

}  // namespace sim::detail
