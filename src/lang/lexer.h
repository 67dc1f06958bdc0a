#pragma once

#include <cstddef>
#include <string_view>

#include "lang/diagnostic.h"
#include "lang/interner.h"
#include "lang/token.h"

namespace lancer::lang {

// Turns source text into tokens on demand. A malformed token is reported to the sink and
// returned as kError, and lexing goes on after it. The text must be followed by a NUL byte,
// as the text of a std::string (SourceFile's) or a string literal is.
class Lexer {
 public:
  // Spans are offset by `base`: the offset of this file among the files of one load.
  Lexer(std::string_view text, Interner& interner, DiagnosticSink& sink,
        std::size_t max_identifier_length, std::uint32_t base = 0);

  Token Next();
  // Lexes on from `offset` of the text (the parser's fast path has read up to it).
  void Seek(std::uint32_t offset) { pos_ = offset; }

 private:
  Token Make(TokenKind kind, std::uint32_t begin);
  Span At(std::uint32_t begin, std::uint32_t end) const { return {base_ + begin, base_ + end}; }
  Token Error(DiagnosticKind kind, std::uint32_t begin, std::string message);
  // The characters Next does not expect (errors, and '}' '&&' '||'), out of its way.
  [[gnu::cold]] Token LexUnusual(std::uint32_t begin, char c);
  // A '#' comment, up to the end of its line; pos_ is at the '#'.
  void SkipComment();
  Token LexNumber(std::uint32_t begin);
  [[gnu::cold]] Token LexNumberSlowly(std::uint32_t begin, bool is_float);
  // Habits from other languages ('//' and '/* */' comments, ';', '{'): reported once per
  // file each, then skipped as if they were not there. True when something was skipped.
  [[gnu::cold]] bool SkipForeignSyntax();
  Token LexIdentifier(std::uint32_t begin);
  // A string literal (lexer_string.cpp); pos_ is just past its opening quote.
  Token LexString(std::uint32_t begin);
  // Reads one escape sequence after a backslash into `out`; false (reported) when malformed.
  bool LexEscape(std::string& out);
  // Length of the valid UTF-8 sequence at pos_ (0 when invalid), and its code point.
  std::size_t Utf8Length(std::uint32_t* code_point) const;

  std::string_view text_;
  std::uint32_t pos_ = 0;
  Interner& interner_;
  DiagnosticSink& sink_;
  std::size_t max_identifier_length_;
  bool warned_comment_encoding_ = false;
  bool foreign_reported_[3] = {false, false, false};  // '//' or '/*', ';', braces
  std::uint32_t base_ = 0;
};

}  // namespace lancer::lang
