// Hostile or broken scene files: each must end with a clear error — never a crash, a hang or
// the OOM killer. The slow cases run with small limits, as a user would pass them as flags.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>

#include "lang/load_scene.h"

namespace lancer {
namespace {

using lang::DiagnosticKind;

lang::LoadResult Load(const std::string& text, const lang::Limits& limits = {}) {
  return lang::LoadScene(lang::SourceFile("hostile.scn", text), limits);
}

DiagnosticKind FirstKind(const lang::LoadResult& result) {
  EXPECT_FALSE(result.scene.has_value());
  EXPECT_FALSE(result.diagnostics.empty());
  return result.diagnostics.empty() ? DiagnosticKind::ExpectedToken
                                    : result.diagnostics.front().kind;
}

TEST(HostileInputs, TwoHundredThousandNestedParentheses) {
  const std::string text =
      "let x = " + std::string(200000, '(') + "1" + std::string(200000, ')') + "\n";
  const lang::LoadResult result = Load(text);
  EXPECT_EQ(FirstKind(result), DiagnosticKind::NestingTooDeep);
  EXPECT_EQ(result.diagnostics.size(), 1u);
}

TEST(HostileInputs, TwoHundredThousandNestedBlocks) {
  std::string text;
  for (int i = 0; i < 200000; ++i) text += "if true then ";
  const lang::LoadResult result = Load(text);
  EXPECT_EQ(FirstKind(result), DiagnosticKind::NestingTooDeep);
  EXPECT_EQ(result.diagnostics.size(), 1u);
}

const char* const kTwicePerLevel =
    "proc p(entier n)\n"
    "  if n > 0 then\n"
    "    p(n - 1)\n"
    "    p(n - 1)\n"
    "  end\n"
    "end\n"
    "p(90)\n";

TEST(HostileInputs, ExponentialRecursionStopsAtTheStepLimit) {
  lang::Limits limits;
  limits.max_steps = 100000;
  EXPECT_EQ(FirstKind(Load(kTwicePerLevel, limits)), DiagnosticKind::TooManySteps);
}

TEST(HostileInputs, ExponentialPutsStopAtTheObjectLimit) {
  lang::Limits limits;
  limits.max_objects = 5000;
  EXPECT_EQ(FirstKind(Load("proc p(entier n)\n"
                           "  put sphere center n, 0, 0 radius 1 end\n"
                           "  if n > 0 then p(n - 1) p(n - 1) end\n"
                           "end\n"
                           "p(90)\n",
                           limits)),
            DiagnosticKind::TooManyObjects);
}

TEST(HostileInputs, HundredMillionDeepRecursionStopsAtTheDefaultDepthLimit) {
  EXPECT_EQ(FirstKind(Load("proc p(entier n) if n > 0 then p(n - 1) end end\np(100000000)\n")),
            DiagnosticKind::RecursionTooDeep);
}

TEST(HostileInputs, IntegerPastTwoToTheSixtyThird) {
  EXPECT_EQ(FirstKind(Load("let x = 4611686018427387904 * 2\n")), DiagnosticKind::IntegerOverflow);
  EXPECT_EQ(
      FirstKind(Load("proc p(entier n) let m = n * n put sphere center m,0,0 radius 1 end end\n"
                     "p(4294967296)\n")),
      DiagnosticKind::IntegerOverflow);
}

TEST(HostileInputs, HugeExponent) {
  EXPECT_EQ(FirstKind(Load("put sphere center 0,0,0 radius 1e999999 end\n")),
            DiagnosticKind::NumberOutOfRange);
}

TEST(HostileInputs, ZeroOverZeroAsARadius) {
  EXPECT_EQ(FirstKind(Load("put sphere center 0,0,0 radius 0/0 end\n")),
            DiagnosticKind::DivisionByZero);
  EXPECT_EQ(
      FirstKind(Load("proc p(flottant z) put sphere center 0,0,0 radius z/z end end\np(0)\n")),
      DiagnosticKind::DivisionByZero);
}

TEST(HostileInputs, NulBytesAndInvalidUtf8) {
  EXPECT_EQ(FirstKind(Load(std::string("put\0 sphere", 11))), DiagnosticKind::InvalidCharacter);
  EXPECT_EQ(FirstKind(Load("let caf\xe9 = 1\n")), DiagnosticKind::InvalidUtf8);
  EXPECT_EQ(FirstKind(Load("# caf\xc3\x28\nput 1\n")), DiagnosticKind::InvalidUtf8);
}

TEST(HostileInputs, FiveMegabyteIdentifier) {
  const lang::LoadResult result = Load("let " + std::string(5 << 20, 'a') + " = 1\n");
  EXPECT_EQ(FirstKind(result), DiagnosticKind::IdentifierTooLong);
  EXPECT_EQ(result.diagnostics.size(), 1u);
}

TEST(HostileInputs, RandomBytesGiveDiagnosticsNotCrashes) {
  std::mt19937_64 random(20261212);
  for (int round = 0; round < 200; ++round) {
    std::string text(1 + random() % 2000, '\0');
    for (char& c : text) c = static_cast<char>(random());
    const lang::LoadResult result = Load(text);
    EXPECT_FALSE(result.scene.has_value() && !result.diagnostics.empty());
    // Printing every diagnostic must work too.
    lang::RenderText(lang::SourceFile("hostile.scn", text), result.diagnostics, true);
  }
}

TEST(HostileInputs, RandomTokenSoupGivesDiagnosticsNotCrashes) {
  const char* const words[] = {"put",   "sphere",    "center", "radius",  "end",       "let",
                               "x",     "=",         "(",      ")",       ",",         "1",
                               "2.5",   "-",         "*",      "/",       "if",        "then",
                               "else",  "proc",      "p",      "objet",   "translate", "by",
                               "light", "intensity", "camera", "ambient", "and",       "not"};
  std::mt19937_64 random(7);
  lang::Limits limits;
  limits.max_steps = 100000;
  for (int round = 0; round < 300; ++round) {
    std::string text;
    const int count = 1 + static_cast<int>(random() % 300);
    for (int i = 0; i < count; ++i) text += std::string(words[random() % std::size(words)]) + " ";
    const lang::LoadResult result = Load(text, limits);
    // A scene exactly when there is no error; every span inside the text; all of it printable.
    std::size_t errors = 0;
    for (const lang::Diagnostic& d : result.diagnostics) {
      errors += d.severity == lang::Severity::Error;
      EXPECT_LE(d.span.begin, d.span.end) << text;
      EXPECT_LE(d.span.end, text.size()) << text;
      for (const lang::Note& note : d.notes) EXPECT_LE(note.span.end, text.size()) << text;
    }
    EXPECT_EQ(result.scene.has_value(), errors == 0) << text;
    const std::string printed =
        lang::RenderText(lang::SourceFile("hostile.scn", text), result.diagnostics, false);
    EXPECT_EQ(printed.empty(), result.diagnostics.empty()) << text;
  }
}

}  // namespace
}  // namespace lancer
