#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

// Finding the files that `include "…"` names.
namespace lancer::lang {

// The folder of the standard library shipped with Lancer (colors.scn, shapes.scn…): next to
// an installed binary (<prefix>/share/lancer/stdlib), else the source tree's (a binary of the
// build tree). Empty when neither exists.
std::string StandardLibraryFolder();

// Where an included file was found, and what identifies it however its path is spelled.
struct FoundFile {
  std::string path;
  std::uint64_t device = 0, inode = 0;
};

// Looks for `name` relative to the folder of `including` (a file name), then in each of
// `folders` in order, then in `standard_library` (when not empty). False when it is nowhere;
// `tried` then lists the folders looked in.
bool FindInclude(std::string_view name, std::string_view including,
                 const std::vector<std::string>& folders, const std::string& standard_library,
                 FoundFile& found, std::vector<std::string>& tried);

// "cannot find 'x.scn' to include; looked in 'scenes', 'lib' and the standard library; did
// you mean 'y.scn'?" (the last folder of `tried` is the standard library's when `standard`).
std::string IncludeNotFoundMessage(const std::string& name, const std::vector<std::string>& tried,
                                   bool standard);

// The identity of an existing file (device and inode); false when it cannot be known.
bool IdentifyFile(const std::string& path, FoundFile& found);

}  // namespace lancer::lang
