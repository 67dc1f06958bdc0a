#include "render/image_io.h"

#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace lancer::render {
namespace {

// A fresh directory under the test's temporary folder, removed with everything in it at the
// end of the test.
class TemporaryDirectory {
 public:
  explicit TemporaryDirectory(const std::string& name) {
    const char* base = std::getenv("TEST_TMPDIR");
    path_ = std::string(base != nullptr ? base : "/tmp") + "/lancer_image_io_" + name + "_" +
            std::to_string(getpid());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directory(path_);
  }
  ~TemporaryDirectory() { std::filesystem::remove_all(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::vector<std::string> ListDirectory(const std::string& path) {
  std::vector<std::string> names;
  if (DIR* dir = opendir(path.c_str())) {
    while (dirent* entry = readdir(dir)) {
      const std::string name = entry->d_name;
      if (name != "." && name != "..") names.push_back(name);
    }
    closedir(dir);
  }
  return names;
}

std::string Contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

Image Gradient(int width, int height) {
  Image image{width, height,
              UninitialisedVector<std::uint8_t>(static_cast<std::size_t>(width) * height * 3, 0)};
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      std::uint8_t* p = &image.rgb[(static_cast<std::size_t>(j) * width + i) * 3];
      p[0] = static_cast<std::uint8_t>(i * 7);
      p[1] = static_cast<std::uint8_t>(j * 13);
      p[2] = static_cast<std::uint8_t>(i * j);
    }
  return image;
}

TEST(ImageIo, PngRoundTripsExactly) {
  const TemporaryDirectory temporary("png");
  const std::string& dir = temporary.path();
  const Image image = Gradient(37, 23);
  ASSERT_EQ(WriteImage(dir + "/a.png", image), std::nullopt);
  std::string error;
  const std::optional<Image> back = ReadImage(dir + "/a.png", &error);
  ASSERT_TRUE(back.has_value()) << error;
  EXPECT_EQ(back->width, 37);
  EXPECT_EQ(back->height, 23);
  EXPECT_EQ(back->rgb, image.rgb);
  EXPECT_EQ(ListDirectory(dir), std::vector<std::string>{"a.png"});
}

// Flat bands (what run-length coding is for) above rows of noise (what it is not for): both
// compressions, the run-length one and the one before it, give back every byte, and the flat
// image shrinks to a small fraction of its pixels.
TEST(ImageIo, PngCompressionsRoundTripFlatAndNoisyPixels) {
  const TemporaryDirectory temporary("png_compression");
  const std::string& dir = temporary.path();
  const int width = 400, height = 300;
  Image flat{width, height, UninitialisedVector<std::uint8_t>(std::size_t{width} * height * 3, 0)};
  for (std::size_t k = 0; k < flat.rgb.size(); ++k)
    flat.rgb[k] = k < flat.rgb.size() / 2 ? 200 : static_cast<std::uint8_t>(40 + k % 3);
  Image noisy = flat;
  std::uint32_t state = 12345;
  for (std::size_t k = 0; k < noisy.rgb.size() / 4; ++k) {
    state = state * 1664525u + 1013904223u;  // a linear congruential generator
    noisy.rgb[k] = static_cast<std::uint8_t>(state >> 24);
  }
  for (const bool run_length : {true, false}) {
    WriteTesting testing;
    testing.png_run_length = run_length;
    const WriteTesting previous = SetWriteTesting(testing);
    for (const Image* image : {&flat, &noisy}) {
      ASSERT_EQ(WriteImage(dir + "/a.png", *image), std::nullopt);
      std::string error;
      const std::optional<Image> back = ReadImage(dir + "/a.png", &error);
      ASSERT_TRUE(back.has_value()) << error;
      EXPECT_EQ(back->rgb, image->rgb) << "run length " << run_length;
    }
    ASSERT_EQ(WriteImage(dir + "/flat.png", flat), std::nullopt);
    EXPECT_LT(Contents(dir + "/flat.png").size(), flat.rgb.size() / 100) << run_length;
    SetWriteTesting(previous);
  }
}

TEST(ImageIo, PpmRoundTripsExactlyAndHasAP6Header) {
  const TemporaryDirectory temporary("ppm");
  const std::string& dir = temporary.path();
  const Image image = Gradient(5, 3);
  ASSERT_EQ(WriteImage(dir + "/a.PPM", image), std::nullopt);
  EXPECT_EQ(Contents(dir + "/a.PPM").substr(0, 11), "P6\n5 3\n255\n");
  std::string error;
  const std::optional<Image> back = ReadImage(dir + "/a.PPM", &error);
  ASSERT_TRUE(back.has_value()) << error;
  EXPECT_EQ(back->rgb, image.rgb);
}

TEST(ImageIo, ExtensionIsCaseInsensitive) {
  const TemporaryDirectory temporary("case");
  const std::string& dir = temporary.path();
  ASSERT_EQ(WriteImage(dir + "/b.PnG", Gradient(4, 4)), std::nullopt);
  EXPECT_TRUE(ReadImage(dir + "/b.PnG", nullptr).has_value());
}

TEST(ImageIo, UnknownExtensionIsAnError) {
  const TemporaryDirectory temporary("ext");
  const std::string& dir = temporary.path();
  EXPECT_EQ(
      WriteImage(dir + "/c.jpg", Gradient(4, 4)),
      "cannot write '" + dir + "/c.jpg': unsupported extension '.jpg' (expected .png or .ppm)");
  EXPECT_EQ(WriteImage(dir + "/c", Gradient(4, 4)),
            "cannot write '" + dir + "/c': no extension (expected .png or .ppm)");
  EXPECT_TRUE(ListDirectory(dir).empty());
}

TEST(ImageIo, MissingDirectoryIsReportedWithTheSystemReason) {
  const TemporaryDirectory temporary("missing");
  const std::string& dir = temporary.path();
  EXPECT_EQ(WriteImage(dir + "/no/such/d.png", Gradient(4, 4)),
            "cannot write '" + dir + "/no/such/d.png': No such file or directory");
  EXPECT_TRUE(ListDirectory(dir).empty());
}

TEST(ImageIo, FailedWriteLeavesTheExistingFileUntouchedAndNoTemporary) {
  const TemporaryDirectory temporary("atomic");
  const std::string& dir = temporary.path();
  const std::string path = dir + "/e.png";
  ASSERT_EQ(WriteImage(path, Gradient(8, 8)), std::nullopt);
  const std::string before = Contents(path);
  // A pixel buffer of the wrong size is refused before anything is written.
  const Image broken{8, 8, UninitialisedVector<std::uint8_t>(10, 0)};
  EXPECT_NE(WriteImage(path, broken), std::nullopt);
  EXPECT_EQ(Contents(path), before);
  EXPECT_EQ(ListDirectory(dir), std::vector<std::string>{"e.png"});
}

TEST(ImageIo, FailedRenameRemovesTheTemporary) {
  const TemporaryDirectory temporary("rename");
  const std::string& dir = temporary.path();
  // The target is a non-empty directory, so the final rename fails after the temporary is
  // fully written.
  const std::string target = dir + "/f.png";
  mkdir(target.c_str(), 0755);
  std::ofstream(target + "/keep") << "x";
  const std::optional<std::string> error = WriteImage(target, Gradient(8, 8));
  ASSERT_NE(error, std::nullopt);
  EXPECT_EQ(error->rfind("cannot write '" + target + "': ", 0), 0u) << *error;
  EXPECT_EQ(ListDirectory(dir), std::vector<std::string>{"f.png"});
  EXPECT_EQ(ListDirectory(target), std::vector<std::string>{"keep"});
}

TEST(ImageIo, SuccessfulWriteReplacesTheOldFile) {
  const TemporaryDirectory temporary("replace");
  const std::string& dir = temporary.path();
  const std::string path = dir + "/g.ppm";
  ASSERT_EQ(WriteImage(path, Gradient(2, 2)), std::nullopt);
  ASSERT_EQ(WriteImage(path, Gradient(3, 1)), std::nullopt);
  const std::optional<Image> back = ReadImage(path, nullptr);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->width, 3);
  struct stat info;
  ASSERT_EQ(stat(path.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0644u);
}

TEST(ImageIo, WriteFileAtomicallyWritesTheBytesWithTheirModeOnBothPaths) {
  const TemporaryDirectory temporary("bytes");
  const std::string path = temporary.path() + "/scene.scn";
  for (const bool unnamed : {true, false}) {
    WriteTesting testing;
    testing.unnamed_files = unnamed;
    const WriteTesting previous = SetWriteTesting(testing);
    ASSERT_EQ(WriteFileAtomically(path, "let a = 1\n", 0600), std::nullopt);
    EXPECT_EQ(Contents(path), "let a = 1\n");
    struct stat info;
    ASSERT_EQ(stat(path.c_str(), &info), 0);
    EXPECT_EQ(info.st_mode & 0777, 0600u) << unnamed;
    ASSERT_EQ(WriteFileAtomically(path, std::string("x\0y", 3)), std::nullopt);  // replaced
    EXPECT_EQ(Contents(path), std::string("x\0y", 3));
    ASSERT_EQ(stat(path.c_str(), &info), 0);
    EXPECT_EQ(info.st_mode & 0777, 0644u) << unnamed;
    EXPECT_EQ(ListDirectory(temporary.path()), std::vector<std::string>{"scene.scn"});
    SetWriteTesting(previous);
    std::filesystem::remove(path);
  }
}

TEST(ImageIo, WritesLeaveOnlyTheTargetBehind) {
  const TemporaryDirectory temporary("only_target");
  const std::string path = temporary.path() + "/g.png";
  ASSERT_EQ(WriteImage(path, Gradient(4, 3)), std::nullopt);  // a new name
  EXPECT_EQ(ListDirectory(temporary.path()), std::vector<std::string>{"g.png"});
  ASSERT_EQ(WriteImage(path, Gradient(5, 3)), std::nullopt);  // replacing a file
  EXPECT_EQ(ListDirectory(temporary.path()), std::vector<std::string>{"g.png"});
  EXPECT_EQ(ReadImage(path, nullptr)->width, 5);
}

// What the folder of the write in progress held while its temporary existed.
std::string g_watched_folder;
std::vector<std::string> g_seen_while_writing;
std::string g_old_contents_while_writing;
bool g_remove_as_a_signal_would = false;

void WatchTheTemporary() {
  g_seen_while_writing = ListDirectory(g_watched_folder);
  g_old_contents_while_writing = Contents(g_watched_folder + "/g.ppm");
  if (g_remove_as_a_signal_would) RemoveTemporaryOnSignal();
}

// Forces the path taken where the file system has no O_TMPFILE, and watches the temporary;
// restores the default at the end of the test.
class NamedTemporaryWrite {
 public:
  NamedTemporaryWrite(const std::string& folder, bool unnamed_files = false) {
    g_watched_folder = folder;
    g_seen_while_writing.clear();
    g_old_contents_while_writing.clear();
    g_remove_as_a_signal_would = false;
    previous_ = SetWriteTesting({unnamed_files, &WatchTheTemporary});
  }
  ~NamedTemporaryWrite() { SetWriteTesting(previous_); }

 private:
  WriteTesting previous_;
};

bool IsTemporaryOf(const std::string& name, const std::string& target) {
  return name.rfind(target + ".tmp.", 0) == 0;
}

TEST(ImageIo, WithoutUnnamedFilesANewImageGoesThroughANamedTemporary) {
  const TemporaryDirectory temporary("named_new");
  const NamedTemporaryWrite named(temporary.path());
  const std::string path = temporary.path() + "/g.png";
  ASSERT_EQ(WriteImage(path, Gradient(6, 4)), std::nullopt);
  ASSERT_EQ(g_seen_while_writing.size(), 1u);
  EXPECT_TRUE(IsTemporaryOf(g_seen_while_writing[0], "g.png")) << g_seen_while_writing[0];
  EXPECT_EQ(ListDirectory(temporary.path()), std::vector<std::string>{"g.png"});
  const std::optional<Image> back = ReadImage(path, nullptr);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->rgb, Gradient(6, 4).rgb);
  struct stat info;
  ASSERT_EQ(stat(path.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0644u);  // not mkstemp's 0600
}

TEST(ImageIo, WithoutUnnamedFilesTheOldImageStaysWholeUntilTheRename) {
  const TemporaryDirectory temporary("named_replace");
  const std::string path = temporary.path() + "/g.ppm";
  ASSERT_EQ(WriteImage(path, Gradient(2, 2)), std::nullopt);
  const std::string before = Contents(path);
  const NamedTemporaryWrite named(temporary.path());
  ASSERT_EQ(WriteImage(path, Gradient(3, 1)), std::nullopt);
  EXPECT_EQ(g_old_contents_while_writing, before);
  EXPECT_EQ(g_seen_while_writing.size(), 2u);
  EXPECT_EQ(ListDirectory(temporary.path()), std::vector<std::string>{"g.ppm"});
  EXPECT_EQ(ReadImage(path, nullptr)->width, 3);
}

// With unnamed files, replacing an existing image also passes through a short-lived name.
TEST(ImageIo, ReplacingAnImageKeepsTheOldOneWholeUntilTheRename) {
  const TemporaryDirectory temporary("unnamed_replace");
  const std::string path = temporary.path() + "/g.ppm";
  ASSERT_EQ(WriteImage(path, Gradient(2, 2)), std::nullopt);
  const std::string before = Contents(path);
  const NamedTemporaryWrite watched(temporary.path(), /*unnamed_files=*/true);
  ASSERT_EQ(WriteImage(path, Gradient(4, 1)), std::nullopt);
  EXPECT_EQ(g_old_contents_while_writing, before);
  EXPECT_EQ(ListDirectory(temporary.path()), std::vector<std::string>{"g.ppm"});
  EXPECT_EQ(ReadImage(path, nullptr)->width, 4);
}

// The signal handler's cleanup, run while the temporary exists: nothing is left, and the
// write reports that it could not finish.
TEST(ImageIo, RemoveTemporaryOnSignalRemovesTheTemporaryOfAWriteInProgress) {
  const TemporaryDirectory temporary("signal");
  const NamedTemporaryWrite named(temporary.path());
  g_remove_as_a_signal_would = true;
  const std::string path = temporary.path() + "/g.png";
  const std::optional<std::string> error = WriteImage(path, Gradient(4, 4));
  ASSERT_NE(error, std::nullopt);
  EXPECT_EQ(error->rfind("cannot write '" + path + "': ", 0), 0u) << *error;
  EXPECT_EQ(ListDirectory(temporary.path()), std::vector<std::string>{});
}

// Once a write is over, the handler must not remove a file that now has its old temporary's
// name.
TEST(ImageIo, RemoveTemporaryOnSignalWithoutAWriteIsHarmless) {
  const TemporaryDirectory temporary("harmless");
  std::string old_temporary;
  {
    const NamedTemporaryWrite named(temporary.path());
    ASSERT_EQ(WriteImage(temporary.path() + "/g.png", Gradient(4, 4)), std::nullopt);
    ASSERT_EQ(g_seen_while_writing.size(), 1u);
    old_temporary = temporary.path() + "/" + g_seen_while_writing[0];
  }
  std::ofstream(old_temporary) << "someone else's file";
  RemoveTemporaryOnSignal();
  RemoveTemporaryOnSignal();
  EXPECT_EQ(Contents(old_temporary), "someone else's file");
}

TEST(ImageIo, ReadingGarbageOrAMissingFileFailsWithAMessage) {
  const TemporaryDirectory temporary("read");
  const std::string& dir = temporary.path();
  std::string error;
  EXPECT_FALSE(ReadImage(dir + "/none.png", &error).has_value());
  EXPECT_EQ(error, "cannot read '" + dir + "/none.png': No such file or directory");
  std::ofstream(dir + "/junk.png") << "hello";
  EXPECT_FALSE(ReadImage(dir + "/junk.png", &error).has_value());
  EXPECT_EQ(error, "cannot read '" + dir + "/junk.png': not a PNG or binary PPM (P6) file");
  std::ofstream(dir + "/short.ppm") << "P6\n4 4\n255\nabc";
  EXPECT_FALSE(ReadImage(dir + "/short.ppm", &error).has_value());
  EXPECT_EQ(error, "cannot read '" + dir + "/short.ppm': truncated PPM pixel data");
}

}  // namespace
}  // namespace lancer::render
