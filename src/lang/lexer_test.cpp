#include "lang/lexer.h"

#include <gtest/gtest.h>

#include <vector>

namespace lancer::lang {
namespace {

struct Lexed {
  std::vector<Token> tokens;
  DiagnosticSink sink;
  Interner interner;
};

void Lex(std::string_view text, Lexed& out) {
  Lexer lexer(text, out.interner, out.sink, 1024);
  for (;;) {
    out.tokens.push_back(lexer.Next());
    if (out.tokens.back().kind == TokenKind::kEof) break;
  }
}

TEST(Lexer, NumbersKeepTheirType) {
  Lexed lexed;
  Lex("42 4.5 .5 1e3 2.5E-2", lexed);
  ASSERT_EQ(lexed.tokens.size(), 6u);
  EXPECT_EQ(lexed.tokens[0].kind, TokenKind::kInteger);
  EXPECT_EQ(lexed.tokens[0].integer, 42);
  EXPECT_EQ(lexed.tokens[1].kind, TokenKind::kFloat);
  EXPECT_DOUBLE_EQ(lexed.tokens[1].number, 4.5);
  EXPECT_DOUBLE_EQ(lexed.tokens[2].number, 0.5);
  EXPECT_DOUBLE_EQ(lexed.tokens[3].number, 1000);
  EXPECT_DOUBLE_EQ(lexed.tokens[4].number, 0.025);
  EXPECT_EQ(lexed.sink.error_count(), 0u);
}

TEST(Lexer, CommentsAndWhiteSpaceAreSkipped) {
  Lexed lexed;
  Lex("# a comment\r\n\tput # another\nend", lexed);
  ASSERT_EQ(lexed.tokens.size(), 3u);
  EXPECT_EQ(lexed.tokens[0].kind, TokenKind::kPut);
  EXPECT_EQ(lexed.tokens[1].kind, TokenKind::kEnd);
}

TEST(Lexer, OperatorsOfOneAndTwoCharacters) {
  Lexed lexed;
  Lex("= == != ! < <= > >= && || + - * / ( ) ,", lexed);
  const std::vector<TokenKind> expected = {
      TokenKind::kAssign, TokenKind::kEqual,     TokenKind::kNotEqual,  TokenKind::kBang,
      TokenKind::kLess,   TokenKind::kLessEqual, TokenKind::kGreater,   TokenKind::kGreaterEqual,
      TokenKind::kAmpAmp, TokenKind::kPipePipe,  TokenKind::kPlus,      TokenKind::kMinus,
      TokenKind::kStar,   TokenKind::kSlash,     TokenKind::kLeftParen, TokenKind::kRightParen,
      TokenKind::kComma,  TokenKind::kEof};
  ASSERT_EQ(lexed.tokens.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_EQ(lexed.tokens[i].kind, expected[i]) << i;
}

TEST(Lexer, ReservedWordsAndIdentifiers) {
  Lexed lexed;
  Lex("sphere spheres object décalage pi", lexed);
  EXPECT_EQ(lexed.tokens[0].kind, TokenKind::kSphere);
  EXPECT_EQ(lexed.tokens[1].kind, TokenKind::kIdentifier);
  EXPECT_EQ(lexed.tokens[2].kind, TokenKind::kIdentifier);
  EXPECT_EQ(lexed.tokens[2].symbol, kSymObject);
  EXPECT_EQ(lexed.tokens[3].kind, TokenKind::kIdentifier);
  EXPECT_EQ(lexed.interner.Name(lexed.tokens[3].symbol), "décalage");
  EXPECT_EQ(lexed.tokens[4].kind, TokenKind::kPi);
}

TEST(Lexer, BadTokensAreReportedAndLexingGoesOn) {
  Lexed lexed;
  Lex("@ 12abc 1e999 99999999999999999999 & x", lexed);
  ASSERT_EQ(lexed.sink.error_count(), 5u);
  EXPECT_EQ(lexed.sink.diagnostics()[0].kind, DiagnosticKind::InvalidCharacter);
  EXPECT_EQ(lexed.sink.diagnostics()[1].kind, DiagnosticKind::InvalidNumber);
  EXPECT_EQ(lexed.sink.diagnostics()[2].kind, DiagnosticKind::NumberOutOfRange);
  EXPECT_EQ(lexed.sink.diagnostics()[3].kind, DiagnosticKind::NumberOutOfRange);
  EXPECT_EQ(lexed.sink.diagnostics()[4].kind, DiagnosticKind::InvalidCharacter);
  EXPECT_EQ(lexed.tokens.back().kind, TokenKind::kEof);
  EXPECT_EQ(lexed.tokens[lexed.tokens.size() - 2].kind, TokenKind::kIdentifier);
}

TEST(Lexer, InvalidUtf8AndNulAreErrors) {
  Lexed lexed;
  Lex(std::string_view("ab\xff"
                       "c \0 d",
                       8),
      lexed);
  ASSERT_EQ(lexed.sink.error_count(), 2u);
  EXPECT_EQ(lexed.sink.diagnostics()[0].kind, DiagnosticKind::InvalidUtf8);
  EXPECT_EQ(lexed.sink.diagnostics()[0].span.begin, 2u);
  EXPECT_EQ(lexed.sink.diagnostics()[1].kind, DiagnosticKind::InvalidCharacter);
}

TEST(Lexer, OverlongIdentifierIsAnError) {
  Lexed lexed;
  const std::string name(2000, 'a');
  Lex(name, lexed);
  ASSERT_EQ(lexed.sink.error_count(), 1u);
  EXPECT_EQ(lexed.sink.diagnostics()[0].kind, DiagnosticKind::IdentifierTooLong);
}

TEST(Lexer, SpansAreByteRanges) {
  Lexed lexed;
  Lex("let  boule", lexed);
  EXPECT_EQ(lexed.tokens[1].span.begin, 5u);
  EXPECT_EQ(lexed.tokens[1].span.end, 10u);
}

}  // namespace
}  // namespace lancer::lang
