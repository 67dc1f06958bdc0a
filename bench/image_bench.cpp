// Writing a rendered frame as PNG (WriteImage: encode, write, fsync, rename), with the
// compression Lancer uses (zlib's run-length strategy, level 1) against the one it used before
// (zlib level 3, default strategy) in the same run. The frames are those of the end-to-end
// comparison, 800x600: Annex A (smooth colours, large flat areas) and a grid of 1000 spheres
// (noisy highlights and shadows), rendered once at start-up. Reports bytes/s of pixels and
// the file size. BM_EncodePng: the encoding alone on 1 thread against 2 (wall time).
#include <benchmark/benchmark.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "lang/load_scene.h"
#include "render/image_io.h"
#include "render/png_writer.h"
#include "render/renderer.h"

namespace {

using namespace lancer;

// The 10^3 grid of bench/e2e/grid_scene, written the same way.
std::string GridScene() {
  std::string text =
      "ambient 0.2\ncamera angle 0.8 end\nput light rotation -0.6,0,0.4 intensity 0.8 end\n"
      "put plane rotation 0,0,0 shift -2.5 kd 0.8 ks 0.2 phong 5 color 200,200,200 end\n";
  const int colours[6][3] = {{230, 80, 60},  {240, 200, 60}, {80, 200, 90},
                             {70, 140, 230}, {180, 90, 220}, {230, 230, 230}};
  char line[200];
  for (int i = 0; i < 1000; ++i) {
    const int* c = colours[(i % 10 + i / 10) % 6];
    std::snprintf(line, sizeof line,
                  "put sphere center %g,%g,%g radius 0.35 kd 0.8 ks 0.3 phong 20 color %d,%d,%d "
                  "end\n",
                  i % 10 - 4.5, i / 10 % 10 - 2.0, 11.0 + i / 100, c[0], c[1], c[2]);
    text += line;
  }
  return text;
}

std::string AnnexA() {
  std::ifstream file(LANCER_SOURCE_DIR "/examples/annex-a.scn");
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

render::Image Frame(const std::string& text) {
  const lang::SourceFile source("bench.scn", text);
  const lang::LoadResult result = lang::LoadScene(source, {}, {});
  if (!result.scene) return {};
  render::RenderOptions options;
  options.width = 800;
  options.height = 600;
  options.samples_per_pixel = 1;
  options.depth = 5;
  return render::Render(*result.scene, options, nullptr, {}, nullptr);
}

const render::Image& Frames(int which) {
  static const render::Image frames[2] = {Frame(AnnexA()), Frame(GridScene())};
  return frames[which];
}

// Args: 0 Annex A, 1 the grid; 0 zlib at level 3, 1 Lancer's run-length deflate (the default).
void BM_WritePng(benchmark::State& state) {
  const render::Image& image = Frames(static_cast<int>(state.range(0)));
  if (image.rgb.empty()) {
    state.SkipWithError("the scene does not load");
    return;
  }
  render::WriteTesting testing;
  testing.png_run_length = state.range(1) == 1;
  const render::WriteTesting previous = render::SetWriteTesting(testing);
  const std::string path = "/tmp/lancer_image_bench_" + std::to_string(getpid()) + ".png";
  for (auto _ : state) {
    if (render::WriteImage(path, image)) state.SkipWithError("cannot write the image");
  }
  struct stat info {};
  if (stat(path.c_str(), &info) == 0) state.counters["file_KB"] = info.st_size / 1024.0;
  std::remove(path.c_str());
  render::SetWriteTesting(previous);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * image.rgb.size()));
}
BENCHMARK(BM_WritePng)
    ->ArgNames({"scene", "rle"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

// Encoding alone (EncodePng, into memory), the rows deflated in 1 or 2 bands on as many
// threads. Args: 0 Annex A, 1 the grid; threads.
void BM_EncodePng(benchmark::State& state) {
  const render::Image& image = Frames(static_cast<int>(state.range(0)));
  if (image.rgb.empty()) {
    state.SkipWithError("the scene does not load");
    return;
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string png = render::EncodePng(image, {.threads = static_cast<int>(state.range(1))});
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["file_KB"] = static_cast<double>(bytes) / 1024.0;
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * image.rgb.size()));
}
BENCHMARK(BM_EncodePng)
    ->ArgNames({"scene", "threads"})
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
