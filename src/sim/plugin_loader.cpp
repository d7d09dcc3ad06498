// swarmsim host internals — loading plugin libraries (see plugin_loader.h).
//
// 1. annevo::readFile (annevo/files.h): a regular file (a FIFO, a device or
//    a folder is refused by name, before it is opened), read whole, at most
//    kMaxPluginBytes;
// 2. hash the bytes (SHA-256);
// 3. libelf on those bytes: ELF, this machine's class and e_machine, ET_DYN,
//    a .dynsym (SHT_DYNSYM) section defining CreatePluginEntryPoint as a
//    global function;
// 4. dlopen, dlsym, call the entry point.
#include "plugin_loader.h"

#include <dlfcn.h>
#include <elf.h>
#include <gelf.h>
#include <libelf.h>

#include <cstring>
#include <map>
#include <mutex>

#include "annevo/error.h"
#include "annevo/files.h"
#include "file_hash.h"

namespace sim::detail {

namespace {

constexpr std::uintmax_t kMaxPluginBytes = std::uintmax_t{1} << 30;  // 1 GiB: far above any plugin

#if defined(__x86_64__)
constexpr int kMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr int kMachine = EM_AARCH64;
#elif defined(__i386__)
constexpr int kMachine = EM_386;
#elif defined(__arm__)
constexpr int kMachine = EM_ARM;
#else
constexpr int kMachine = -1;  // not checked
#endif
constexpr int kClass = sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32;

const char* kExpectedPlugin = "a plugin: an ELF shared library (.so) built against the swarmsim SDK";

// The plugin's bytes, read by the one file reader (annevo/files.h: a regular
// file, checked before it is opened), at most 1 GiB; its errors name the
// scenario line that named the plugin.
std::string readPlugin(const std::string& path, const std::string& file, int line) {
  try {
    return annevo::readFile(path, kExpectedPlugin, kMaxPluginBytes);
  } catch (const annevo::UserError& e) {
    throw annevo::UserError("plugin library '" + path + "': " + e.message(), file, line);
  }
}

// Step 3 on the bytes read; "" when they are a plugin, else what is wrong.
std::string elfProblem(std::string& bytes) {
  if (elf_version(EV_CURRENT) == EV_NONE) return "libelf is unusable";
  Elf* elf = elf_memory(bytes.data(), bytes.size());
  if (!elf) return "is not an ELF file";
  struct Closer {
    Elf* e;
    ~Closer() { elf_end(e); }
  } closer{elf};
  if (elf_kind(elf) != ELF_K_ELF) return "is not an ELF file (" + std::to_string(bytes.size()) + " bytes)";
  GElf_Ehdr eh;
  if (!gelf_getehdr(elf, &eh)) return "has no readable ELF header";
  if (gelf_getclass(elf) != kClass)
    return std::string("is a ") + (gelf_getclass(elf) == ELFCLASS64 ? "64" : "32") + "-bit ELF file, this host is " +
           (kClass == ELFCLASS64 ? "64" : "32") + "-bit";
  if (kMachine >= 0 && eh.e_machine != kMachine)
    return "is built for another architecture (ELF machine " + std::to_string(eh.e_machine) + ")";
  if (eh.e_type != ET_DYN)
    return eh.e_type == ET_EXEC ? "is an executable, not a shared library" : "is not an ELF shared object";
  bool dynsym = false;
  for (Elf_Scn* scn = elf_nextscn(elf, nullptr); scn; scn = elf_nextscn(elf, scn)) {
    GElf_Shdr sh;
    if (!gelf_getshdr(scn, &sh) || sh.sh_type != SHT_DYNSYM) continue;
    dynsym = true;
    Elf_Data* data = elf_getdata(scn, nullptr);
    if (!data || sh.sh_entsize == 0) return "has an unreadable dynamic symbol table";
    const std::size_t count = sh.sh_size / sh.sh_entsize;
    for (std::size_t i = 0; i < count; ++i) {
      GElf_Sym sym;
      if (!gelf_getsym(data, static_cast<int>(i), &sym)) return "has an unreadable dynamic symbol table";
      const char* name = elf_strptr(elf, sh.sh_link, sym.st_name);
      if (!name || std::strcmp(name, kPluginEntrySymbol) != 0) continue;
      if (sym.st_shndx == SHN_UNDEF) continue;  // imported, not defined here
      if (GELF_ST_TYPE(sym.st_info) != STT_FUNC)
        return std::string("defines ") + kPluginEntrySymbol + ", but not as a function";
      if (GELF_ST_BIND(sym.st_info) == STB_LOCAL) return std::string("defines ") + kPluginEntrySymbol + " only locally";
      return "";
    }
  }
  if (!dynsym) return "has no dynamic symbol table";
  return std::string("does not export ") + kPluginEntrySymbol +
         " (its dynamic symbol table lacks it; nothing of it was run); expected extern \"C\" "
         "sim::PluginEntryPointBase* CreatePluginEntryPoint() (see include/sim/plugin.h, SWARMSIM_PLUGIN)";
}

struct Registry {
  std::mutex mutex;
  std::map<std::string, PluginEntryPointBase*> entries;
  std::vector<LoadedPlugin> order;
};
Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

std::string checkPluginFile(const std::string& path, const std::string& file, int line) {
  std::string bytes = readPlugin(path, file, line);
  const std::string sha = annevo::run::sha256Hex(bytes.data(), bytes.size());
  if (const std::string problem = elfProblem(bytes); !problem.empty()) {
    const bool full = problem.rfind("does not export", 0) == 0;
    throw annevo::UserError(
        "plugin library '" + path + "' " + problem + (full ? "" : std::string("; expected ") + kExpectedPlugin), file,
        line);
  }
  return sha;
}

PluginEntryPointBase* loadPluginLibrary(const std::string& path, const std::string& file, int line) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  if (auto it = r.entries.find(path); it != r.entries.end()) return it->second;
  const std::string sha = checkPluginFile(path, file, line);
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw annevo::UserError("cannot load plugin library '" + path + "': " + (why ? why : "unknown error") +
                                "; expected a shared library built against the swarmsim SDK",
                            file, line);
  }
  dlerror();
  void* symbol = dlsym(handle, kPluginEntrySymbol);
  if (!symbol) {
    dlclose(handle);
    throw annevo::UserError("plugin library '" + path + "' does not export " + std::string(kPluginEntrySymbol) +
                                "; expected extern \"C\" sim::PluginEntryPointBase* CreatePluginEntryPoint() "
                                "(see include/sim/plugin.h, SWARMSIM_PLUGIN)",
                            file, line);
  }
  auto create = reinterpret_cast<CreatePluginEntryPointFn>(symbol);
  PluginEntryPointBase* entry = create();
  if (!entry) {
    throw annevo::UserError("plugin library '" + path + "': CreatePluginEntryPoint() returned null", file, line);
  }
  r.entries[path] = entry;
  r.order.push_back({path, sha});
  return entry;
}

std::vector<LoadedPlugin> loadedPlugins() {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  return r.order;
}

}  // namespace sim::detail
