// The front end (lex + parse + check + evaluate) on generated scenes, as LoadScene runs it.
// Reports bytes/s (MB/s) and objects/s; docs/performance.md quotes the figures. Real time:
// LoadScene works on a thread of its own (a large stack for deep recursion).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "lang/load_scene.h"

namespace {

// A flat grid of spheres, one `put sphere … end` per line, as exported scenes look.
std::string FlatSpheres(int count) {
  std::string text = "ambient 0.2\ncamera distance 1 angle 0.8 end\nput light intensity 0.8 end\n";
  char line[160];
  for (int i = 0; i < count; ++i) {
    std::snprintf(
        line, sizeof line,
        "put sphere center %.3f,%.3f,%.3f radius 0.004 kd 0.9 ks 0.1 phong 10 color %d,40,40 end\n",
        (i % 100) * 0.01, (i / 100 % 100) * 0.01, 3 + (i / 10000) * 0.01, 40 + i % 3 * 100);
    text += line;
  }
  return text;
}

// The same number of spheres made by recursion: the interpreter's share.
std::string RecursiveSpheres(int count) {
  return "proc row(entier n, flottant x)\n"
         "  if n > 0 then\n"
         "    put sphere center x, sin(x), 3 + cos(x) radius 0.01 color 200, 100, 50 end\n"
         "    row(n - 1, x + 0.001)\n"
         "  end\n"
         "end\n"
         "row(" +
         std::to_string(count) + ", 0)\n";
}

void Load(benchmark::State& state, const std::string& text) {
  lancer::lang::SourceFile source("bench.scn", text);
  std::size_t objects = 0;
  for (auto _ : state) {
    const lancer::lang::LoadResult result = lancer::lang::LoadScene(source, {});
    if (!result.scene) state.SkipWithError("the generated scene does not load");
    objects = result.scene ? result.scene->ObjectCount() : 0;
    benchmark::DoNotOptimize(objects);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.counters["objects/s"] = benchmark::Counter(
      static_cast<double>(objects * state.iterations()), benchmark::Counter::kIsRate);
}

void BM_LoadFlatSpheres(benchmark::State& state) {
  Load(state, FlatSpheres(static_cast<int>(state.range(0))));
}
void BM_LoadRecursiveSpheres(benchmark::State& state) {
  Load(state, RecursiveSpheres(static_cast<int>(state.range(0))));
}

BENCHMARK(BM_LoadFlatSpheres)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadRecursiveSpheres)
    ->Arg(1000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
