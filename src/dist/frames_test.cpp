#include "dist/frames.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace lancer::dist {
namespace {

TEST(Frames, ClockGoesFromZeroAtTheFirstFrameToOneAtTheLast) {
  EXPECT_EQ(FrameClock(0, 1), 0);
  EXPECT_EQ(FrameClock(0, 5), 0);
  EXPECT_EQ(FrameClock(1, 5), 0.25);
  EXPECT_EQ(FrameClock(4, 5), 1);
  EXPECT_EQ(FrameClock(1, 2), 1);
}

TEST(Frames, PatternsTakeOneFrameNumber) {
  EXPECT_EQ(CheckFramePattern("out/f-%04d.png"), std::nullopt);
  EXPECT_EQ(CheckFramePattern("%d.png"), std::nullopt);
  EXPECT_EQ(CheckFramePattern("100%%-%d.png"), std::nullopt);
  EXPECT_NE(CheckFramePattern("out.png"), std::nullopt);
  EXPECT_NE(CheckFramePattern("100%%.png"), std::nullopt);
  EXPECT_NE(CheckFramePattern("f-%4d.png"), std::nullopt);
  EXPECT_NE(CheckFramePattern("f-%s.png"), std::nullopt);
  EXPECT_NE(CheckFramePattern("f-%00d.png"), std::nullopt);
  EXPECT_NE(CheckFramePattern("f-%d-%02d.png"), std::nullopt);
  EXPECT_NE(CheckFramePattern("f-%"), std::nullopt);
  EXPECT_TRUE(HasFrameNumber("a%d"));
  EXPECT_TRUE(HasFrameNumber("a%s"));
  EXPECT_FALSE(HasFrameNumber("a%%b"));
}

TEST(Frames, PathsAreNumberedAsPrintfWould) {
  EXPECT_EQ(FramePath("out/f-%04d.png", 7), "out/f-0007.png");
  EXPECT_EQ(FramePath("out/f-%04d.png", 123456), "out/f-123456.png");
  EXPECT_EQ(FramePath("%d.png", 0), "0.png");
  EXPECT_EQ(FramePath("50%%/%02d.ppm", 3), "50%/03.ppm");
}

TEST(Frames, FoldersAreCreatedAsMkdirP) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("lancer_frames_" + std::to_string(getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  EXPECT_EQ(CreateFolders((root / "a/b/c/f-1.png").string()), std::nullopt);
  EXPECT_TRUE(fs::is_directory(root / "a/b/c"));
  EXPECT_FALSE(fs::exists(root / "a/b/c/f-1.png"));
  EXPECT_EQ(CreateFolders((root / "a/b/c/f-2.png").string()), std::nullopt);  // already there
  std::ofstream(root / "file") << "x";
  const std::optional<std::string> error = CreateFolders((root / "file/f.png").string());
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("cannot create folder"), std::string::npos) << *error;
  EXPECT_EQ(CreateFolders("f.png"), std::nullopt);  // the current folder
  fs::remove_all(root);
}

}  // namespace
}  // namespace lancer::dist
