// The heavy libraries are loaded only by the commands that need them (src/base/modules.h):
// the binary itself links neither the HTTP server's libraries nor MPI, works without its
// modules for everything else, and says clearly when one it needs is missing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "shell.h"

namespace lancer {
namespace {

namespace fs = std::filesystem;

using testing::Shell;
using testing::ShellRun;

class Modules : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lancer_modules_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // The binary alone, without the modules that sit beside it in the build tree.
    fs::copy_file(LANCER_BINARY, dir_ / "lancer");
    std::ofstream(dir_ / "scene.scn") << "put sphere center 0, 0, 5 radius 1 end\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Modules, TheBinaryDoesNotLinkTheHttpServersLibraries) {
  // What the dynamic loader maps at start-up (as ldd shows it).
  const ShellRun loaded = Shell("LD_TRACE_LOADED_OBJECTS=1 '" + std::string(LANCER_BINARY) + "'");
  ASSERT_EQ(loaded.status, 0) << loaded.output;
  EXPECT_NE(loaded.output.find("libpng"), std::string::npos) << loaded.output;
  for (const char* library :
       {"libcpp-httplib", "libssl", "libcrypto", "libbrotli", "libmpi", "libopen-pal"})
    EXPECT_EQ(loaded.output.find(library), std::string::npos) << library << " in\n"
                                                              << loaded.output;
}

TEST_F(Modules, EveryOtherCommandWorksWithoutThem) {
  const ShellRun check =
      Shell("'" + (dir_ / "lancer").string() + "' check '" + (dir_ / "scene.scn").string() + "'");
  EXPECT_EQ(check.status, 0) << check.output;
  EXPECT_NE(check.output.find("ok (1 object"), std::string::npos) << check.output;
}

TEST_F(Modules, WatchSaysWhenItsModuleIsMissing) {
  const ShellRun watch = Shell("'" + (dir_ / "lancer").string() + "' watch --port 0 '" +
                               (dir_ / "scene.scn").string() + "'");
  EXPECT_EQ(watch.status, 2) << watch.output;
  EXPECT_NE(watch.output.find("lancer watch: cannot find lancer-http.so (looked in "),
            std::string::npos)
      << watch.output;
  EXPECT_NE(watch.output.find(dir_.string()), std::string::npos) << watch.output;
}

#ifdef LANCER_MPIRUN
TEST_F(Modules, UnderMpirunWithoutItsModuleRankZeroRendersAloneAndSaysWhy) {
  const std::string image = (dir_ / "alone.png").string();
  const ShellRun run =
      Shell(std::string(LANCER_MPIRUN) + " --allow-run-as-root --oversubscribe -np 2 '" +
            (dir_ / "lancer").string() + "' render '" + (dir_ / "scene.scn").string() +
            "' --width 8 --height 8 -o '" + image + "'");
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("started as 2 ranks, but cannot find lancer-mpi.so"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("rank 0 renders everything alone"), std::string::npos) << run.output;
  EXPECT_TRUE(fs::exists(image));
}
#endif  // LANCER_MPIRUN

}  // namespace
}  // namespace lancer
