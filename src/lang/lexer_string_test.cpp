#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lang/lexer.h"
#include "lang/paths.h"

namespace lancer::lang {
namespace {

struct Lexed {
  std::vector<Token> tokens;
  DiagnosticSink sink;
  Interner interner;
  std::string text;
};

void Lex(std::string text, Lexed& out) {
  out.text = std::move(text);
  Lexer lexer(out.text, out.interner, out.sink, 1024);
  for (;;) {
    out.tokens.push_back(lexer.Next());
    if (out.tokens.back().kind == TokenKind::kEof) break;
  }
}

std::string Decoded(const Lexed& lexed, std::size_t i) {
  EXPECT_EQ(lexed.tokens[i].kind, TokenKind::kString);
  return std::string(lexed.interner.Name(lexed.tokens[i].symbol));
}

TEST(LexerString, PlainTextIsItsValue) {
  Lexed lexed;
  Lex(R"(image "wood.png" end)", lexed);
  ASSERT_EQ(lexed.tokens.size(), 4u);
  EXPECT_EQ(Decoded(lexed, 1), "wood.png");
  EXPECT_EQ(lexed.tokens[1].span.begin, 6u);
  EXPECT_EQ(lexed.tokens[1].span.end, 16u);  // both quotes included
  EXPECT_EQ(lexed.tokens[2].kind, TokenKind::kEnd);
  EXPECT_EQ(lexed.sink.error_count(), 0u);
}

TEST(LexerString, EscapesAreDecoded) {
  Lexed lexed;
  Lex(R"("a\"b\\c\nd\te" "\u{41}\u{e9}\u{20AC}\u{1F600}" "")", lexed);
  ASSERT_EQ(lexed.sink.error_count(), 0u);
  EXPECT_EQ(Decoded(lexed, 0), "a\"b\\c\nd\te");
  // U+0041 'A', U+00E9 'é' (C3 A9), U+20AC '€' (E2 82 AC), U+1F600 (F0 9F 98 80).
  EXPECT_EQ(Decoded(lexed, 1), "A\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80");
  EXPECT_EQ(Decoded(lexed, 2), "");
}

TEST(LexerString, Utf8TextIsKept) {
  Lexed lexed;
  Lex("\"d\xC3\xA9"
      "cor/\xE6\x9C\xA8.png\"",
      lexed);
  ASSERT_EQ(lexed.sink.error_count(), 0u);
  EXPECT_EQ(Decoded(lexed, 0),
            "d\xC3\xA9"
            "cor/\xE6\x9C\xA8.png");
}

TEST(LexerString, EqualTextsAreOneSymbol) {
  Lexed lexed;
  Lex(R"("a.scn" "\u{61}.scn")", lexed);
  EXPECT_EQ(lexed.tokens[0].symbol, lexed.tokens[1].symbol);
}

TEST(LexerString, UnterminatedStringStopsAtTheLineEnd) {
  Lexed lexed;
  Lex("let f = \"wood.png\nput x", lexed);
  ASSERT_EQ(lexed.sink.error_count(), 1u);
  const Diagnostic& error = lexed.sink.diagnostics()[0];
  EXPECT_EQ(error.kind, DiagnosticKind::UnterminatedString);
  EXPECT_EQ(error.span.begin, 8u);
  EXPECT_EQ(error.span.end, 17u);
  // Lexing goes on with the next line.
  EXPECT_EQ(lexed.tokens[3].kind, TokenKind::kError);
  EXPECT_EQ(lexed.tokens[4].kind, TokenKind::kPut);
}

TEST(LexerString, UnterminatedAtTheEndOfTheFile) {
  Lexed lexed;
  Lex("\"abc", lexed);
  ASSERT_EQ(lexed.sink.error_count(), 1u);
  EXPECT_EQ(lexed.sink.diagnostics()[0].kind, DiagnosticKind::UnterminatedString);
  EXPECT_EQ(lexed.tokens.back().kind, TokenKind::kEof);
}

TEST(LexerString, BadEscapesAreReportedOneByOne) {
  Lexed lexed;
  Lex(R"("\q" "\u{110000}" "\u{D800}" "\u41" "\u{}" "\u{1234567}")", lexed);
  ASSERT_EQ(lexed.sink.error_count(), 6u);
  for (const Diagnostic& d : lexed.sink.diagnostics())
    EXPECT_EQ(d.kind, DiagnosticKind::InvalidEscape) << d.message;
  EXPECT_EQ(lexed.sink.diagnostics()[0].span.begin, 1u);
  EXPECT_EQ(lexed.sink.diagnostics()[0].span.end, 3u);
  // Each bad string is one error token, and the strings after it are still read.
  EXPECT_EQ(lexed.tokens.size(), 7u);
}

TEST(LexerString, InvalidUtf8AndControlCharactersAreErrors) {
  Lexed lexed;
  Lex("\"a\xE9z\" \"b\x01\" \"tab\tok\"", lexed);
  ASSERT_EQ(lexed.sink.error_count(), 2u);
  EXPECT_EQ(lexed.sink.diagnostics()[0].kind, DiagnosticKind::InvalidUtf8);
  EXPECT_EQ(lexed.sink.diagnostics()[0].span.begin, 2u);
  EXPECT_EQ(lexed.sink.diagnostics()[1].kind, DiagnosticKind::InvalidCharacter);
  EXPECT_EQ(Decoded(lexed, 2), "tab\tok");
}

TEST(LexerString, NewPunctuationAndReservedWords) {
  Lexed lexed;
  Lex("[ ] . : for func return include to step do", lexed);
  const std::vector<TokenKind> expected = {
      TokenKind::kLeftBracket, TokenKind::kRightBracket, TokenKind::kDot,
      TokenKind::kColon,       TokenKind::kFor,          TokenKind::kFunc,
      TokenKind::kReturn,      TokenKind::kInclude,      TokenKind::kIdentifier,
      TokenKind::kIdentifier,  TokenKind::kIdentifier,   TokenKind::kEof};
  ASSERT_EQ(lexed.tokens.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_EQ(lexed.tokens[i].kind, expected[i]) << i;
}

TEST(ScenePaths, RelativeNamesAreFromTheSceneFolder) {
  EXPECT_EQ(ResolveFromScene("scenes/a.scn", "tex/wood.png"), "scenes/tex/wood.png");
  EXPECT_EQ(ResolveFromScene("a.scn", "wood.png"), "wood.png");
  EXPECT_EQ(ResolveFromScene("/x/y/a.scn", "../w.png"), "/x/y/../w.png");
  EXPECT_EQ(ResolveFromScene("scenes/a.scn", "/abs/w.png"), "/abs/w.png");
  EXPECT_EQ(FolderOf("scenes/a.scn"), "scenes");
  EXPECT_EQ(FolderOf("a.scn"), ".");
  EXPECT_EQ(FolderOf("/a.scn"), "/");
}

}  // namespace
}  // namespace lancer::lang
