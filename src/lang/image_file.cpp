#include "lang/image_file.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace lancer::lang {

std::optional<scene::TextureImage> ReadTextureImage(const std::string& path, std::string* error) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    *error = std::strerror(errno);
    return std::nullopt;
  }
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  scene::TextureImage result;
  // The simplified API: it reads every colour type and bit depth into 8-bit RGB.
  bool ok = png_image_begin_read_from_stdio(&image, file) != 0;
  if (ok) {
    image.format = PNG_FORMAT_RGB;
    result.width = static_cast<int>(image.width);
    result.height = static_cast<int>(image.height);
    result.rgb.resize(PNG_IMAGE_SIZE(image));
    ok = png_image_finish_read(&image, nullptr, result.rgb.data(), 0, nullptr) != 0;
  }
  std::fclose(file);
  if (!ok || result.width <= 0 || result.height <= 0) {
    *error = std::string("not a readable PNG file (") +
             (image.message[0] != '\0' ? image.message : "empty image") + ")";
    png_image_free(&image);
    return std::nullopt;
  }
  result.path = path;
  return result;
}

}  // namespace lancer::lang
