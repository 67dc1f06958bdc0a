#pragma once

#include <optional>
#include <string>

#include "scene/image.h"

namespace lancer::lang {

// Reads a PNG (libpng; any colour type, as 8-bit RGB, alpha dropped) for a texture. On failure
// returns std::nullopt and sets *error ("No such file or directory", "not a PNG file", …).
std::optional<scene::TextureImage> ReadTextureImage(const std::string& path, std::string* error);

}  // namespace lancer::lang
