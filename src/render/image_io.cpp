#include "render/image_io.h"

#include <fcntl.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>

namespace lancer::render {
namespace {

enum class Format { kPng, kPpm, kUnknown };

std::string Lowercase(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

std::string Extension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return path.substr(dot);
}

Format FormatOf(const std::string& path) {
  const std::string extension = Lowercase(Extension(path));
  if (extension == ".png") return Format::kPng;
  if (extension == ".ppm") return Format::kPpm;
  return Format::kUnknown;
}

// The temporary of the write in progress, for RemoveTemporaryOnSignal: a fixed buffer and a
// lock-free flag, the only state a signal handler may touch.
char g_temporary_path[4096];
std::atomic<bool> g_temporary_exists{false};
static_assert(std::atomic<bool>::is_always_lock_free);
std::mutex g_write_mutex;

std::string CannotWrite(const std::string& path, const std::string& reason) {
  return "cannot write '" + path + "': " + reason;
}

// Writes the encoded image to `file`; returns an error reason or empty.
std::string Encode(std::FILE* file, Format format, const Image& image) {
  if (format == Format::kPpm) {
    if (std::fprintf(file, "P6\n%d %d\n255\n", image.width, image.height) < 0 ||
        std::fwrite(image.rgb.data(), 1, image.rgb.size(), file) != image.rgb.size())
      return std::strerror(errno);
    return "";
  }
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_stdio(&png, file, 0, image.rgb.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    return errno != 0 ? std::strerror(errno) : message;
  }
  return "";
}

}  // namespace

std::optional<std::string> WriteImage(const std::string& path, const Image& image) {
  const Format format = FormatOf(path);
  if (format == Format::kUnknown) {
    const std::string extension = Extension(path);
    return CannotWrite(path, extension.empty()
                                 ? "no extension (expected .png or .ppm)"
                                 : "unsupported extension '" + extension +
                                       "' (expected .png or .ppm)");
  }
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    return CannotWrite(path, "the image is empty or its pixel buffer has the wrong size");

  std::lock_guard<std::mutex> lock(g_write_mutex);
  const std::string temporary = path + ".tmp.XXXXXX";
  if (temporary.size() >= sizeof g_temporary_path)
    return CannotWrite(path, std::strerror(ENAMETOOLONG));
  std::memcpy(g_temporary_path, temporary.c_str(), temporary.size() + 1);
  errno = 0;
  const int fd = mkstemp(g_temporary_path);
  if (fd < 0) return CannotWrite(path, std::strerror(errno));
  g_temporary_exists.store(true);

  auto fail = [&](const std::string& reason) {
    unlink(g_temporary_path);
    g_temporary_exists.store(false);
    return CannotWrite(path, reason);
  };
  // mkstemp creates the file readable by its owner only; an image is for everyone to read.
  fchmod(fd, 0644);
  std::FILE* file = fdopen(fd, "wb");
  if (file == nullptr) {
    const std::string reason = std::strerror(errno);
    close(fd);
    return fail(reason);
  }
  errno = 0;
  std::string reason = Encode(file, format, image);
  if (reason.empty() && std::fflush(file) != 0) reason = std::strerror(errno);
  if (reason.empty() && fsync(fileno(file)) != 0) reason = std::strerror(errno);
  if (std::fclose(file) != 0 && reason.empty()) reason = std::strerror(errno);
  if (!reason.empty()) return fail(reason);
  if (std::rename(g_temporary_path, path.c_str()) != 0) return fail(std::strerror(errno));
  g_temporary_exists.store(false);
  return std::nullopt;
}

void RemoveTemporaryOnSignal() {
  if (g_temporary_exists.exchange(false)) unlink(g_temporary_path);
}

std::optional<Image> ReadImage(const std::string& path, std::string* error) {
  auto failure = [&](const std::string& reason) -> std::optional<Image> {
    if (error != nullptr) *error = "cannot read '" + path + "': " + reason;
    return std::nullopt;
  };
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return failure(std::strerror(errno));
  unsigned char magic[8] = {};
  const std::size_t got = std::fread(magic, 1, sizeof magic, file);
  Image image;
  if (got == sizeof magic && png_sig_cmp(magic, 0, sizeof magic) == 0) {
    std::rewind(file);
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_stdio(&png, file)) {
      std::fclose(file);
      return failure(png.message);
    }
    png.format = PNG_FORMAT_RGB;
    image.width = static_cast<int>(png.width);
    image.height = static_cast<int>(png.height);
    image.rgb.resize(PNG_IMAGE_SIZE(png));
    if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
      const std::string message = png.message;
      png_image_free(&png);
      std::fclose(file);
      return failure(message);
    }
    std::fclose(file);
    return image;
  }
  if (got >= 2 && magic[0] == 'P' && magic[1] == '6') {
    std::rewind(file);
    int width = 0, height = 0, maxval = 0;
    if (std::fscanf(file, "P6 %d %d %d", &width, &height, &maxval) != 3 || width <= 0 ||
        height <= 0 || maxval != 255 || std::fgetc(file) == EOF) {
      std::fclose(file);
      return failure("malformed PPM header (expected 'P6 width height 255')");
    }
    image.width = width;
    image.height = height;
    image.rgb.resize(static_cast<std::size_t>(width) * height * 3);
    const std::size_t read = std::fread(image.rgb.data(), 1, image.rgb.size(), file);
    std::fclose(file);
    if (read != image.rgb.size()) return failure("truncated PPM pixel data");
    return image;
  }
  std::fclose(file);
  return failure("not a PNG or binary PPM (P6) file");
}

}  // namespace lancer::render
