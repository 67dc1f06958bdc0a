// include, -I, the standard library found by the build-tree binary and by an installed one,
// and the diagnostics of included files, through the lancer binary.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "shell.h"

namespace lancer {
namespace {

namespace fs = std::filesystem;

using testing::Shell;
using testing::ShellRun;

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

class IncludeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lancer_include_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

const std::string kPurple =
    "include \"colors.scn\"\nput sphere center 0, 0, 5 radius 1 color rebeccapurple end\n";

TEST_F(IncludeCli, TheBuildTreeBinaryFindsTheSourceStandardLibrary) {
  Write(dir_ / "scene.scn", kPurple);
  const ShellRun run =
      Shell(std::string(LANCER_BINARY) + " check --dump " + (dir_ / "scene.scn").string());
  EXPECT_EQ(run.status, 0) << run.output;
  // rebeccapurple is 102, 51, 153 (CSS Color 4); the dump gives colours in 0..1.
  EXPECT_NE(run.output.find("color 0.40000000000000002 0.20000000000000001 0.59999999999999998"),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("; includes "), std::string::npos) << run.output;
}

TEST_F(IncludeCli, AnInstalledBinaryFindsTheInstalledStandardLibrary) {
  const fs::path prefix = dir_ / "prefix";
  const ShellRun install =
      Shell("cmake --install " + std::string(LANCER_BUILD_DIR) + " --prefix " + prefix.string());
  ASSERT_EQ(install.status, 0) << install.output;
  const fs::path colors = prefix / "share" / "lancer" / "stdlib" / "colors.scn";
  ASSERT_TRUE(fs::exists(colors));
  ASSERT_TRUE(fs::exists(prefix / "share" / "lancer" / "stdlib" / "shapes.scn"));
  // Take one colour out of the installed copy: if the installed binary read the source tree's
  // library instead, the scene would still be correct.
  std::ifstream in(colors);
  std::stringstream kept;
  for (std::string line; std::getline(in, line);) {
    if (line.find("rebeccapurple") == std::string::npos) kept << line << '\n';
  }
  in.close();
  Write(colors, kept.str());
  Write(dir_ / "scenes" / "scene.scn", kPurple);
  const std::string installed = (prefix / "bin" / "lancer").string();
  const ShellRun run =
      Shell("cd / && " + installed + " check " + (dir_ / "scenes" / "scene.scn").string());
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_NE(run.output.find("unknown variable 'rebeccapurple'"), std::string::npos) << run.output;
  Write(dir_ / "scenes" / "tomato.scn",
        "include \"colors.scn\"\nput sphere center 0, 0, 5 radius 1 color tomato end\n");
  EXPECT_EQ(Shell(installed + " check " + (dir_ / "scenes" / "tomato.scn").string()).status, 0);
}

TEST_F(IncludeCli, IncludeFoldersComeBeforeTheStandardLibrary) {
  Write(dir_ / "mine" / "colors.scn", "let tomato = [255, 0, 0]\n");
  Write(dir_ / "scene.scn",
        "include \"colors.scn\"\nput sphere center 0, 0, 5 radius 1 color tomato end\n");
  const std::string check = std::string(LANCER_BINARY) + " check --dump ";
  const ShellRun mine =
      Shell(check + "-I " + (dir_ / "mine").string() + " " + (dir_ / "scene.scn").string());
  EXPECT_EQ(mine.status, 0) << mine.output;
  EXPECT_NE(mine.output.find("color 1 0 0"), std::string::npos) << mine.output;
  // Without -I, the standard library's tomato (255, 99, 71).
  const ShellRun standard = Shell(check + (dir_ / "scene.scn").string());
  EXPECT_NE(standard.output.find("color 1 0.38823529411764707 0.27843137254901962"),
            std::string::npos)
      << standard.output;
}

TEST_F(IncludeCli, AnErrorInAnIncludedFileNamesItAndTheInclude) {
  Write(dir_ / "lib" / "bad.scn", "let fine = 1\nlet wrong = 1 + true\n");
  Write(dir_ / "scene.scn", "include \"lib/bad.scn\"\n");
  const ShellRun run = Shell("cd " + dir_.string() + " && " + LANCER_BINARY + " check scene.scn");
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.output.find("lib/bad.scn:2:15: error: operator '+' needs numbers"),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("scene.scn:1:1: note: in the file included from scene.scn:1"),
            std::string::npos)
      << run.output;
}

TEST_F(IncludeCli, SetReplacesATopLevelLetForRenderToo) {
  Write(dir_ / "scene.scn",
        "let n = 1\nfor i = 1 to n\n  put sphere center i, 0, 5 radius 0.5 end\nend\n");
  const ShellRun run =
      Shell(std::string(LANCER_BINARY) + " check --set n=3 " + (dir_ / "scene.scn").string());
  EXPECT_NE(run.output.find("ok (3 objects"), std::string::npos) << run.output;
  const ShellRun bad = Shell(std::string(LANCER_BINARY) + " render --set n=2.5 -o " +
                             (dir_ / "x.png").string() + " " + (dir_ / "scene.scn").string());
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("'--set n=2.5': 'n' is an 'entier'"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace lancer
