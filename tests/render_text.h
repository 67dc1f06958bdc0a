#pragma once

// What the tests that render a scene written inline share: load the text, render it small.
#include <gtest/gtest.h>

#include <string>

#include "lang/load_scene.h"
#include "render/renderer.h"

namespace lancer::testing {

struct SmallRender {
  int width = 64, height = 64;
  int samples_per_pixel = 1;
  int depth = 5;
  int threads = 1;
};

// The scene of `text` (a test failure, with the diagnostics, when it has errors; then an empty
// image) rendered as `how` says.
inline render::Image RenderText(const std::string& text, const SmallRender& how = {},
                                const std::string& name = "t.scn") {
  const lang::SourceFile source(name, text);
  const lang::LoadResult result = lang::LoadScene(source, {});
  EXPECT_TRUE(result.scene) << lang::RenderText(source, result.diagnostics, false);
  if (!result.scene) return {};
  render::RenderOptions options;
  options.width = how.width;
  options.height = how.height;
  options.samples_per_pixel = how.samples_per_pixel;
  options.threads = how.threads;
  options.depth = how.depth;
  return render::Render(*result.scene, options, nullptr, {}, nullptr);
}

struct Rgb {
  int r, g, b;
};

inline Rgb PixelAt(const render::Image& image, int column, int row) {
  const std::size_t at = static_cast<std::size_t>(row * image.width + column) * 3;
  return {image.rgb.at(at), image.rgb.at(at + 1), image.rgb.at(at + 2)};
}

}  // namespace lancer::testing
