#include "render/image_io.h"

#include <fcntl.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <mutex>

#include "render/png_writer.h"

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
// Guarded by g_write_mutex.
WriteTesting g_testing;

std::string CannotWrite(const std::string& path, const std::string& reason) {
  return "cannot write '" + path + "': " + reason;
}

// Writes the encoded image to `file`; returns an error reason or empty. The caller holds
// g_write_mutex.
std::string Encode(std::FILE* file, Format format, const Image& image) {
  if (format == Format::kPpm) {
    if (std::fprintf(file, "P6\n%d %d\n255\n", image.width, image.height) < 0 ||
        std::fwrite(image.rgb.data(), 1, image.rgb.size(), file) != image.rgb.size())
      return std::strerror(errno);
    return "";
  }
  if (image.width <= 0 || image.height <= 0) return "the image has no pixels";
  bool written = true;
  const bool encoded = WritePng(image, {.run_length = g_testing.png_run_length},
                                [&](const unsigned char* data, std::size_t size) {
                                  written = std::fwrite(data, 1, size, file) == size;
                                  return written;
                                });
  if (!written) return std::strerror(errno);
  if (!encoded) return "zlib could not compress the image";
  return "";
}

// One decimal header field of a PPM, skipping whitespace and '#' comments, and the single
// whitespace character after it; -1 if malformed.
int ReadPpmNumber(std::FILE* file) {
  int c = std::fgetc(file);
  for (;;) {
    if (c == '#') {
      while (c != '\n' && c != EOF) c = std::fgetc(file);
    } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      c = std::fgetc(file);
    } else {
      break;
    }
  }
  if (c < '0' || c > '9') return -1;
  long value = 0;
  while (c >= '0' && c <= '9') {
    value = value * 10 + (c - '0');
    if (value > 1 << 24) return -1;
    c = std::fgetc(file);
  }
  return static_cast<int>(value);
}

// Images read back (golden images, POV-Ray's output) are at most this large.
constexpr int kMaxReadSide = 1 << 15;
constexpr std::uint64_t kMaxReadPixels = std::uint64_t{1} << 28;

// Reads a PNG as 8-bit RGB, the stored values without gamma conversion; returns an error or "".
std::string ReadPng(std::FILE* file, Image* image) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return "out of memory";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "corrupt PNG data";
  }
  png_init_io(png, file);
  // A header may claim any size: refuse what no image of ours could be, rather than
  // allocate it.
  png_set_user_limits(png, kMaxReadSide, kMaxReadSide);
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  image->width = static_cast<int>(png_get_image_width(png, info));
  image->height = static_cast<int>(png_get_image_height(png, info));
  image->rgb.resize(static_cast<std::size_t>(image->width) * image->height * 3);
  // Row by row: no local object with a destructor lives across a possible longjmp.
  for (int pass = 0; pass < passes; ++pass)
    for (int j = 0; j < image->height; ++j)
      png_read_row(png, image->rgb.data() + static_cast<std::size_t>(j) * image->width * 3,
                   nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return "";
}

}  // namespace

namespace {

// WriteUnnamed's answer when the folder's file system has no unnamed files.
const std::string kNoUnnamedFiles = "\x01no O_TMPFILE";

// What goes into the file: writes to it, returns an error reason or "".
using Writer = std::function<std::string(std::FILE*)>;

// Writes into `fd` (which it closes), flushed and synced; an empty string on success.
std::string EncodeToDescriptor(int fd, const Writer& write, bool keep_open) {
  std::FILE* file = fdopen(keep_open ? dup(fd) : fd, "wb");
  if (file == nullptr) {
    const std::string reason = std::strerror(errno);
    if (!keep_open) close(fd);
    return reason;
  }
  errno = 0;
  std::string reason = write(file);
  if (reason.empty() && std::fflush(file) != 0) reason = std::strerror(errno);
  if (reason.empty() && fsync(fileno(file)) != 0) reason = std::strerror(errno);
  if (std::fclose(file) != 0 && reason.empty()) reason = std::strerror(errno);
  return reason;
}

void SyncFolder(const std::string& folder) {
  // Make the new name itself durable; a failure here no longer affects the file's contents.
  const int folder_fd = open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (folder_fd >= 0) {
    fsync(folder_fd);
    close(folder_fd);
  }
}

std::optional<std::string> WriteUnnamed(const std::string& path, const std::string& folder,
                                        const Writer& write) {
  const int fd = open(folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL) return kNoUnnamedFiles;
    return CannotWrite(path, std::strerror(errno));
  }
  const std::string reason = EncodeToDescriptor(fd, write, /*keep_open=*/true);
  if (!reason.empty()) {
    close(fd);
    return CannotWrite(path, reason);
  }
  char self[64];
  std::snprintf(self, sizeof self, "/proc/self/fd/%d", fd);
  // A new name is given in one step. An existing file is replaced through a short-lived
  // temporary name, then rename(), so that the old file stays whole until the new one is.
  if (linkat(AT_FDCWD, self, AT_FDCWD, path.c_str(), AT_SYMLINK_FOLLOW) == 0) {
    close(fd);
    return std::nullopt;
  }
  if (errno != EEXIST) {
    close(fd);
    return errno == ENOENT ? kNoUnnamedFiles : CannotWrite(path, std::strerror(errno));
  }
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string temporary =
        path + ".tmp." + std::to_string(getpid()) + "." + std::to_string(attempt);
    if (temporary.size() >= sizeof g_temporary_path) break;
    std::memcpy(g_temporary_path, temporary.c_str(), temporary.size() + 1);
    // The flag goes up only once the name is ours: on EEXIST it belongs to another file,
    // which a signal must not remove.
    if (linkat(AT_FDCWD, self, AT_FDCWD, g_temporary_path, AT_SYMLINK_FOLLOW) != 0) {
      if (errno == EEXIST) continue;
      break;
    }
    g_temporary_exists.store(true);
    if (g_testing.while_temporary_exists) g_testing.while_temporary_exists();
    close(fd);
    if (std::rename(g_temporary_path, path.c_str()) != 0) {
      const std::string failure = std::strerror(errno);
      unlink(g_temporary_path);
      g_temporary_exists.store(false);
      return CannotWrite(path, failure);
    }
    g_temporary_exists.store(false);
    return std::nullopt;
  }
  const std::string failure = std::strerror(errno);
  close(fd);
  return CannotWrite(path, failure);
}

std::optional<std::string> WriteNamed(const std::string& path, const Writer& write) {
  const std::string temporary = path + ".tmp.XXXXXX";
  if (temporary.size() >= sizeof g_temporary_path)
    return CannotWrite(path, std::strerror(ENAMETOOLONG));
  std::memcpy(g_temporary_path, temporary.c_str(), temporary.size() + 1);
  errno = 0;
  const int fd = mkstemp(g_temporary_path);
  if (fd < 0) return CannotWrite(path, std::strerror(errno));
  g_temporary_exists.store(true);
  if (g_testing.while_temporary_exists) g_testing.while_temporary_exists();
  const auto fail = [&](const std::string& reason) {
    unlink(g_temporary_path);
    g_temporary_exists.store(false);
    return CannotWrite(path, reason);
  };
  // mkstemp creates the file readable by its owner only; an image or a scene is for everyone
  // to read.
  fchmod(fd, 0644);
  const std::string reason = EncodeToDescriptor(fd, write, /*keep_open=*/false);
  if (!reason.empty()) return fail(reason);
  if (std::rename(g_temporary_path, path.c_str()) != 0) return fail(std::strerror(errno));
  g_temporary_exists.store(false);
  return std::nullopt;
}

// Writes `path` atomically (see WriteImage) with what `write` puts into the file.
std::optional<std::string> WriteAtomically(const std::string& path, const Writer& write) {
  std::lock_guard<std::mutex> lock(g_write_mutex);
  const std::size_t slash = path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  // First choice: an unnamed file in the target's folder (O_TMPFILE), given its name only once
  // it is complete. Even SIGKILL then leaves nothing behind: an unnamed file vanishes with
  // the process. Where the file system cannot do that, a named temporary (mkstemp) is used.
  std::optional<std::string> result =
      g_testing.unnamed_files ? WriteUnnamed(path, folder, write) : kNoUnnamedFiles;
  if (!result.has_value() || *result != kNoUnnamedFiles) {
    if (!result.has_value()) SyncFolder(folder);
    return result;
  }
  result = WriteNamed(path, write);
  if (!result.has_value()) SyncFolder(folder);
  return result;
}

}  // namespace

std::optional<std::string> WriteImage(const std::string& path, const Image& image) {
  const Format format = FormatOf(path);
  if (format == Format::kUnknown) {
    const std::string extension = Extension(path);
    return CannotWrite(path, extension.empty() ? "no extension (expected .png or .ppm)"
                                               : "unsupported extension '" + extension +
                                                     "' (expected .png or .ppm)");
  }
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    return CannotWrite(path, "the image is empty or its pixel buffer has the wrong size");
  return WriteAtomically(path, [&](std::FILE* file) { return Encode(file, format, image); });
}

std::optional<std::string> WriteFileAtomically(const std::string& path, std::string_view contents,
                                               unsigned mode) {
  return WriteAtomically(path, [&](std::FILE* file) -> std::string {
    // Before the file has its name: a private file is never readable by others on the way.
    if (fchmod(fileno(file), static_cast<mode_t>(mode)) != 0) return std::strerror(errno);
    if (std::fwrite(contents.data(), 1, contents.size(), file) != contents.size())
      return std::strerror(errno);
    return "";
  });
}

WriteTesting SetWriteTesting(const WriteTesting& testing) {
  std::lock_guard<std::mutex> lock(g_write_mutex);
  const WriteTesting previous = g_testing;
  g_testing = testing;
  return previous;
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
    std::string message = ReadPng(file, &image);
    std::fclose(file);
    if (!message.empty()) return failure(message);
    return image;
  }
  if (got >= 2 && magic[0] == 'P' && magic[1] == '6') {
    std::rewind(file);
    std::fgetc(file);
    std::fgetc(file);
    const int width = ReadPpmNumber(file), height = ReadPpmNumber(file);
    const int maxval = ReadPpmNumber(file);
    if (width <= 0 || height <= 0 || width > kMaxReadSide || height > kMaxReadSide ||
        static_cast<std::uint64_t>(width) * height > kMaxReadPixels || maxval != 255) {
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
