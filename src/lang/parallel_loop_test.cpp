// Long top-level 'for' loops on two threads (lang/interpreter_parallel.cpp): the scene, the
// order of its shapes, its material ids and the diagnostics are those of one thread, whether
// the loop ends, fails in either half, runs past a limit, or outgrows what the second thread
// may record.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "lang/diagnostic.h"
#include "lang/load_scene.h"
#include "scene/dump.h"

namespace lancer::lang {
namespace {

// The LoadOptions of a test's loops on two threads. Without the takeover
// (LoadOptions::parallel_loop_takeover) unless asked: the first thread waits for the second, so
// that the second thread's share, which the tests check, depends on the loop alone (with it, on
// how fast each core is at the time).
struct Parallel {
  std::size_t record_bytes = std::size_t{64} << 20;
  bool takeover = false;
  std::uint64_t from_steps = 16;
};

LoadResult Load(const std::string& text, int threads, const Limits& limits = {},
                const Parallel& parallel = {}) {
  LoadOptions options;
  options.threads = threads;
  options.parallel_loops_from = parallel.from_steps;
  options.parallel_loop_record_bytes = parallel.record_bytes;
  options.parallel_loop_takeover = parallel.takeover;
  return LoadScene(SourceFile("test.scn", text), limits, options);
}

std::string Printed(const std::string& text, const LoadResult& result) {
  return RenderText(SourceFile("test.scn", text), result.diagnostics, /*color=*/false);
}

// Loads `text` on one thread and on two; expects the same diagnostics and scene, and returns
// the two-thread load.
LoadResult ExpectAsOneThread(const std::string& text, const Limits& limits = {},
                             const Parallel& parallel = {}) {
  const LoadResult one = Load(text, 1, limits, parallel);
  LoadResult two = Load(text, 2, limits, parallel);
  EXPECT_EQ(one.parallel_loops, 0u);
  EXPECT_EQ(Printed(text, two), Printed(text, one));
  EXPECT_EQ(two.scene.has_value(), one.scene.has_value());
  if (one.scene && two.scene) {
    EXPECT_EQ(scene::DumpScene(*two.scene), scene::DumpScene(*one.scene));
  }
  return two;
}

// Sphere k of the loop is at (k, 2k, 50) with colour k mod 3: the order and the material ids
// (each colour's id, first used in the first half, reused in the second) checked one by one.
TEST(ParallelLoop, PlacesTheSecondHalfInOrder) {
  const std::string text =
      "camera angle 0.8 end\n"
      "for i = 0 to 999\n"
      "  put sphere center i, 2 * i, 50 radius 0.25 color 10 + (i - floor(i / 3) * 3) * 100, 0, 0 "
      "end\n"
      "end\n";
  const LoadResult two = ExpectAsOneThread(text);
  ASSERT_TRUE(two.scene);
  EXPECT_EQ(two.parallel_loops, 1u);
  EXPECT_GT(two.second_thread_iterations, 300u);
  const scene::Scene& scene = *two.scene;
  ASSERT_EQ(scene.spheres.size(), 1000u);
  ASSERT_EQ(scene.materials.size(), 3u);
  for (int k = 0; k < 1000; ++k) {
    EXPECT_EQ(scene.spheres[k].center, (Vec3{1.0 * k, 2.0 * k, 50}));
    EXPECT_EQ(scene.spheres[k].material, static_cast<scene::MaterialId>(k % 3));
  }
  EXPECT_EQ(scene.materials[2].color.x, 210 / 255.0);
}

// Every kind of statement and value a body may have: lets, ifs, inner loops, a 'flottant'
// variable, a negative step, boxes, lights, transforms, CSG, vectors, built-in functions, a
// constant object; and puts behind the camera, each warned about as on one thread.
TEST(ParallelLoop, EveryStatementAPlaceableBodyMayHave) {
  const std::string text =
      "camera angle 0.8 end\n"
      "let ball = sphere center 0, 0, 0 radius 0.5 color 0, 200, 0 end\n"
      "for i = 300 to 0 step -1\n"
      "  let x = i * 0.1\n"
      "  if i - floor(i / 2) * 2 == 0 then\n"
      "    put box center x, 0, 20 length 0.05, 1, 1 color 255, 0, 0 end\n"
      "  else\n"
      "    put translate ball by [x, sin(x), 30] end\n"
      "  end\n"
      "  for j = 0 to 1\n"
      "    put intersection sphere center x, j, 40 radius 0.1 end, sphere center x, j + 0.1, 40 "
      "radius 0.1 end end\n"
      "  end\n"
      "  if i == 150 then put light position 0, 10, 0 intensity 0.5 end end\n"
      "  if i > 290 then put sphere center 0, 0, -5 - i radius 1 end end\n"
      "end\n"
      "for t = 0 to 10 step 0.1\n"
      "  put scale sphere center t, 0, 60 radius 0.2 end by 2 end\n"
      "end\n";
  const LoadResult two = ExpectAsOneThread(text);
  ASSERT_TRUE(two.scene) << Printed(text, two);
  EXPECT_EQ(two.parallel_loops, 2u);
  // 301 + 101 iterations; the second loop reaches 10 (0.1 * 100 within the slack).
  EXPECT_EQ(two.scene->boxes.size(), 151u);
  EXPECT_EQ(two.scene->lights.size(), 1u);
  EXPECT_EQ(two.scene->csgs.size(), 2u * 301);
  EXPECT_EQ(two.scene->spheres.size(), 150u + 10 + 101);  // the odd i's balls, the far ones, t
  int behind = 0;
  for (const Diagnostic& d : two.diagnostics) behind += d.kind == DiagnosticKind::BehindCamera;
  EXPECT_EQ(behind, 10);  // i = 291 … 300
}

// Loads a loop of 1,000 iterations of `body` as ExpectAsOneThread does; expects it to fail
// with `kind` first.
LoadResult ExpectFailing(const std::string& body, DiagnosticKind kind) {
  LoadResult two = ExpectAsOneThread("for i = 0 to 999\n  " + body + "\nend\n");
  EXPECT_FALSE(two.scene);
  EXPECT_FALSE(two.diagnostics.empty());
  if (!two.diagnostics.empty()) {
    EXPECT_EQ(two.diagnostics[0].kind, kind);
  }
  return two;
}

// A run-time error in the second half is found where one thread finds it: the iterations
// before it are placed from the recording, the failing one is run again on the first thread.
TEST(ParallelLoop, AnErrorInTheSecondHalfIsOneThreads) {
  const LoadResult two = ExpectFailing("put sphere center 0, 0, 5 + 1 / (i - 900) radius 1 end",
                                       DiagnosticKind::DivisionByZero);
  EXPECT_EQ(two.parallel_loops, 1u);
  // The second thread began past the middle and stopped at i = 900.
  EXPECT_GT(two.second_thread_iterations, 0u);
  EXPECT_LT(two.second_thread_iterations, 500u);
}

TEST(ParallelLoop, AnErrorInTheFirstHalfIsOneThreads) {
  const LoadResult two = ExpectFailing("put sphere center 0, 0, 5 radius 1 color 200 + i, 0, 0 end",
                                       DiagnosticKind::ColourOutOfRange);
  EXPECT_EQ(two.parallel_loops, 0u);
}

// The limits stop the loop where they stop it on one thread: the objects within the second
// half's recording, the steps when both halves together run past them.
TEST(ParallelLoop, TheLimitsStopItWhereTheyStopOneThread) {
  const std::string text =
      "for i = 0 to 999\n"
      "  put sphere center i, 0, 5 radius 0.5 end\n"
      "end\n";
  Limits objects;
  objects.max_objects = 700;
  const LoadResult two = ExpectAsOneThread(text, objects);
  ASSERT_FALSE(two.diagnostics.empty());
  EXPECT_EQ(two.diagnostics[0].kind, DiagnosticKind::TooManyObjects);
  EXPECT_EQ(two.parallel_loops, 0u);  // it failed while placing the recording
  Limits steps;
  steps.max_steps = 1500;  // each iteration: the loop's step and the put's
  const LoadResult stopped = ExpectAsOneThread(text, steps);
  ASSERT_FALSE(stopped.diagnostics.empty());
  EXPECT_EQ(stopped.diagnostics[0].kind, DiagnosticKind::TooManySteps);
  EXPECT_EQ(stopped.parallel_loops, 0u);
  steps.max_steps = 2001;  // the loop statement, then 2 a turn: just enough
  const LoadResult enough = ExpectAsOneThread(text, steps);
  ASSERT_TRUE(enough.scene);
  EXPECT_EQ(enough.scene->spheres.size(), 1000u);
  EXPECT_EQ(enough.parallel_loops, 1u);
}

// Past its budget the second thread stops at an iteration's end, and the first runs the rest.
TEST(ParallelLoop, TheFirstThreadRunsWhatTheSecondCouldNotRecord) {
  const std::string text =
      "for i = 0 to 9999\n"
      "  put sphere center i, 0, 5 radius 0.5 end\n"
      "  if i - floor(i / 100) * 100 == 0 then put box center i, 0, 5 length 1, 1, 1 end end\n"
      "end\n";
  const LoadResult two = ExpectAsOneThread(text, {}, {.record_bytes = 4096});
  ASSERT_TRUE(two.scene);
  EXPECT_EQ(two.parallel_loops, 1u);
  EXPECT_GT(two.second_thread_iterations, 0u);
  EXPECT_LT(two.second_thread_iterations, 200u);
  ASSERT_EQ(two.scene->spheres.size(), 10000u);
  ASSERT_EQ(two.scene->boxes.size(), 100u);
  for (int k = 0; k < 10000; ++k) EXPECT_EQ(two.scene->spheres[k].center.x, k);
  for (int b = 0; b < 100; ++b) EXPECT_EQ(two.scene->boxes[b].center.x, 100.0 * b);
}

// What decides it by default: the steps of the whole loop, an inner loop with constant bounds
// counted whole (100 x 100 spheres: ~20,000 steps; 1,000 spheres: ~2,000).
TEST(ParallelLoop, ALoopOfManyStepsByDefault) {
  LoadOptions options;
  options.threads = 2;
  const std::string nested =
      "for i = 0 to 99\n  for j = 0 to 99\n    put sphere center i, j, 50 radius 0.25 end\n"
      "  end\nend\n";
  const LoadResult grid = LoadScene(SourceFile("test.scn", nested), {}, options);
  ASSERT_TRUE(grid.scene);
  EXPECT_EQ(grid.parallel_loops, 1u);
  ASSERT_EQ(grid.scene->spheres.size(), 10000u);
  for (int k = 0; k < 10000; ++k) {
    EXPECT_EQ(grid.scene->spheres[k].center, (Vec3{1.0 * (k / 100), 1.0 * (k % 100), 50}));
  }
  const std::string short_loop =
      "for i = 0 to 999\n  put sphere center i, 0, 50 radius 0.25 end\nend\n";
  const LoadResult row = LoadScene(SourceFile("test.scn", short_loop), {}, options);
  ASSERT_TRUE(row.scene);
  EXPECT_EQ(row.parallel_loops, 0u);
  EXPECT_EQ(row.scene->spheres.size(), 1000u);
}

// With the takeover, the first thread stops the second once done with its own half and runs
// the rest itself. The second half here takes hundreds of times as long as the first (each of
// its iterations runs an inner loop of 500 steps), so the second thread is stopped well short
// of the end (it has ms of work left when the first is done, after a few us); the scene and the
// diagnostics are one thread's wherever it stopped, an error in the second half included. The
// inner loops (1,000 steps each) are below the threshold, the outer one above.
TEST(ParallelLoop, TheFirstThreadTakesOverOnceDone) {
  const std::string body =
      "  put sphere center i, 0, 50 radius 0.25 end\n"
      "  if i >= 1000 then\n"
      "    for j = 1 to 500\n      let s = sin(i + j)\n    end\n"
      "    put sphere center i, 1, 60 radius 0.25 end\n"
      "  end\n";
  const Parallel takeover{.takeover = true, .from_steps = 100'000};
  const std::string text = "camera angle 0.8 end\nfor i = 0 to 1999\n" + body + "end\n";
  const LoadResult two = ExpectAsOneThread(text, {}, takeover);
  ASSERT_TRUE(two.scene) << Printed(text, two);
  EXPECT_EQ(two.parallel_loops, 1u);
  // The second thread began at i = 1031 (the middle, 2000 / 2 + 2000 / 64) and was stopped.
  EXPECT_LT(two.second_thread_iterations, 2000u - 1031u);
  const scene::Scene& scene = *two.scene;
  ASSERT_EQ(scene.spheres.size(), 3000u);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(scene.spheres[k].center, (Vec3{1.0 * k, 0, 50}));
  for (int k = 1000; k < 2000; ++k) {
    const std::size_t first = 1000 + 2 * static_cast<std::size_t>(k - 1000);
    EXPECT_EQ(scene.spheres[first].center, (Vec3{1.0 * k, 0, 50}));
    EXPECT_EQ(scene.spheres[first + 1].center, (Vec3{1.0 * k, 1, 60}));
  }
  // An error late in the second half: found where one thread finds it, whether the second
  // thread reached it or not.
  const std::string failing = "for i = 0 to 1999\n" + body +
                              "  if i == 1990 then put sphere center 0, 0, 1 / (i - 1990) radius "
                              "1 end end\nend\n";
  const LoadResult failed = ExpectAsOneThread(failing, {}, takeover);
  EXPECT_FALSE(failed.scene);
  ASSERT_FALSE(failed.diagnostics.empty());
  EXPECT_EQ(failed.diagnostics[0].kind, DiagnosticKind::DivisionByZero);
}

// A body that calls a procedure or a function runs on one thread (the camera, the ambient
// light and the background are not allowed in a loop).
TEST(ParallelLoop, OtherBodiesRunOnOneThread) {
  const char* bodies[] = {
      "p(i)",
      "put sphere center f(i), 0, 5 radius 0.5 end",
  };
  for (const char* body : bodies) {
    SCOPED_TRACE(body);
    const std::string text =
        "proc p(entier i)\n  put sphere center i, 0, 5 radius 0.5 end\nend\n"
        "func f(entier i) : flottant\n  return i * 2.0\nend\n"
        "for i = 0 to 99\n  " +
        std::string(body) + "\nend\n";
    const LoadResult two = ExpectAsOneThread(text);
    EXPECT_TRUE(two.scene) << Printed(text, two);
    EXPECT_EQ(two.parallel_loops, 0u);
  }
}

}  // namespace
}  // namespace lancer::lang
