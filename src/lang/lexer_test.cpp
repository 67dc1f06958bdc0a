#include "lang/lexer.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>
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

// Every decimal is the double nearest to it, whichever path the lexer takes (the one-pass fast
// path up to 15 digits, std::from_chars beyond): compared with strtod, bit for bit.
TEST(Lexer, DecimalsAreCorrectlyRounded) {
  std::mt19937_64 random(7);
  std::vector<std::string> texts = {"0.1",
                                    "1.",
                                    ".5",
                                    "123456789012345.",
                                    "1234567890123456.7",
                                    "0.0000000000000000000001",
                                    "0.00000000000000000000001",
                                    "9007199254740993.0",
                                    "999999999999999.",
                                    "3.14159265358979"};
  for (int i = 0; i < 2000; ++i) {
    std::string text = std::to_string(random() % 1000000000000000000ull);
    text = text.substr(0, 1 + random() % text.size());
    const std::size_t point = random() % (text.size() + 1);
    text.insert(point, ".");
    texts.push_back(text);
  }
  std::string joined;
  for (const std::string& text : texts) joined += text + " ";
  Lexed lexed;
  Lex(joined, lexed);
  ASSERT_EQ(lexed.sink.error_count(), 0u);
  ASSERT_EQ(lexed.tokens.size(), texts.size() + 1);
  for (std::size_t i = 0; i < texts.size(); ++i) {
    ASSERT_EQ(lexed.tokens[i].kind, TokenKind::kFloat) << texts[i];
    EXPECT_EQ(lexed.tokens[i].number, std::strtod(texts[i].c_str(), nullptr)) << texts[i];
  }
}

TEST(Lexer, IntegersUpToTheirLimit) {
  Lexed lexed;
  Lex("999999999999999999 9223372036854775807 9223372036854775808", lexed);
  ASSERT_EQ(lexed.tokens.size(), 4u);
  EXPECT_EQ(lexed.tokens[0].integer, 999999999999999999);
  EXPECT_EQ(lexed.tokens[1].integer, 9223372036854775807);
  EXPECT_EQ(lexed.tokens[2].kind, TokenKind::kError);  // outside 64 bits: reported
  EXPECT_EQ(lexed.sink.error_count(), 1u);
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
