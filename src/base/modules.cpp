#include "base/modules.h"

#include <dlfcn.h>
#include <unistd.h>

#include <vector>

namespace lancer::base {
namespace {

// The folders a module may be in: the installed layout relative to the binary, then the
// binary's own folder (the build tree).
std::vector<std::string> ModuleFolders() {
  char buffer[4096];
  const ssize_t length = ::readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (length <= 0) return {};
  const std::string binary(buffer, static_cast<std::size_t>(length));
  const std::string folder = binary.substr(0, binary.find_last_of('/'));
  return {folder + "/" + LANCER_MODULES_FROM_BINARY, folder};
}

}  // namespace

void* ModuleEntry(const std::string& file_name, const char* symbol, std::string& error,
                  bool global) {
  std::string tried;
  for (const std::string& folder : ModuleFolders()) {
    const std::string path = folder + "/" + file_name;
    if (::access(path.c_str(), R_OK) != 0) {
      tried += (tried.empty() ? "" : ", ") + folder;
      continue;
    }
    // Every symbol bound now: a module that does not fit fails here, not in mid-run.
    void* module = ::dlopen(path.c_str(), RTLD_NOW | (global ? RTLD_GLOBAL : RTLD_LOCAL));
    if (module == nullptr) {
      error = "cannot load " + path + ": " + ::dlerror();
      return nullptr;
    }
    void* entry = ::dlsym(module, symbol);
    if (entry == nullptr) error = path + " has no " + symbol;
    return entry;
  }
  error = "cannot find " + file_name + " (looked in " + tried + "); reinstall lancer";
  return nullptr;
}

}  // namespace lancer::base
