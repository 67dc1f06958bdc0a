// File tests: every .scn under tests/scenes states what `lancer check` must say about it,
// in comments the runner reads:
//   # expect: ok (N objects, M lights)        the scene is correct and builds this scene
//   # expect-dump: sphere center …           a valid scene's `lancer check --dump`, one line
//                                             each, in order (docs/language.md, "The scene dump")
//   # expect-error: L:C message                one error, at line L, column C (in order)
//   # expect-warning: L:C message              one warning (in order); warnings do not fail a scene
//   # expect-note: L:C message                 when present, the notes must match too (in order)
//   # args: --max-steps 1000                   front-end limits to run with
// With LANCER_UPDATE_EXPECTATIONS=1 the runner rewrites the expectations of failing files
// in place (when a message is improved on purpose), and the dump blocks of valid files (moved
// to the end of the file); review the diff before committing, like a golden image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "cli/arguments.h"
#include "cli/cli.h"
#include "lang/diagnostic.h"
#include "lang/load_scene.h"
#include "scene/dump.h"

namespace lancer {
namespace {

namespace fs = std::filesystem;

fs::path SourceDir() { return LANCER_SOURCE_DIR; }

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

struct Expectations {
  std::string ok;  // "ok (N objects, M lights)" or empty
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
  std::vector<std::string> dump;
  std::vector<std::string> args;
};

// The text after `marker` on each line that has it.
Expectations ReadExpectations(const std::string& text) {
  Expectations expectations;
  std::istringstream lines(text);
  std::string line;
  const auto after = [&](const std::string& marker, std::string& out) {
    const std::size_t at = line.find(marker);
    if (at == std::string::npos) return false;
    out = line.substr(at + marker.size());
    while (!out.empty() && (out.back() == '\r' || out.back() == ' ')) out.pop_back();
    return true;
  };
  while (std::getline(lines, line)) {
    std::string value;
    if (after("# expect-error: ", value))
      expectations.errors.push_back(value);
    else if (after("# expect-warning: ", value))
      expectations.warnings.push_back(value);
    else if (after("# expect-note: ", value))
      expectations.notes.push_back(value);
    else if (after("# expect-dump: ", value))
      expectations.dump.push_back(value);
    else if (after("# expect: ", value))
      expectations.ok = value;
    else if (after("# args: ", value)) {
      std::istringstream words(value);
      for (std::string word; words >> word;) expectations.args.push_back(word);
    }
  }
  return expectations;
}

std::string At(const lang::SourceFile& source, lang::Span span, const std::string& message) {
  const lang::LineColumn at = source.Locate(span.begin);
  return std::to_string(at.line) + ":" + std::to_string(at.column) + " " + message;
}

// The same for a span of any file of a load; one in an included file is prefixed by its name.
std::string At(const lang::LoadResult& result, lang::Span span, const std::string& message) {
  std::size_t file = 0;
  for (std::size_t i = 1; i < result.files.size(); ++i) {
    if (result.files[i].base <= span.begin) file = i;
  }
  const lang::SourceRange& range = result.files[file];
  const std::string at = At(*range.file, {span.begin - range.base, span.end - range.base}, message);
  return file == 0 ? at : range.file->name() + ":" + at;
}

struct Outcome {
  std::string ok;
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
  std::vector<std::string> dump;
  std::set<lang::DiagnosticKind> kinds;
};

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

Outcome Run(const fs::path& path, const Expectations& expectations) {
  cli::Arguments arguments(expectations.args);
  cli::FrontEndOptions options;
  while (!arguments.Done()) {
    EXPECT_TRUE(arguments.FrontEndOption(options))
        << path << ": bad '# args:' " << arguments.Peek();
    if (!arguments.error().empty() || arguments.Done()) break;
  }
  const lang::SourceFile source(path.filename().string(), ReadText(path));
  // Included files are named relative to the scene's folder, as the scene is named by its file
  // name alone.
  const fs::path here = fs::current_path();
  fs::current_path(path.parent_path());
  const lang::LoadResult result = lang::LoadScene(source, options.limits, options.load);
  fs::current_path(here);
  Outcome outcome;
  if (result.scene) {
    outcome.ok = "ok (" + scene::SceneSummary(*result.scene) + ")";
    outcome.dump = Lines(scene::DumpScene(*result.scene));
  }
  for (const lang::Diagnostic& d : result.diagnostics) {
    (d.severity == lang::Severity::Error ? outcome.errors : outcome.warnings)
        .push_back(At(result, d.span, d.message));
    outcome.kinds.insert(d.kind);
    for (const lang::Note& note : d.notes)
      outcome.notes.push_back(At(result, note.span, note.message));
  }
  return outcome;
}

// Rewrites the expectation comments of a file in place, keeping every line where it is.
void Rewrite(const fs::path& path, const Outcome& outcome, bool with_notes) {
  std::istringstream lines(ReadText(path));
  std::vector<std::string> out;
  struct Marker {
    std::string text;
    const std::vector<std::string>* actual;
    std::size_t used = 0;
  };
  Marker markers[] = {{"# expect-error: ", &outcome.errors},
                      {"# expect-warning: ", &outcome.warnings},
                      {"# expect-note: ", &outcome.notes}};
  for (std::string line; std::getline(lines, line);) {
    for (Marker& marker : markers) {
      const std::size_t at = line.find(marker.text);
      if (at == std::string::npos) continue;
      const std::vector<std::string>& actual = *marker.actual;
      line = marker.used < actual.size() ? line.substr(0, at) + marker.text + actual[marker.used]
                                         : line.substr(0, at);
      ++marker.used;
    }
    out.push_back(line);
  }
  for (Marker& marker : markers) {
    if (&marker == &markers[2] && !with_notes) continue;
    for (; marker.used < marker.actual->size(); ++marker.used)
      out.push_back(marker.text + (*marker.actual)[marker.used]);
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  for (const std::string& line : out) file << line << '\n';
}

// Replaces the dump block of a valid file by `dump`, at the end of the file.
void RewriteDump(const fs::path& path, const std::vector<std::string>& dump) {
  std::vector<std::string> out;
  for (const std::string& line : Lines(ReadText(path))) {
    if (line.find("# expect-dump: ") == std::string::npos) out.push_back(line);
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  for (const std::string& line : out) file << line << '\n';
  for (const std::string& line : dump) file << "# expect-dump: " << line << '\n';
}

// The first line where two dumps differ (a whole 1000-line dump would drown it).
void ExpectSameDump(const std::vector<std::string>& expected,
                    const std::vector<std::string>& actual) {
  for (std::size_t i = 0; i < std::max(expected.size(), actual.size()); ++i) {
    const std::string none = "(no line)";
    const std::string& want = i < expected.size() ? expected[i] : none;
    const std::string& got = i < actual.size() ? actual[i] : none;
    if (want != got) {
      ADD_FAILURE() << "the scene dump differs at '# expect-dump:' line " << i + 1
                    << "\n  expected: " << want << "\n  actual:   " << got;
      return;
    }
  }
}

std::vector<fs::path> Scenes(const std::string& folder) {
  std::vector<fs::path> paths;
  for (const auto& entry :
       fs::recursive_directory_iterator(SourceDir() / "tests" / "scenes" / folder)) {
    if (entry.path().extension() == ".scn") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

std::set<lang::DiagnosticKind> RunFolder(const std::string& folder, bool must_fail) {
  std::set<lang::DiagnosticKind> kinds;
  const bool update = std::getenv("LANCER_UPDATE_EXPECTATIONS") != nullptr;
  const std::vector<fs::path> paths = Scenes(folder);
  EXPECT_FALSE(paths.empty());
  for (const fs::path& path : paths) {
    SCOPED_TRACE(path.string());
    const Expectations expected = ReadExpectations(ReadText(path));
    const Outcome actual = Run(path, expected);
    kinds.insert(actual.kinds.begin(), actual.kinds.end());
    if (must_fail) {
      EXPECT_TRUE(expected.ok.empty()) << "an invalid scene cannot expect ok";
      EXPECT_FALSE(expected.errors.empty()) << "an invalid scene must expect at least one error";
      if (expected.errors.empty()) continue;
    } else {
      EXPECT_FALSE(expected.ok.empty()) << "a valid scene must say '# expect: ok (…)'";
      if (expected.dump != actual.dump && update && !actual.dump.empty()) {
        RewriteDump(path, actual.dump);
      } else {
        ExpectSameDump(expected.dump, actual.dump);
      }
    }
    const bool with_notes = !expected.notes.empty();
    const bool matches = expected.ok == actual.ok && expected.errors == actual.errors &&
                         expected.warnings == actual.warnings &&
                         (!with_notes || expected.notes == actual.notes);
    if (!matches && update && expected.ok == actual.ok) {
      Rewrite(path, actual, with_notes);
      continue;
    }
    EXPECT_EQ(expected.ok, actual.ok);
    EXPECT_EQ(expected.errors, actual.errors);
    EXPECT_EQ(expected.warnings, actual.warnings);
    if (with_notes) {
      EXPECT_EQ(expected.notes, actual.notes);
    }
  }
  return kinds;
}

TEST(SceneFiles, ValidScenesCheckAsExpected) { RunFolder("valid", /*must_fail=*/false); }

TEST(SceneFiles, ExamplesAreValid) {
  for (const auto& entry : fs::directory_iterator(SourceDir() / "examples")) {
    if (entry.path().extension() != ".scn") continue;
    SCOPED_TRACE(entry.path().string());
    const lang::SourceFile source(entry.path().string(), ReadText(entry.path()));
    const lang::LoadResult result = lang::LoadScene(source, {});
    EXPECT_TRUE(result.scene.has_value()) << lang::RenderText(source, result.diagnostics, false);
  }
}

// The catalogue names every diagnostic kind, in docs/language.md under headings
// "### `kind-name`", and each one has an invalid scene that triggers it.
TEST(SceneFiles, EveryCataloguedDiagnosticHasAScene) {
  // Errors come from the invalid scenes, warnings from valid ones (a warning does not fail).
  std::set<lang::DiagnosticKind> triggered = RunFolder("invalid", /*must_fail=*/true);
  const std::set<lang::DiagnosticKind> warned = RunFolder("valid", /*must_fail=*/false);
  triggered.insert(warned.begin(), warned.end());
  const std::string doc = ReadText(SourceDir() / "docs" / "language.md");
  std::set<std::string> documented;
  std::istringstream lines(doc);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("### `", 0) == 0 && line.size() > 6 && line.back() == '`') {
      documented.insert(line.substr(5, line.size() - 6));
    }
  }
  for (lang::DiagnosticKind kind : lang::AllKinds()) {
    const std::string name(lang::KindName(kind));
    EXPECT_TRUE(documented.count(name)) << "docs/language.md does not document '" << name << "'";
    EXPECT_TRUE(triggered.count(kind)) << "no scene in tests/scenes triggers '" << name << "'";
    documented.erase(name);
  }
  for (const std::string& stale : documented) {
    ADD_FAILURE() << "docs/language.md documents '" << stale << "', which Lancer never reports";
  }
}

// Each catalogue entry shows a scene and the first line `lancer check` prints for it; the
// example must say exactly that. "Run as `lancer check ARGS scene.scn`" gives its options;
// \xHH in a scene stands for a raw byte; a ```obj block is written beside it as model.obj.
TEST(SceneFiles, CatalogueExamplesSayWhatTheCatalogueShows) {
  const std::string doc = ReadText(SourceDir() / "docs" / "language.md");
  const std::size_t catalogue = doc.find("## 10. Error catalogue");
  ASSERT_NE(catalogue, std::string::npos);
  int examples = 0;
  for (std::size_t at = doc.find("\n### `", catalogue); at != std::string::npos;) {
    const std::size_t next = doc.find("\n### `", at + 1);
    const std::string section =
        doc.substr(at, next == std::string::npos ? std::string::npos : next - at);
    at = next;
    const std::string kind = section.substr(6, section.find('`', 6) - 6);
    SCOPED_TRACE(kind);
    const std::size_t scene_at = section.find("```scn\n");
    const std::size_t text_at = section.find("```text\n");
    if (scene_at == std::string::npos || text_at == std::string::npos) {
      ADD_FAILURE() << "no ```scn example or no ```text output";
      continue;
    }
    std::string scene =
        section.substr(scene_at + 7, section.find("```", scene_at + 7) - scene_at - 7);
    for (std::size_t x = scene.find("\\x"); x != std::string::npos; x = scene.find("\\x", x + 1)) {
      scene.replace(x, 4, 1, static_cast<char>(std::stoi(scene.substr(x + 2, 2), nullptr, 16)));
    }
    const std::string expected =
        section.substr(text_at + 8, section.find('\n', text_at + 8) - text_at - 8);
    std::vector<std::string> args;
    const std::string run_as = "Run as `lancer check ";
    if (const std::size_t run = section.find(run_as); run != std::string::npos) {
      std::istringstream words(section.substr(
          run + run_as.size(), section.find('`', run + run_as.size()) - run - run_as.size()));
      for (std::string word; words >> word;) {
        if (word != "scene.scn") args.push_back(word);
      }
    }
    cli::Arguments arguments(args);
    cli::FrontEndOptions options;
    while (!arguments.Done() && arguments.FrontEndOption(options)) {
    }
    EXPECT_TRUE(arguments.Done() && arguments.error().empty()) << "bad options in 'Run as'";
    // The example is also a file scene.scn in a folder of its own, so that it may include
    // itself (include-cycle).
    const fs::path folder = fs::temp_directory_path() / ("lancer_catalogue_" + kind);
    fs::create_directories(folder);
    std::ofstream(folder / "scene.scn", std::ios::binary) << scene;
    // A ```obj block is the OBJ file model.obj beside it (for the mesh diagnostics).
    if (const std::size_t obj_at = section.find("```obj\n"); obj_at != std::string::npos) {
      std::ofstream(folder / "model.obj", std::ios::binary)
          << section.substr(obj_at + 7, section.find("```", obj_at + 7) - obj_at - 7);
    }
    const fs::path here = fs::current_path();
    fs::current_path(folder);
    const lang::SourceFile source("scene.scn", scene);
    const lang::LoadResult result = lang::LoadScene(source, options.limits, options.load);
    fs::current_path(here);
    fs::remove_all(folder);
    if (result.diagnostics.empty()) {
      ADD_FAILURE() << "the example reports nothing";
      continue;
    }
    const std::string text = lang::RenderText(result.files, result.diagnostics, false);
    EXPECT_EQ(text.substr(0, text.find('\n')), expected);
    EXPECT_EQ(lang::KindName(result.diagnostics[0].kind), kind);
    ++examples;
  }
  EXPECT_EQ(examples, static_cast<int>(lang::AllKinds().size()));
}

}  // namespace
}  // namespace lancer
