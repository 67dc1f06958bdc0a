#pragma once

#include <string>

namespace lancer::base {

// Parts of the program that need heavy libraries (the HTTP server of `lancer watch`, MPI) are
// shared objects loaded when first used, so that every other command starts without mapping
// and relocating those libraries. They live next to the binary in the build tree, and in
// <libdir>/lancer when installed.

// The entry point `symbol` of the module `file_name` (e.g. "lancer-http.so"), loading it on
// first use; null with `error` set when it cannot be found or loaded. `global`: the module's
// symbols (and its libraries') are visible to the libraries loaded after it.
void* ModuleEntry(const std::string& file_name, const char* symbol, std::string& error,
                  bool global = false);

}  // namespace lancer::base
