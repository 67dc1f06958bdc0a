// Compares two images pixel by pixel.
//
//   image_compare A B [--tolerance T] [--diff DIFF.png]
//
// A pixel's difference is the largest of its three channel differences (0..255). Prints one
// line: "pixels P identical I% within T W% max D off-by-1 O%", and with --diff writes an image
// whose pixels are black where the two agree within T and show the difference (amplified x16,
// channel by channel) elsewhere. Reads PNG or PPM (render::ReadImage: stored values, no gamma
// transform). Exit code 0 when both images are read and have the same size, 2 otherwise.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "render/image_io.h"

int main(int argc, char** argv) {
  std::string paths[2], diff_path;
  int tolerance = 4, path_count = 0;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--tolerance") == 0 && a + 1 < argc) {
      tolerance = std::atoi(argv[++a]);
    } else if (std::strcmp(argv[a], "--diff") == 0 && a + 1 < argc) {
      diff_path = argv[++a];
    } else if (path_count < 2) {
      paths[path_count++] = argv[a];
    } else {
      path_count = 3;
    }
  }
  if (path_count != 2) {
    std::fprintf(stderr, "usage: image_compare A B [--tolerance T] [--diff DIFF.png]\n");
    return 2;
  }
  std::string error;
  const std::optional<lancer::render::Image> a = lancer::render::ReadImage(paths[0], &error);
  if (!a) {
    std::fprintf(stderr, "image_compare: %s\n", error.c_str());
    return 2;
  }
  const std::optional<lancer::render::Image> b = lancer::render::ReadImage(paths[1], &error);
  if (!b) {
    std::fprintf(stderr, "image_compare: %s\n", error.c_str());
    return 2;
  }
  if (a->width != b->width || a->height != b->height) {
    std::fprintf(stderr, "image_compare: sizes differ: %dx%d and %dx%d\n", a->width, a->height,
                 b->width, b->height);
    return 2;
  }
  const long pixels = static_cast<long>(a->width) * a->height;
  long identical = 0, within = 0, off_by_one = 0;
  int worst = 0;
  lancer::render::Image diff{a->width, a->height,
                             lancer::UninitialisedVector<std::uint8_t>(pixels * 3, 0)};
  for (long p = 0; p < pixels; ++p) {
    int difference = 0;
    for (int c = 0; c < 3; ++c)
      difference = std::max(difference, std::abs(a->rgb[p * 3 + c] - b->rgb[p * 3 + c]));
    worst = std::max(worst, difference);
    identical += difference == 0;
    off_by_one += difference == 1;
    within += difference <= tolerance;
    if (difference > tolerance)
      for (int c = 0; c < 3; ++c)
        diff.rgb[p * 3 + c] = static_cast<std::uint8_t>(
            std::min(255, 16 * std::abs(a->rgb[p * 3 + c] - b->rgb[p * 3 + c])));
  }
  std::printf("pixels %ld identical %.3f%% within %d %.3f%% max %d off-by-1 %.3f%%\n", pixels,
              100.0 * identical / pixels, tolerance, 100.0 * within / pixels, worst,
              100.0 * off_by_one / pixels);
  if (!diff_path.empty()) {
    if (const std::optional<std::string> failure = lancer::render::WriteImage(diff_path, diff)) {
      std::fprintf(stderr, "image_compare: %s\n", failure->c_str());
      return 2;
    }
  }
  return 0;
}
