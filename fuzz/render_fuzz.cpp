// Fuzzes the front end and the renderer together: whatever scene comes out of a fuzzed file
// is rendered at a tiny size, so that odd but valid scenes (huge, tiny, degenerate shapes,
// coincident planes, lights at grazing angles) cannot crash the renderer. Each is rendered a
// second time with its shadow rays toward lights at infinity walking the sphere tree instead
// of the grids across the lights (RenderOptions::shadow_grid): the images must be the same.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_limits.h"
#include "lang/load_scene.h"
#include "render/renderer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const lancer::lang::Limits limits = lancer::fuzz::SmallLimits();
  const lancer::lang::SourceFile source("fuzz.scn",
                                        std::string(reinterpret_cast<const char*>(data), size));
  const lancer::lang::LoadResult result = lancer::lang::LoadScene(source, limits);
  if (!result.scene) return 0;
  lancer::render::RenderOptions options;
  options.width = 8;
  options.height = 6;
  options.samples_per_pixel = 1;
  options.threads = 1;
  options.depth = 3;
  const lancer::render::Image image =
      lancer::render::Render(*result.scene, options, nullptr, {}, nullptr);
  if (image.rgb.size() != static_cast<std::size_t>(8 * 6 * 3)) __builtin_trap();
  options.shadow_grid = false;
  const lancer::render::Image walked =
      lancer::render::Render(*result.scene, options, nullptr, {}, nullptr);
  if (walked.rgb != image.rgb) __builtin_trap();
  return 0;
}
