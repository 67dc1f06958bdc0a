#include "dist/work.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include "dist/launch.h"

namespace lancer::dist {
namespace {

// How many units cover each pixel of each frame: exactly one, for every cut.
void ExpectEachPixelOnce(const std::vector<Unit>& units, int frames, int width, int height) {
  std::vector<int> cover(static_cast<std::size_t>(frames) * width * height, 0);
  for (std::size_t i = 0; i < units.size(); ++i) {
    const Unit& unit = units[i];
    EXPECT_EQ(unit.id, static_cast<int>(i));
    for (int y = unit.rect.y0; y < unit.rect.y1; ++y)
      for (int x = unit.rect.x0; x < unit.rect.x1; ++x)
        ++cover[(static_cast<std::size_t>(unit.frame) * height + y) * width + x];
  }
  for (int count : cover) ASSERT_EQ(count, 1);
}

TEST(WorkQueue, WholeFramesWhenThereAreEnoughElseTiles) {
  // One worker, or two frames per worker: one unit per frame.
  EXPECT_EQ(CutIntoUnits(1, 800, 600, 1).size(), 1u);
  EXPECT_EQ(CutIntoUnits(6, 64, 48, 3).size(), 6u);
  // A still on two ranks: at least eight tiles each.
  const std::vector<Unit> still = CutIntoUnits(1, 800, 600, 2);
  EXPECT_GE(still.size(), 16u);
  ExpectEachPixelOnce(still, 1, 800, 600);
  ExpectEachPixelOnce(CutIntoUnits(2, 70, 50, 3), 2, 70, 50);
  ExpectEachPixelOnce(CutIntoUnits(1, 1, 1, 4), 1, 1, 1);
  ExpectEachPixelOnce(CutIntoUnits(5, 3840, 2160, 64), 5, 3840, 2160);
  // No frame left (a --resume of a finished animation): no unit, on any number of workers
  // (two ranks divided by the zero frames: SIGFPE).
  for (int workers : {1, 2, 3}) EXPECT_TRUE(CutIntoUnits(0, 240, 180, workers).empty());
}

TEST(WorkQueue, HandsOutInOrderAndAssemblesEachFrameWhenComplete) {
  const int width = 40, height = 20;
  std::vector<Unit> units = CutIntoUnits(2, width, height, 4);
  ASSERT_GT(units.size(), 2u);
  WorkQueue queue(units, 2, width, height);
  std::vector<Unit> taken;
  while (std::optional<Unit> unit = queue.Take()) taken.push_back(*unit);
  ASSERT_EQ(taken.size(), units.size());
  // Back in reverse order; each pixel's value says where it is.
  int images = 0;
  for (auto it = taken.rbegin(); it != taken.rend(); ++it) {
    std::vector<std::uint8_t> pixels(it->rect.bytes());
    for (int y = 0; y < it->rect.height(); ++y)
      for (int x = 0; x < it->rect.width(); ++x)
        for (int c = 0; c < 3; ++c)
          pixels[(y * it->rect.width() + x) * 3 + c] =
              static_cast<std::uint8_t>(c == 0   ? it->rect.x0 + x
                                        : c == 1 ? it->rect.y0 + y
                                                 : it->frame);
    std::optional<render::Image> image = queue.Finish(*it, pixels.data());
    if (!image) continue;
    ++images;
    EXPECT_EQ(image->width, width);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const std::uint8_t* pixel = &image->rgb[(y * width + x) * 3];
        ASSERT_EQ(pixel[0], x);
        ASSERT_EQ(pixel[1], y);
        ASSERT_EQ(pixel[2], it->frame);
      }
    }
  }
  EXPECT_EQ(images, 2);
  EXPECT_EQ(queue.finished(), queue.units());
}

TEST(WorkQueue, StopHandsOutNothingMore) {
  WorkQueue queue(CutIntoUnits(3, 8, 8, 1), 3, 8, 8);
  EXPECT_EQ(queue.remaining(), 3);
  EXPECT_TRUE(queue.Take());
  EXPECT_EQ(queue.remaining(), 2);
  queue.Stop();
  EXPECT_EQ(queue.remaining(), 0);
  EXPECT_FALSE(queue.Take());
}

TEST(Launch, RankAndSizeComeFromTheLaunchersEnvironment) {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE", "PMI_RANK", "PMI_SIZE",
                           "PMIX_RANK", "OMPI_UNIVERSE_SIZE", "SLURM_PROCID", "SLURM_NTASKS"})
    unsetenv(name);
  EXPECT_EQ(DetectLaunch().size, 1);
  setenv("SLURM_PROCID", "2", 1);
  setenv("SLURM_NTASKS", "4", 1);
  EXPECT_EQ(DetectLaunch().rank, 2);
  EXPECT_EQ(DetectLaunch().size, 4);
  setenv("OMPI_COMM_WORLD_RANK", "1", 1);
  setenv("OMPI_COMM_WORLD_SIZE", "3", 1);
  EXPECT_EQ(DetectLaunch().rank, 1);  // mpirun's own variables first
  EXPECT_EQ(DetectLaunch().size, 3);
  setenv("OMPI_COMM_WORLD_SIZE", "three", 1);
  EXPECT_EQ(DetectLaunch().size, 4);  // not a number: the next launcher's
  for (const char* name :
       {"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE", "SLURM_PROCID", "SLURM_NTASKS"})
    unsetenv(name);
}

}  // namespace
}  // namespace lancer::dist
