// `lancer fmt` over every scene file of the repository: the layout is a fixed point, and the
// formatted file describes the same scene (the same dump, or the same kinds of errors).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli/arguments.h"
#include "cli/cli.h"
#include "lang/formatter.h"
#include "lang/load_scene.h"
#include "scene/dump.h"

namespace lancer {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Every .scn under the source tree but the build trees and installed packages.
std::vector<fs::path> AllScenes() {
  std::vector<fs::path> scenes;
  const fs::path root = LANCER_SOURCE_DIR;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() &&
        (name.rfind("build", 0) == 0 || name == ".git" || name == "node_modules")) {
      it.disable_recursion_pending();
    } else if (it->is_regular_file() && it->path().extension() == ".scn") {
      scenes.push_back(it->path());
    }
  }
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

// The options of a scene's '# args:' line (the limits of a test scene, -I, --set).
cli::FrontEndOptions OptionsOf(const std::string& text) {
  std::vector<std::string> words;
  const std::size_t at = text.find("# args: ");
  if (at != std::string::npos) {
    std::istringstream line(text.substr(at + 8, text.find('\n', at) - at - 8));
    for (std::string word; line >> word;) words.push_back(word);
  }
  cli::Arguments arguments(words);
  cli::FrontEndOptions options;
  while (!arguments.Done() && arguments.FrontEndOption(options)) {
  }
  return options;
}

// What a scene evaluates to: its dump, or the kinds of its errors.
struct Meaning {
  std::string dump;
  std::multiset<std::pair<lang::Severity, lang::DiagnosticKind>> kinds;
};

Meaning Evaluate(const fs::path& path, const std::string& text,
                 const cli::FrontEndOptions& options) {
  const lang::SourceFile source(path.filename().string(), text);
  // Included files are found from the scene's own folder, as for the original.
  const fs::path here = fs::current_path();
  fs::current_path(path.parent_path());
  const lang::LoadResult result = lang::LoadScene(source, options.limits, options.load);
  fs::current_path(here);
  Meaning meaning;
  if (result.scene) meaning.dump = scene::DumpScene(*result.scene);
  for (const lang::Diagnostic& d : result.diagnostics) meaning.kinds.insert({d.severity, d.kind});
  return meaning;
}

TEST(FormatFiles, EverySceneFormatsToAFixedPointWithTheSameMeaning) {
  std::size_t formatted = 0, refused = 0, valid = 0;
  for (const fs::path& path : AllScenes()) {
    SCOPED_TRACE(path.string());
    const std::string text = ReadText(path);
    const cli::FrontEndOptions options = OptionsOf(text);
    const lang::FormatResult result = lang::FormatScene(text, options.limits);
    const Meaning before = Evaluate(path, text, options);
    if (!result.ok) {
      // Only a file with syntax errors is refused; it has no scene.
      EXPECT_TRUE(before.dump.empty());
      ++refused;
      continue;
    }
    ++formatted;
    valid += !before.dump.empty();
    const lang::FormatResult again = lang::FormatScene(result.text, options.limits);
    ASSERT_TRUE(again.ok);
    EXPECT_EQ(again.text, result.text) << "not a fixed point";
    const Meaning after = Evaluate(path, result.text, options);
    EXPECT_EQ(after.dump, before.dump);
    EXPECT_EQ(after.kinds, before.kinds);
  }
  // The repository holds more than 50 correct scenes (tests/scenes/valid, examples, stdlib)
  // and more than 100 invalid ones that parse (type and run-time errors).
  EXPECT_GT(valid, 50u);
  EXPECT_GT(formatted, 150u);
  EXPECT_GT(refused, 20u);
}

TEST(FormatFiles, TheExamplesAndTheStandardLibraryAreFormatted) {
  std::size_t checked = 0;
  for (const fs::path& path : AllScenes()) {
    const std::string folder = path.parent_path().filename().string();
    if (folder != "examples" && folder != "stdlib") continue;
    // Annex A is the seed's text, verbatim (its spacing included): the seed's own layout.
    if (path.filename() == "annex-a.scn") continue;
    SCOPED_TRACE(path.string());
    const std::string text = ReadText(path);
    const lang::FormatResult result = lang::FormatScene(text);
    ASSERT_TRUE(result.ok);
    EXPECT_EQ(result.text, text) << "run: lancer fmt -i " << path.string();
    ++checked;
  }
  EXPECT_GE(checked, 11u);
}

}  // namespace
}  // namespace lancer
