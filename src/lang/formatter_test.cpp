#include "lang/formatter.h"

#include <gtest/gtest.h>

#include <string>

#include "lang/parser.h"

namespace lancer::lang {
namespace {

// The formatted text, which must be a fixed point of the formatter.
std::string Format(const std::string& text) {
  const FormatResult result = FormatScene(text);
  EXPECT_TRUE(result.ok) << text;
  const FormatResult again = FormatScene(result.text);
  EXPECT_TRUE(again.ok) << result.text;
  EXPECT_EQ(again.text, result.text) << "not idempotent on:\n" << text;
  return result.text;
}

TEST(Formatter, IndentsBlocksByTwoSpaces) {
  EXPECT_EQ(Format("proc p(objet o, entier n)\n"
                   "if n < 1 then\n"
                   "else\n"
                   "put o\n"
                   "    p(translate o by 1, 0, 0 end, n - 1)\n"
                   "         end\n"
                   "end\n"),
            "proc p(objet o, entier n)\n"
            "  if n < 1 then\n"
            "  else\n"
            "    put o\n"
            "    p(translate o by 1, 0, 0 end, n - 1)\n"
            "  end\n"
            "end\n");
}

TEST(Formatter, AnElseIfClosesAtTheElse) {
  EXPECT_EQ(Format("if a then\nput o\nelse if b then\nput o\nend\nend\n"),
            "if a then\n"
            "  put o\n"
            "else if b then\n"
            "  put o\n"
            "end\n"
            "end\n");
}

TEST(Formatter, AThenOnItsOwnLineLinesUpWithItsIf) {
  // Annex A's layout.
  EXPECT_EQ(Format("proc r(entier n)\nif n < 1\nthen\nelse\nr(n - 1)\nend\nend\n"),
            "proc r(entier n)\n"
            "  if n < 1\n"
            "  then\n"
            "  else\n"
            "    r(n - 1)\n"
            "  end\n"
            "end\n");
}

TEST(Formatter, EveryObjectKeywordOfTheParserIndentsItsBlock) {
  // The formatter asks the parser which words open a block: a shape added to the language
  // is indented with no change to the formatter. The words of today's shapes and of those on
  // their way; a word that is not reserved (yet) is skipped.
  int objects = 0;
  for (const char* word : {"sphere", "plane", "box", "light", "cylinder", "cone", "disc", "torus",
                           "triangle", "mesh", "union", "intersection", "difference"}) {
    const TokenKind kind = KeywordKind(word);
    if (kind == TokenKind::kIdentifier) continue;
    EXPECT_TRUE(IsBlockOpener(kind)) << word;
    // A CSG operation's block holds its operands, a shape's its properties.
    const std::string_view w = word;
    const std::string body = w == "union" || w == "intersection" || w == "difference"
                                 ? "sphere center 0, 0, 5 radius 1 end"
                                 : "color 1, 2, 3";
    const std::string text = std::string("put ") + word + "\n" + body + "\nend\n";
    const FormatResult result = FormatScene(text);
    ASSERT_TRUE(result.ok) << word;
    EXPECT_EQ(result.text, std::string("put ") + word + "\n  " + body + "\nend\n");
    ++objects;
  }
  EXPECT_GE(objects, 4);
}

TEST(Formatter, KeepsABlockOnOneLineAndOnePropertyPerLine) {
  EXPECT_EQ(Format("put sphere center 0,0,5 radius 1 end\n"
                   "let b = box\n"
                   "center 0, 0, 5\n"
                   "\tlength 1, 1, 1\n"
                   "end\n"),
            "put sphere center 0, 0, 5 radius 1 end\n"
            "let b = box\n"
            "  center 0, 0, 5\n"
            "  length 1, 1, 1\n"
            "end\n");
}

TEST(Formatter, NestsLoopsFunctionsAndCamera) {
  EXPECT_EQ(Format("func sq(flottant x) : flottant\nreturn x * x\nend\n"
                   "for i = 1 to 3 step 1 do\nfor j = 1 to 2\nput sphere center i, j, 5 radius "
                   "sq(0.1) end\nend\nend\ncamera\nangle 0.8\nend\n"),
            "func sq(flottant x) : flottant\n"
            "  return x * x\n"
            "end\n"
            "for i = 1 to 3 step 1 do\n"
            "  for j = 1 to 2\n"
            "    put sphere center i, j, 5 radius sq(0.1) end\n"
            "  end\n"
            "end\n"
            "camera\n"
            "  angle 0.8\n"
            "end\n");
}

TEST(Formatter, IndentsWhatIsInsideBracketsLeftOpen) {
  EXPECT_EQ(Format("repeat(ball,\n300,\n5\n)\nlet v = [1,\n2, 3]\n"),
            "repeat(ball,\n"
            "  300,\n"
            "  5\n"
            ")\n"
            "let v = [1,\n"
            "  2, 3]\n");
}

TEST(Formatter, SeveralOpenersOnOneLineAreOneLevel) {
  EXPECT_EQ(Format("put translate sphere\nradius 1\nend by 1, 2, 3 end\n"),
            "put translate sphere\n"
            "  radius 1\n"
            "end by 1, 2, 3 end\n");
}

TEST(Formatter, SpacesBetweenTokens) {
  EXPECT_EQ(Format("let a=(1+2)*-3\nlet v=[ 1 ,2,3 ]\nlet c=v . x+cos (pi)\n"
                   "let d=not(a<=2)&&!true\nrepeat (ball , 300 , 5)\n"),
            "let a = (1 + 2) * -3\n"
            "let v = [1, 2, 3]\n"
            "let c = v.x + cos(pi)\n"
            "let d = not (a <= 2) && !true\n"
            "repeat(ball, 300, 5)\n");
}

TEST(Formatter, BinaryOrUnaryMinusAfterAValueKeepsTheAuthorsReading) {
  // 'center -1, …' is a property and a negative number, 'x - 1' a subtraction; both parse as
  // the grammar says whatever the spaces, so only the look is the author's.
  EXPECT_EQ(Format("let x = 2\nput sphere center -1, x -1, x - 1 radius x-1 end\n"),
            "let x = 2\n"
            "put sphere center -1, x -1, x - 1 radius x - 1 end\n");
}

TEST(Formatter, KeepsCommentsWhereTheyAre) {
  EXPECT_EQ(Format("# a scene\n"
                   "camera   # the eye\n"
                   "  angle 0.7        # field of view\n"
                   "  distance 5 # how far\n"
                   "   # on its own line\n"
                   "end\n"
                   "put sphere center 0, 0, 5 radius 1 end    # after a block\n"),
            "# a scene\n"
            "camera        # the eye\n"
            "  angle 0.7   # field of view\n"
            "  distance 5  # how far\n"
            "  # on its own line\n"
            "end\n"
            "put sphere center 0, 0, 5 radius 1 end  # after a block\n");
}

TEST(Formatter, AlignsCommentsByCharactersNotBytes) {
  EXPECT_EQ(Format("let décalage = 1 # é\nlet d = 2 # d\n"),
            "let décalage = 1  # é\n"
            "let d = 2         # d\n");
}

TEST(Formatter, BlankLinesAndLineEnds) {
  EXPECT_EQ(Format("\n\n\r\nlet a = 1   \r\n\n\n\nlet b = 2 # x  \r\n\n\n"),
            "let a = 1\n"
            "\n"
            "let b = 2  # x\n");
  EXPECT_EQ(Format(""), "");
  EXPECT_EQ(Format("\n \n\t\n"), "");
  EXPECT_EQ(Format("let a = 1"), "let a = 1\n");
}

TEST(Formatter, KeepsTheSpellingOfEveryToken) {
  EXPECT_EQ(Format("let s = \"caf\\u{E9} \\\"x\\\" # not a comment\"\nlet n = 1e3+.5+2.50\n"),
            "let s = \"caf\\u{E9} \\\"x\\\" # not a comment\"\n"
            "let n = 1e3 + .5 + 2.50\n");
}

TEST(Formatter, ASyntaxErrorIsReturnedAndNothingFormatted) {
  const FormatResult result = FormatScene("put sphere center 0, 0, 5 radius 1\nlet = 3\n");
  EXPECT_FALSE(result.ok);
  EXPECT_TRUE(result.text.empty());
  ASSERT_FALSE(result.diagnostics.empty());
  EXPECT_EQ(result.diagnostics.front().severity, Severity::Error);
}

TEST(Formatter, AnUnknownPropertyDoesNotPreventFormatting) {
  EXPECT_EQ(Format("put sphere radus 1 center 1,2,3 end\nproc p()\ncamera angle 1 end\nend\n"),
            "put sphere radus 1 center 1, 2, 3 end\n"
            "proc p()\n"
            "  camera angle 1 end\n"
            "end\n");
}

TEST(Formatter, ALexicalErrorIsReturned) {
  const FormatResult result = FormatScene("let a = 12abc\n");
  EXPECT_FALSE(result.ok);
  ASSERT_FALSE(result.diagnostics.empty());
  EXPECT_EQ(result.diagnostics.front().kind, DiagnosticKind::InvalidNumber);
}

TEST(Formatter, AForeignHabitIsAnErrorNotSilentlyDropped) {
  // ';' is skipped by the lexer after its error: formatting would lose it, so it is refused.
  EXPECT_FALSE(FormatScene("let a = 1;\n").ok);
  EXPECT_FALSE(FormatScene("let a = 1 // comment\n").ok);
}

}  // namespace
}  // namespace lancer::lang
