#pragma once

#include <string>
#include <string_view>

// File names written in scenes (include "…", image and mesh files): a relative name is
// relative to the folder of the scene file that writes it, not to the current folder.
namespace lancer::lang {

// The folder part of a file name: "scenes/a.scn" -> "scenes", "a.scn" -> ".", "/a.scn" -> "/".
std::string FolderOf(std::string_view file);
// `path` as named from a scene file called `scene_file`: unchanged when absolute (or empty),
// else joined to the scene file's folder ("scenes/a.scn", "tex/wood.png" -> "scenes/tex/wood.png").
std::string ResolveFromScene(std::string_view scene_file, std::string_view path);

}  // namespace lancer::lang
