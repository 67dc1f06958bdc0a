// `lancer fmt` through the binary: stdout, --check, -i, syntax errors, usage.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace lancer {
namespace {

namespace fs = std::filesystem;

struct FmtRun {
  int status = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void Write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

class FmtCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lancer_fmt_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `lancer fmt ARGUMENTS` in the test's folder.
  FmtRun Fmt(const std::string& arguments) {
    FmtRun run;
    const fs::path err = dir_ / "stderr.txt";
    const std::string command = "cd '" + dir_.string() + "' && " + LANCER_BINARY + " fmt " +
                                arguments + " 2>'" + err.string() + "'";
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return run;
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
      run.out.append(buffer, n);
    const int status = ::pclose(pipe);
    run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.err = ReadText(err);
    fs::remove(err);
    return run;
  }
  fs::path dir_;
};

const std::string kMessy =
    "ambient 0.4\ncamera\nangle 0.8   # wide\nend\n\n\n\nput light rotation 0,0,0 intensity 1 "
    "end\nput sphere center 0,0,5 radius 1 end\n";
const std::string kTidy =
    "ambient 0.4\ncamera\n  angle 0.8  # wide\nend\n\nput light rotation 0, 0, 0 intensity 1 "
    "end\nput sphere center 0, 0, 5 radius 1 end\n";

TEST_F(FmtCli, PrintsTheCanonicalLayoutAndLeavesTheFile) {
  Write(dir_ / "a.scn", kMessy);
  const FmtRun run = Fmt("a.scn");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, kTidy);
  EXPECT_EQ(ReadText(dir_ / "a.scn"), kMessy);
}

TEST_F(FmtCli, ReadsStandardInput) {
  Write(dir_ / "a.scn", kMessy);
  const FmtRun run = Fmt("- < a.scn");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, kTidy);
}

TEST_F(FmtCli, CheckNamesTheFilesNotFormattedAndExitsOne) {
  Write(dir_ / "messy.scn", kMessy);
  Write(dir_ / "tidy.scn", kTidy);
  FmtRun run = Fmt("--check tidy.scn messy.scn");
  EXPECT_EQ(run.status, 1);
  EXPECT_EQ(run.out, "messy.scn\n");
  EXPECT_EQ(ReadText(dir_ / "messy.scn"), kMessy);
  run = Fmt("--check tidy.scn");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST_F(FmtCli, InPlaceRewritesOnlyWhatChangesAndKeepsThePermissions) {
  Write(dir_ / "messy.scn", kMessy);
  Write(dir_ / "tidy.scn", kTidy);
  ASSERT_EQ(::chmod((dir_ / "messy.scn").c_str(), 0600), 0);
  struct stat tidy_before {};
  ASSERT_EQ(::stat((dir_ / "tidy.scn").c_str(), &tidy_before), 0);
  const FmtRun run = Fmt("-i messy.scn tidy.scn");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "");
  EXPECT_EQ(ReadText(dir_ / "messy.scn"), kTidy);
  EXPECT_EQ(ReadText(dir_ / "tidy.scn"), kTidy);
  struct stat messy_after {
  }, tidy_after{};
  ASSERT_EQ(::stat((dir_ / "messy.scn").c_str(), &messy_after), 0);
  ASSERT_EQ(::stat((dir_ / "tidy.scn").c_str(), &tidy_after), 0);
  EXPECT_EQ(messy_after.st_mode & 0777, 0600u);
  // A formatted file is not written again: the same inode.
  EXPECT_EQ(tidy_after.st_ino, tidy_before.st_ino);
  // No temporary is left in the folder.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 2u);
}

TEST_F(FmtCli, InPlaceThroughALinkRewritesTheFileItNames) {
  Write(dir_ / "real.scn", kMessy);
  fs::create_symlink("real.scn", dir_ / "link.scn");
  const FmtRun run = Fmt("-i link.scn");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.scn"));
  EXPECT_EQ(ReadText(dir_ / "real.scn"), kTidy);
}

TEST_F(FmtCli, ASyntaxErrorIsReportedWithItsPlaceAndTheFileIsUntouched) {
  const std::string broken = "put sphere center 0,0,5 radius 1 end\nlet = 2\n";
  Write(dir_ / "broken.scn", broken);
  Write(dir_ / "messy.scn", kMessy);
  const FmtRun run = Fmt("-i broken.scn messy.scn");
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("broken.scn:2:5: error: "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("'broken.scn' is left as it is"), std::string::npos) << run.err;
  EXPECT_EQ(ReadText(dir_ / "broken.scn"), broken);
  // The other files are still formatted.
  EXPECT_EQ(ReadText(dir_ / "messy.scn"), kTidy);
  const FmtRun printed = Fmt("broken.scn");
  EXPECT_EQ(printed.status, 1);
  EXPECT_EQ(printed.out, "");
}

TEST_F(FmtCli, UsageErrors) {
  Write(dir_ / "a.scn", kTidy);
  FmtRun run = Fmt("");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("no scene file given"), std::string::npos) << run.err;
  run = Fmt("--check -i a.scn");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--check and -i cannot be combined"), std::string::npos) << run.err;
  run = Fmt("-i -");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("cannot format standard input"), std::string::npos) << run.err;
  run = Fmt("-I lib a.scn");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("-I is for check and render"), std::string::npos) << run.err;
  run = Fmt("--set size=2 a.scn");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--set is for check and render"), std::string::npos) << run.err;
  run = Fmt("--frobnicate a.scn");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("unknown option '--frobnicate'"), std::string::npos) << run.err;
  run = Fmt("missing.scn");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("cannot read 'missing.scn'"), std::string::npos) << run.err;
  run = Fmt("--help");
  EXPECT_EQ(run.status, 0);
  EXPECT_NE(run.out.find("usage: lancer fmt"), std::string::npos);
}

}  // namespace
}  // namespace lancer
