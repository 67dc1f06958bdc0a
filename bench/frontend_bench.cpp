// The front end (lex + parse + check + evaluate) on generated scenes, as LoadScene runs it.
// Reports bytes/s (MB/s) and objects/s; docs/performance.md quotes the figures. Real time:
// LoadScene works on a thread of its own (a large stack for deep recursion).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "lang/flat_put.h"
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

// The lines grid_scene writes for the end-to-end comparison (bench/e2e): negative
// coordinates, six properties.
std::string GridSpheres(int count) {
  std::string text =
      "ambient 0.2\ncamera angle 0.8 end\nput light rotation -0.6,0,0.4 intensity 0.8 end\n";
  char line[160];
  for (int i = 0; i < count; ++i) {
    std::snprintf(
        line, sizeof line,
        "put sphere center %g,%g,%g radius 0.35 kd 0.8 ks 0.3 phong 20 color %d,80,60 end\n",
        i % 100 - 49.5, i / 100 % 100 - 10.5, 110.0 + i / 10000, 40 + i % 6 * 30);
    text += line;
  }
  return text;
}

// The same number of spheres put by a 'for' loop (as bench/frontend/instructions.sh's).
std::string LoopSpheres(int count) {
  return "ambient 0.2\ncamera distance 1 angle 0.8 end\nput light intensity 0.8 end\n"
         "for i = 0 to " +
         std::to_string(count - 1) +
         "\n"
         "  put sphere center (i - floor(i / 100) * 100) * 0.01, (floor(i / 100) - floor(i / "
         "10000) * 100) * 0.01, 3 + floor(i / 10000) * 0.01 radius 0.004 kd 0.9 ks 0.1 phong 10 "
         "color 40 + (i - floor(i / 3) * 3) * 100, 40, 40 end\n"
         "end\n";
}

void Load(benchmark::State& state, const std::string& text,
          const lancer::lang::LoadOptions& options = {}) {
  lancer::lang::SourceFile source("bench.scn", text);
  std::size_t objects = 0;
  for (auto _ : state) {
    const lancer::lang::LoadResult result = lancer::lang::LoadScene(source, {}, options);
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
// The flat files without the fast path for literal blocks (lang/flat_put.h): every line
// parsed, checked and run, the baseline of the two above in the same run.
lancer::lang::LoadOptions GeneralPath() {
  lancer::lang::LoadOptions options;
  options.flat_fast_path = false;
  return options;
}
void BM_LoadFlatSpheresGeneralPath(benchmark::State& state) {
  Load(state, FlatSpheres(static_cast<int>(state.range(0))), GeneralPath());
}
void BM_LoadGridSpheres(benchmark::State& state) {
  Load(state, GridSpheres(static_cast<int>(state.range(0))));
}
void BM_LoadGridSpheresGeneralPath(benchmark::State& state) {
  Load(state, GridSpheres(static_cast<int>(state.range(0))), GeneralPath());
}
void BM_LoadRecursiveSpheres(benchmark::State& state) {
  Load(state, RecursiveSpheres(static_cast<int>(state.range(0))));
}
void BM_LoadLoopSpheres(benchmark::State& state) {
  Load(state, LoopSpheres(static_cast<int>(state.range(0))));
}
// The loop on one thread (no second thread for its later iterations, lang/
// interpreter_parallel.cpp), the baseline of BM_LoadLoopSpheres in the same run.
void BM_LoadLoopSpheresOneThread(benchmark::State& state) {
  lancer::lang::LoadOptions options;
  options.threads = 1;
  Load(state, LoopSpheres(static_cast<int>(state.range(0))), options);
}
// The loop with its arithmetic evaluated by walking the trees (no lang/number_program.h), the
// baseline of BM_LoadLoopSpheres in the same run.
void BM_LoadLoopSpheresTreeWalk(benchmark::State& state) {
  lancer::lang::LoadOptions options;
  options.number_programs = false;
  Load(state, LoopSpheres(static_cast<int>(state.range(0))), options);
}

// The fast path's reading of the grid's blocks alone (lang/flat_put.h), on one thread: /1 as
// the loader reads them (ScanFlatPut: each block by the pattern of the one before, its numbers
// only), /0 word by word (ScanFlatPutByWords), the baseline in the same run.
void BM_ScanFlatPut(benchmark::State& state) {
  using namespace lancer::lang;
  const std::string text = GridSpheres(100000);
  const Interner interner;
  const Limits limits;
  std::vector<std::uint32_t> froms;
  for (std::size_t at = text.find("put sphere"); at != std::string::npos;
       at = text.find("put sphere", at + 1))
    froms.push_back(static_cast<std::uint32_t>(at + 10));
  const bool pattern = state.range(0) != 0;
  FlatPut put;
  for (auto _ : state) {
    for (const std::uint32_t from : froms) {
      const bool ok =
          pattern ? ScanFlatPut(text, from, ObjectKind::kSphere, interner, limits, put)
                  : ScanFlatPutByWords(text, from, ObjectKind::kSphere, interner, limits, put);
      if (!ok) state.SkipWithError("a grid line is not read");
      benchmark::DoNotOptimize(put.properties[0].values[0]);
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.counters["blocks/s"] = benchmark::Counter(
      static_cast<double>(froms.size() * state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_ScanFlatPut)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadFlatSpheres)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadFlatSpheresGeneralPath)
    ->Arg(1000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_LoadGridSpheres)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadGridSpheresGeneralPath)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadLoopSpheres)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadLoopSpheresOneThread)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadLoopSpheresTreeWalk)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadRecursiveSpheres)
    ->Arg(1000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
