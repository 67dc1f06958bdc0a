#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lancer::scene {

// An image a texture shows (`image "wood.png"`): 8-bit RGB pixels, row-major, top row first,
// as stored in the file (no gamma conversion: a byte b is the colour b / 255).
struct TextureImage {
  std::string path;  // as resolved from the scene file
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

}  // namespace lancer::scene
