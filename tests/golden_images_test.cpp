// Golden images: every scene in examples/ rendered small must match tests/golden/NAME.png.
// Tolerance: a pixel matches when each channel is within 2 levels of the golden one, and at
// least 99.5% of the pixels must match (this absorbs floating-point differences between
// compilers and CPUs at silhouettes and shadow edges, and nothing a person would notice).
// LANCER_UPDATE_GOLDEN=1 rewrites the golden images; look at them before committing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lang/load_scene.h"
#include "render/image_io.h"
#include "render/renderer.h"

namespace lancer {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr int kChannelTolerance = 2;
constexpr double kMatchingFraction = 0.995;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

render::Image RenderSmall(const fs::path& scene_path) {
  const lang::SourceFile source(scene_path.string(), ReadText(scene_path));
  const lang::LoadResult result = lang::LoadScene(source, {});
  EXPECT_TRUE(result.scene) << lang::RenderText(source, result.diagnostics, false);
  if (!result.scene) return {};
  render::RenderOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.samples_per_pixel = 4;
  return render::Render(*result.scene, options, nullptr, {}, nullptr);
}

TEST(GoldenImages, EveryExampleMatchesItsGoldenImage) {
  const fs::path root = LANCER_SOURCE_DIR;
  const bool update = std::getenv("LANCER_UPDATE_GOLDEN") != nullptr;
  int examples = 0;
  for (const auto& entry : fs::directory_iterator(root / "examples")) {
    if (entry.path().extension() != ".scn") continue;
    ++examples;
    SCOPED_TRACE(entry.path().filename().string());
    const render::Image image = RenderSmall(entry.path());
    ASSERT_EQ(image.rgb.size(), static_cast<std::size_t>(kWidth * kHeight * 3));
    const fs::path golden_path =
        root / "tests" / "golden" / (entry.path().stem().string() + ".png");
    if (update) {
      fs::create_directories(golden_path.parent_path());
      EXPECT_EQ(render::WriteImage(golden_path.string(), image), std::nullopt);
      continue;
    }
    std::string error;
    const std::optional<render::Image> golden = render::ReadImage(golden_path.string(), &error);
    ASSERT_TRUE(golden) << error << " (make one with LANCER_UPDATE_GOLDEN=1)";
    ASSERT_EQ(golden->width, kWidth);
    ASSERT_EQ(golden->height, kHeight);
    std::size_t matching = 0;
    int worst = 0;
    for (std::size_t p = 0; p < image.rgb.size(); p += 3) {
      int difference = 0;
      for (int c = 0; c < 3; ++c)
        difference = std::max(difference, std::abs(image.rgb[p + c] - golden->rgb[p + c]));
      worst = std::max(worst, difference);
      matching += difference <= kChannelTolerance;
    }
    const double fraction = static_cast<double>(matching) / (kWidth * kHeight);
    EXPECT_GE(fraction, kMatchingFraction) << "worst channel difference " << worst;
  }
  EXPECT_GE(examples, 6);
}

}  // namespace
}  // namespace lancer
