// The loader's fast path for literal 'put' blocks (lang/flat_put.h) against the general path:
// whatever it takes, the scene and every diagnostic must be what parsing, checking and
// running the statement give.
#include "lang/flat_put.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "lang/load_scene.h"
#include "lang/scan_ahead.h"
#include "scene/dump.h"

namespace lancer::lang {
namespace {

// The diagnostics as printed, then the dump of the scene (or that there is none). With
// `ahead_chunk` > 0, a second thread reads the blocks ahead in chunks of that many bytes
// (lang/scan_ahead.h), whatever the file's size.
std::string Outcome(const std::string& text, const Limits& limits, bool fast,
                    std::uint32_t ahead_chunk = 0) {
  const SourceFile source("flat.scn", text);
  LoadOptions options;
  options.find_standard_library = false;
  options.flat_fast_path = fast;
  options.threads = ahead_chunk > 0 ? 2 : 1;
  options.scan_ahead_from = 0;
  options.scan_ahead_chunk = ahead_chunk;
  const LoadResult result = LoadScene(source, limits, options);
  std::string outcome = RenderText(result.files, result.diagnostics, /*color=*/false);
  outcome += result.scene ? scene::DumpScene(*result.scene) : "(no scene)\n";
  return outcome;
}

// The general path's outcome, from the fast path too, read ahead or not: chunks of one line
// (a boundary at every line that starts with 'put'), of a few lines, of many.
void ExpectSameOutcome(const std::string& text, const Limits& limits = {}) {
  const std::string general = Outcome(text, limits, false);
  EXPECT_EQ(Outcome(text, limits, true), general) << text;
  for (const std::uint32_t chunk : {1u, 100u, 700u})
    EXPECT_EQ(Outcome(text, limits, true, chunk), general) << "chunks of " << chunk << ":\n"
                                                           << text;
}

// Whether ScanFlatPut takes `statement` ("put KEYWORD …").
bool Takes(const std::string& statement, const Limits& limits = {}) {
  const Interner interner;
  const std::size_t space = statement.find_first_of(" \t\r\n", 4);
  const std::string keyword = statement.substr(4, space - 4);
  ObjectKind kind;
  if (!FlatPutKind(KeywordKind(keyword), kind)) return false;
  FlatPut put;
  return ScanFlatPut(statement, static_cast<std::uint32_t>(space), kind, interner, limits, put);
}

constexpr const char* kPrelude = "ambient 0.2\ncamera angle 0.8 end\nput light intensity 0.8 end\n";

TEST(FlatPut, TakesTheLinesOfExportedScenes) {
  EXPECT_TRUE(
      Takes("put sphere center -49.5,-10.5,110 radius 0.35 kd 0.8 ks 0.3 phong 20 "
            "color 230,80,60 end"));
  EXPECT_TRUE(Takes("put sphere center 1, 2, 3 radius 5 end\nput"));
  EXPECT_TRUE(
      Takes("put plane rotation 0,0,0 shift -7.5 kd 0.8 ks 0.2 phong 5 color 200,200,200 end"));
  EXPECT_TRUE(Takes("put light rotation -0.6,0,0.4 intensity 0.8 end"));
  EXPECT_TRUE(Takes("put box center 0,0,5 length 1,2,3 rotation 0,.5,0 fresnel ior 1.5 end"));
  EXPECT_TRUE(Takes("put cylinder base 0,0,5 apex 0,1,5 radius 1 open end"));
  EXPECT_TRUE(Takes("put sphere\tcenter\r\n1 ,2,\n3 radius 1. colour 0,0,0 end"));
}

TEST(FlatPut, LeavesEverythingElseToTheGeneralPath) {
  const char* const others[] = {
      "put sphere center 1,2,3 radius 1 # a comment\n end",
      "put sphere center 1,2,3 radius 1 + 1 end",
      "put sphere center 1,2,3 radius r end",
      "put sphere center 1,2,3 radius - 1 end",
      "put sphere center 1,2,3 radius 1e2 end",
      "put sphere center 1,2,3 radius 0.1234567890123456 end",   // 16 digits
      "put sphere center 1,2,3 radius 1234567890123456789 end",  // 19 digits
      "put sphere center 1,2,3 radius 1.2.3 end",
      "put sphere center 1,2,3 radius 1 color 0.5,0.5,0.5 end",  // the 0..1 warning
      "put sphere center 1,2,3 radius 1 color 300,0,0 end",
      "put sphere center 1,2,3 radius 0 end",
      "put sphere center 1,2,3 end",
      "put sphere center 1,2 radius 1 end",
      "put sphere center 1,2,3,4 radius 1 end",
      "put sphere center 1,2,3 radius 1 radius 2 end",
      "put sphere center 1,2,3 radius 1 color 1,2,3 colour 1,2,3 end",
      "put sphere center 1,2,3 radius 1 centre 1,2,3 end",
      "put sphere center 1,2,3 radius 1 pattern checker end",
      "put sphere center 1,2,3 radius 1 end + 1",
      "put sphere center 1,2,3 radius 1 end.x",
      "put sphere center 1,2,3 radius 1 end or",
      "put sphere center 1,2,3 radius 1 end;",
      "put sphere center 1,2,3 radius 1 endé",
      "put sphere center 1,2,3 radius 1 fresnel 1 end",
      "put sphere center 1,2,3 radius 1",
      "put light intensity 0.5, 0.5 end",
      "put light angle 0.5 falloff 0.2 position 0,0,0 intensity 1 end",  // falloff < angle
      "put cylinder base 0,0,5 apex 0,0,5 radius 1 end",                 // no axis
      "put mesh file 1 end",
  };
  for (const char* other : others) EXPECT_FALSE(Takes(other)) << other;
  Limits short_names;
  short_names.max_identifier_length = 5;
  EXPECT_FALSE(Takes("put sphere center 1,2,3 radius 1 end", short_names));
}

TEST(FlatPut, SameSceneAndDiagnosticsAsTheGeneralPath) {
  const char* const statements[] = {
      "put sphere center 0,0,5 radius 1 end",
      "put sphere center 0,0,-5 radius 1 end",  // behind the camera: a warning
      "put sphere center -1.5, .5, 5. radius 0.25 kd 0.9 ks 0.1 phong 10 color 40,40,40 end",
      "put sphere center -0, -0.0, 5 radius 1 end",
      "put sphere center 123456789012345678, 0.123456789012345, 5 radius 1 end",
      "put sphere center 1,2,3 radius 1 end put sphere center 1,2,3 radius 2 end",
      "put sphere center 1,2,3 radius 1 end $",
      "put sphere center 1,2,3 radius 1 end\n$ $ put sphere center 1,2,3 radius 1 end",
      "put sphere center 1,2,3 radius 1 end end",
      "put sphere center 1,2,3 radius 1 end + 1",
      "put sphere center 1,2,3 radius 1 end.x",
      "put plane rotation 0.1,0,0 shift -3 color 1,1,1 end",
      "put torus center 0,0,6 major 1 minor 0.2 rotation 1,0,0 end",
      "put disc center 0,0,6 normal 0,0,0 radius 1 end",
      "put triangle a 0,0,5 b 1,0,5 c 0,1,5 end",
      "put light position 0,5,0 intensity 1,0.5,0.5 angle 0.3 falloff 0.5 end",
      "put sphere center 1,2,3 radius 1 end\nproc p() put sphere center 1,2,3 radius 1 end end\n"
      "put sphere center 1,2,3 radius 3 end\np()",
      "q()\nput sphere center 1,2,3 radius 3 end\nproc q() put sphere center 1,2,3 radius 1 end "
      "end",
  };
  for (const char* statement : statements) ExpectSameOutcome(kPrelude + std::string(statement));
  ExpectSameOutcome("put sphere center 1,2,3 radius 1 end");  // no light: a warning
  ExpectSameOutcome("put sphere center 1,2,3 radius 1 end\n");
}

TEST(FlatPut, LimitsStopItAsTheyStopTheGeneralPath) {
  std::string text = kPrelude;
  for (int i = 0; i < 20; ++i)
    text += "put sphere center " + std::to_string(i) + ",0,5 radius 1 end\n";
  Limits objects;
  objects.max_objects = 7;
  ExpectSameOutcome(text, objects);
  Limits steps;
  steps.max_steps = 9;
  ExpectSameOutcome(text, steps);
  for (std::size_t nesting = 0; nesting <= 5; ++nesting) {
    Limits limits;
    limits.max_nesting = nesting;
    ExpectSameOutcome(kPrelude + std::string("put sphere center -1,0,5 radius 1 end\n"), limits);
  }
}

TEST(FlatPut, IncludedFilesToo) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("flat_put_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "part.scn") << "put sphere center 1,2,5 radius 1 end\n"
                                        "put sphere center 1,2,-5 radius 1 end\n"
                                        "put sphere center 1,2,5 radius 0 end\n";
  const std::string main = (folder / "main.scn").string();
  std::ofstream(main) << kPrelude << "put sphere center 0,0,5 radius 2 end\n"
                      << "include \"part.scn\"\nput sphere center 0,0,-9 radius 2 end\n";
  std::string outcomes[2];
  for (int fast = 0; fast < 2; ++fast) {
    std::optional<SourceFile> source;
    std::string error;
    ASSERT_TRUE(SourceFile::Read(main, Limits{}.max_file_bytes, source, error)) << error;
    LoadOptions options;
    options.find_standard_library = false;
    options.flat_fast_path = fast == 1;
    const LoadResult result = LoadScene(*source, Limits{}, options);
    outcomes[fast] = RenderText(result.files, result.diagnostics, /*color=*/false);
    EXPECT_EQ(result.diagnostics.size(), 3u) << outcomes[fast];  // 2 behind, 1 radius
  }
  EXPECT_EQ(outcomes[1], outcomes[0]);
  std::filesystem::remove_all(folder);
}

// Random statements: blocks each kind accepts, with random texture properties, numbers of
// every spelling, blanks and breaks, some of them broken in the ways a fast path could get
// wrong (a value out of range or odd, a property missing, repeated, unknown, with a value too
// many, a comment, a byte that is not ASCII, an operator after the block).
std::string RandomStatement(std::mt19937& random) {
  const auto pick = [&](const std::vector<std::string>& choices) {
    return choices[std::uniform_int_distribution<std::size_t>(0, choices.size() - 1)(random)];
  };
  const auto chance = [&](double p) { return std::bernoulli_distribution(p)(random); };
  // A keyword and the properties it needs ('#' stands for a number, '##' for three).
  static const std::vector<std::string> kBlocks = {
      "sphere center ## radius #",
      "sphere center ## radius #",
      "box center ## length ##",
      "plane rotation ## shift #",
      "plane shift #",
      "light intensity #",
      "light rotation ## intensity ##",
      "cylinder base ## apex ## radius #",
      "cone base ## base_radius # apex ## apex_radius #",
      "disc center ## radius #",
      "torus center ## major # minor #",
      "triangle a ## b ## c ##",
      "light position ## intensity # radius # samples #"};
  static const std::vector<std::string> kExtras = {
      "kd #",           "ks #",      "phong #",  "color ##",  "colour ##",      "reflect #",
      "transparency #", "ior #",     "fresnel",  "open",      "rotation ##",    "normal ##",
      "hole #",         "centre ##", "radius #", "color2 ##", "pattern_scale #"};
  static const std::vector<std::string> kOddValues = {"1e3",
                                                      "-1e-2",
                                                      "12345678901234567",
                                                      "0.1234567890123456",
                                                      "1e400",
                                                      "x",
                                                      "1+2",
                                                      "(4)",
                                                      "- 5",
                                                      "pi",
                                                      "2*3",
                                                      "1.2.3",
                                                      "7abc",
                                                      "0x10",
                                                      "[1,2,3]",
                                                      "checker",
                                                      "1 2"};
  static const std::vector<std::string> kBlanks = {" ", " ", " ", "  ", "\n", "\t", "\r\n"};
  const auto number = [&]() -> std::string {
    const int form = std::uniform_int_distribution<int>(0, 12)(random);
    const int digits = std::uniform_int_distribution<int>(1, 18)(random);
    std::string text;  // 18 random digits, cut as each form needs
    for (int i = 0; i < 18; ++i) text += static_cast<char>('0' + random() % 10);
    const int whole = digits % 9 + 1, fraction = digits * 7 % 9;
    if (chance(0.02)) return pick(kOddValues);
    if (form < 4) return std::to_string(random() % 256);
    if (form < 7) return "0." + text.substr(0, digits % 4 + 1);
    if (form == 7) return "-" + std::to_string(random() % 20);
    if (form == 8) return text.substr(0, whole) + "." + text.substr(whole, fraction);
    if (form == 9) return "-" + text.substr(0, 2) + "." + text.substr(2, digits % 5);
    if (form == 10) return "." + text.substr(0, 3);
    if (form == 11) return "1";
    return text.substr(0, digits);
  };
  std::string block = pick(kBlocks);
  const int extras = std::uniform_int_distribution<int>(0, 5)(random);
  for (int i = 0; i < extras; ++i) block += " " + pick(kExtras);
  if (chance(0.05)) block = block.substr(0, block.rfind(' '));  // a value or property less
  std::string statement = "put ";
  bool first = true;
  for (std::size_t i = 0; i < block.size(); ++i) {
    if (block[i] != '#' && block[i] != ' ') {
      statement += block[i];
      first = true;
      continue;
    }
    if (block[i] == ' ') {
      statement += pick(kBlanks);
      continue;
    }
    const bool three = i + 1 < block.size() && block[i + 1] == '#';
    const int count = three ? 3 : 1;
    i += three;
    const int given = chance(0.03) ? count + 1 : count;
    for (int v = 0; v < given; ++v) {
      if (!first || v > 0) statement += pick({",", ", ", " , ", ",\n"});
      statement += number();
    }
    first = false;
  }
  if (chance(0.03)) statement += " # note\n";
  if (chance(0.02)) statement += " \xC3\xA9";
  if (!chance(0.03)) statement += pick(kBlanks) + "end";
  if (chance(0.08)) statement += pick({" + 1", ".x", " or true", ";", "$", " end", "\xC3\xA9"});
  return statement + "\n";
}

TEST(FlatPut, RandomStatementsGiveWhatTheGeneralPathGives) {
  std::mt19937 random(20261216);
  Limits small;
  small.max_objects = 30;
  small.max_steps = 40;
  int taken = 0;
  for (int file = 0; file < 150; ++file) {
    std::string text = kPrelude;
    for (int i = 0; i < 20; ++i) {
      const std::string statement = RandomStatement(random);
      taken += Takes(statement);
      text += statement;
    }
    ExpectSameOutcome(text);
    if (file % 10 == 0) ExpectSameOutcome(text, small);
  }
  // Both paths are exercised: the fast one on a good share of the statements.
  EXPECT_GT(taken, 300);
  EXPECT_LT(taken, 2700);
}

// `statement` with each of its numbers (a run of digits and '.' that is not part of a name,
// with its '-') spelt as one of `spellings`, picked at random.
std::string WithOtherNumbers(const std::string& statement,
                             const std::vector<std::string>& spellings, std::mt19937& random) {
  const auto is_digit = [](char c) { return (c >= '0' && c <= '9') || c == '.'; };
  const auto in_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  };
  std::string out;
  for (std::size_t i = 0; i < statement.size();) {
    const bool sign = statement[i] == '-' && i + 1 < statement.size() && is_digit(statement[i + 1]);
    if ((is_digit(statement[i]) || sign) && (i == 0 || !in_name(statement[i - 1]))) {
      std::size_t end = i + sign;
      while (end < statement.size() && is_digit(statement[end])) ++end;
      out += spellings[random() % spellings.size()];
      i = end;
      continue;
    }
    out += statement[i++];
  }
  return out;
}

// Lines that differ in their numbers only, as an exported scene's, each read by the pattern
// of the one before where its numbers allow (FlatPut::pattern): the scene and the diagnostics
// are the general path's, with numbers of every spelling, in range or not.
TEST(FlatPut, LinesOfOnePatternGiveWhatTheGeneralPathGives) {
  std::mt19937 random(20261218);
  const std::vector<std::string> spellings = {"0",
                                              "1",
                                              "7",
                                              "-3",
                                              "0.35",
                                              "-49.5",
                                              "110",
                                              "255",
                                              "256",
                                              "-0.5",
                                              ".5",
                                              "1.",
                                              "12345678",
                                              "123456789",
                                              "1234567890123456789",
                                              "0.000001",
                                              "99999999.99999999",
                                              "1e3",
                                              "2x",
                                              "1.2.3",
                                              "--1",
                                              "-",
                                              "300",
                                              "0.5",
                                              "20"};
  const std::vector<std::string> usual = {"0.35", "1", "0.5",   "2",  "20",
                                          "110",  "7", "-49.5", "0.8"};
  // Lines as exporters write them ('#' a number), and every fourth file a random statement.
  const std::vector<std::string> skeletons = {
      "put sphere center #,#,# radius # kd # ks # phong # color #,#,# end",
      "put sphere center #, #, # radius # end",
      "put box center #,#,# length #,#,# rotation #,#,# kd # color #,#,# end",
      "put plane rotation #,#,# shift # kd # ks # phong # color #,#,# end",
      "put light rotation #,#,# intensity # end",
      "put cylinder base #,#,# apex #,#,# radius # open end",
      "put torus center #,#,# major # minor # color #,#,# end",
      "put triangle a #,#,# b #,#,# c #,#,# end",
      "put sphere\tcenter #,#,#\n  radius # reflect # end",
      "put disc center #,#,# radius # normal #,#,# end",
      "put cone base #,#,# base_radius # apex #,#,# apex_radius # end",
      "put light position #,#,# intensity # radius # samples # end"};
  int by_pattern_files = 0;
  for (int file = 0; file < 96; ++file) {
    std::string text = kPrelude;
    std::string skeleton = RandomStatement(random);
    if (file % 4 != 3) {
      skeleton = skeletons[file % skeletons.size()] + "\n";
      for (char& c : skeleton) c = c == '#' ? '1' : c;
    }
    for (int line = 0; line < 30; ++line)
      text += WithOtherNumbers(skeleton, line % 3 ? usual : spellings, random);
    ExpectSameOutcome(text);
    // How many of the lines the pattern read, read with one FlatPut as the loader reads them.
    const Interner interner;
    FlatPut put;
    std::size_t at = text.find("put ", text.find("put light") + 1);
    ObjectKind kind;
    while (at != std::string::npos) {
      Span put_word, keyword;
      TokenKind keyword_kind;
      if (!ReadPutKeyword(text, static_cast<std::uint32_t>(at), 64, put_word, keyword,
                          keyword_kind) ||
          !FlatPutKind(keyword_kind, kind))
        break;
      ScanFlatPut(text, keyword.end, kind, interner, {}, put);
      at = text.find("\nput ", keyword.end);
      if (at != std::string::npos) ++at;
    }
    by_pattern_files += put.by_pattern > 5;
  }
  // The pattern reads many lines of most files (a skeleton the fast path never takes reads none).
  EXPECT_GT(by_pattern_files, 20);
}

// The values the pattern reads are the line's own, not the last line's: two lines of one
// pattern, the second one's numbers written out here.
TEST(FlatPut, ThePatternReadsTheNumbersOfTheLineItReads) {
  const std::string text =
      "put sphere center -49.5,-23.5,110 radius 0.35 kd 0.8 ks 0.3 phong 20 color 230,80,60 end\n"
      "put sphere center 1.25,-0.5,7 radius 2 kd 0.125 ks 0.5 phong 3 color 0,255,17 end\n";
  const Interner interner;
  FlatPut put;
  ASSERT_TRUE(ScanFlatPut(text, 10, ObjectKind::kSphere, interner, {}, put));
  EXPECT_EQ(put.by_pattern, 0u);
  const std::uint32_t second = static_cast<std::uint32_t>(text.find("put", 5) + 10);
  ASSERT_TRUE(ScanFlatPut(text, second, ObjectKind::kSphere, interner, {}, put));
  EXPECT_EQ(put.by_pattern, 1u);
  EXPECT_EQ(put.end, text.size() - 1);
  ASSERT_EQ(put.count, 6u);
  const std::vector<std::vector<double>> expected = {{1.25, -0.5, 7}, {2}, {0.125},
                                                     {0.5},           {3}, {0, 255, 17}};
  const Symbol names[] = {kSymCenter, kSymRadius, kSymKd, kSymKs, kSymPhong, kSymColor};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(put.properties[i].name, names[i]);
    ASSERT_EQ(put.properties[i].count, expected[i].size());
    for (std::size_t k = 0; k < expected[i].size(); ++k)
      EXPECT_EQ(put.properties[i].values[k], expected[i][k]) << i << " " << k;
  }
  // A colour out of range: not taken (the general path reports it), and the pattern stays.
  const std::string bad = "put sphere center 1,2,3 radius 1 color 0,256,0 end";
  const std::string good = "put sphere center 1,2,3 radius 1 color 0,255,0 end";
  FlatPut other;
  ASSERT_TRUE(ScanFlatPut(good + "\n" + good, 10, ObjectKind::kSphere, interner, {}, other));
  EXPECT_FALSE(ScanFlatPut(good + "\n" + bad, static_cast<std::uint32_t>(good.size() + 11),
                           ObjectKind::kSphere, interner, {}, other));
  EXPECT_EQ(other.by_pattern, 0u);
  // A number glued to its name ('shift-2') makes no pattern: 'shift2' is then read word by
  // word, as the name it is.
  const std::string planes =
      "put plane rotation 0,0,0 shift-2 end\nput plane rotation 0,0,0 shift2 end\n";
  FlatPut glued;
  ASSERT_TRUE(ScanFlatPut(planes, 9, ObjectKind::kPlane, interner, {}, glued));
  EXPECT_FALSE(glued.pattern.valid);
  EXPECT_FALSE(ScanFlatPut(planes, static_cast<std::uint32_t>(planes.find("put", 5) + 9),
                           ObjectKind::kPlane, interner, {}, glued));
  ExpectSameOutcome(kPrelude + planes);
}

// A long file of grid lines, with in between what ends a run of literal blocks or looks like
// the start of one and is not (a 'put' line in a procedure, a comment, a block of
// expressions, a broken line, a line of two blocks, an 'include' of nothing): read ahead in
// chunks of every size, the scene and the diagnostics are the general path's.
TEST(FlatPut, ReadAheadChunksGiveWhatTheGeneralPathGives) {
  std::mt19937 random(20261217);
  const std::vector<std::string> interruptions = {
      "proc p(flottant x)\nput sphere center x,0,5 radius 1 end\nput sphere center 1,1,5 "
      "radius 1 end\nend\np(2)\n",
      "# put sphere center 1,2,3 radius 1 end\n",
      "put sphere center 1+1,0,5 radius 1 end\n",
      "let r = 0.5\nput sphere center 0,0,5 radius r end\n",
      "put sphere center 1,2,3 radius 0 end\n",
      "put sphere center 1,2,5 radius 1 end put sphere center 2,2,5 radius 1 end\n",
      "put sphere center 1,2,5 radius 1 end\n  put sphere center 2,2,5 radius 1 end\n",
      "put mesh file \"none.obj\" end\n",
      "if 1 < 2 then\nput sphere center 3,3,5 radius 1 end\nend\n",
      "put sphere center 1,2,5 radius 1\nend\n",
  };
  for (int file = 0; file < 12; ++file) {
    std::string text = kPrelude;
    const int lines = 200 + file * 40;
    for (int i = 0; i < lines; ++i) {
      if (std::uniform_int_distribution<int>(0, 29)(random) == 0) {
        text += interruptions[random() % interruptions.size()];
        continue;
      }
      text += "put sphere center " + std::to_string(i % 17) + "," + std::to_string(i / 17) +
              ",9.5 radius 0.35 kd 0.8 ks 0.3 phong 20 color " + std::to_string(random() % 256) +
              ",80,60 end\n";
    }
    if (file % 3 == 0) text += "put sphere center 1,2,5 radius 1 end";  // no last newline
    ExpectSameOutcome(text);
  }
}

// The thread starts, stops and starts again within one file, and a reader that is dropped
// in the middle of a chunk stops it cleanly.
TEST(FlatPut, ReadAheadStopsAndRestarts) {
  std::string text = kPrelude;
  for (int run = 0; run < 30; ++run) {
    for (int i = 0; i < 40; ++i)
      text += "put sphere center " + std::to_string(i) + ",0,5 radius 1 end\n";
    text += "let x" + std::to_string(run) + " = 1\n";
  }
  ExpectSameOutcome(text);
  Limits objects;
  objects.max_objects = 500;  // a limit in the middle of a run
  ExpectSameOutcome(text, objects);
  // Dropped after one block: the destructor stops the thread in the middle of its chunks.
  const Interner interner;
  const Limits limits;
  {
    ScanAhead ahead(text, interner, limits, 64);
    FlatPut put;
    const auto at = static_cast<std::uint32_t>(text.find("put sphere") + 10);
    ASSERT_TRUE(ahead.Take(at, ObjectKind::kSphere, put));
    EXPECT_EQ(put.count, 2u);
    EXPECT_EQ(put.properties[0].values[2], 5);
  }
}

// Taken one after the other as the parser takes them, the blocks of a grid file come two
// thirds from the thread (when the parser waits for it), each with the values of its line
// (read by the parser) or the sphere built of them (by the thread); and all of them, with the
// right values, whether the thread keeps up or not.
TEST(FlatPut, TheThreadReadsTwoChunksOfThree) {
  std::string text;
  const int lines = 3000;
  for (int i = 0; i < lines; ++i)
    text += "put sphere center " + std::to_string(i) + ",1,5 radius 0.5 end\n";
  const Interner interner;
  const Limits limits;
  for (const ScanAhead::Mode mode : {ScanAhead::Mode::kWaitForThread, ScanAhead::Mode::kAdaptive}) {
    ScanAhead ahead(text, interner, limits, 4096, mode);
    FlatPut put;
    std::uint64_t built = 0;  // blocks taken with the thread's object
    std::uint32_t from = 10;  // past the first 'put sphere'
    for (int i = 0; i < lines; ++i) {
      ASSERT_TRUE(ahead.Take(from, ObjectKind::kSphere, put)) << i;
      ASSERT_EQ(put.count, 2u);
      if (put.built == nullptr) {  // read by the parser: its values (the thread's: its object)
        ASSERT_EQ(put.properties[0].values[0], i);
        ASSERT_EQ(put.properties[1].values[0], 0.5);
      } else {
        ++built;
        const auto* sphere = std::get_if<scene::Sphere>(&put.built->shape);
        ASSERT_NE(sphere, nullptr) << i;
        ASSERT_EQ(sphere->center.x, i);
        ASSERT_EQ(sphere->center.z, 5);
        ASSERT_EQ(sphere->radius, 0.5);
      }
      Span put_word, keyword;
      TokenKind kind;
      if (i + 1 < lines) {
        ASSERT_TRUE(
            ReadPutKeyword(text, put.end, limits.max_identifier_length, put_word, keyword, kind));
        from = keyword.end;
      }
    }
    EXPECT_EQ(built, ahead.taken_from_thread());
    if (mode == ScanAhead::Mode::kWaitForThread) {
      EXPECT_GT(ahead.taken_from_thread(), lines * 6u / 10);
      EXPECT_LT(ahead.taken_from_thread(), lines * 3u / 4);
    }
  }
}

// Resident pages of the process (/proc/self/statm).
long ResidentPages() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident;
}

// A read file's pages before an offset leave the process's memory, and the text reads the
// same afterwards.
TEST(FlatPut, ReadTextLeavesMemoryBehindTheReader) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("release_" + std::to_string(::getpid()) + ".scn");
  std::string text;
  for (int i = 0; text.size() < (std::size_t{8} << 20); ++i)
    text += "put sphere center " + std::to_string(i) + ",0,5 radius 1 end\n";
  std::ofstream(path) << text;
  std::optional<SourceFile> source;
  std::string error;
  ASSERT_TRUE(SourceFile::Read(path.string(), Limits{}.max_file_bytes, source, error)) << error;
  ASSERT_EQ(source->text(), text);  // mapped, and every page touched
  const long before = ResidentPages();
  source->ReleaseBefore(static_cast<std::uint32_t>(text.size() / 2));
  const long released = before - ResidentPages();
  const long half = static_cast<long>(text.size() / 2 / ::sysconf(_SC_PAGESIZE));
  EXPECT_GT(released, half * 9 / 10);
  EXPECT_LE(released, half + 1);
  EXPECT_EQ(source->text(), text);
  std::filesystem::remove(path);
}

// A 12 MB file whose first line is wrong: the text of that line is read again for the
// diagnostic, after the loader gave its pages back. Outcome as the general path's.
TEST(FlatPut, DiagnosticsQuoteTextTheLoaderGaveBack) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("quote_" + std::to_string(::getpid()) + ".scn");
  std::string text = std::string(kPrelude) + "put sphere center 1,2,5 radius 0 end\n";
  for (int i = 0; text.size() < (std::size_t{12} << 20); ++i)
    text += "put sphere center " + std::to_string(i % 1000) + ",0,5 radius 1 end\n";
  text += "put sphere center 1,2,5 radius -1 end\n";
  std::ofstream(path) << text;
  std::string outcomes[2];
  for (int fast = 0; fast < 2; ++fast) {
    std::optional<SourceFile> source;
    std::string error;
    ASSERT_TRUE(SourceFile::Read(path.string(), Limits{}.max_file_bytes, source, error)) << error;
    LoadOptions options;
    options.find_standard_library = false;
    options.flat_fast_path = fast == 1;
    const LoadResult result = LoadScene(*source, Limits{}, options);
    outcomes[fast] = RenderText(result.files, result.diagnostics, /*color=*/false);
  }
  EXPECT_NE(outcomes[1].find("radius 0"), std::string::npos) << outcomes[1];
  EXPECT_EQ(outcomes[1], outcomes[0]);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace lancer::lang
