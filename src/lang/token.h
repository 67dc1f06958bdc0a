#pragma once

#include <cstdint>
#include <string_view>

#include "lang/source.h"

namespace lancer::lang {

enum class TokenKind : std::uint8_t {
  kEof,
  kError,  // the lexer has reported it already
  kIdentifier,
  kInteger,
  kFloat,
  kString,  // its decoded text is interned: `symbol`
  // Punctuation and operators.
  kLeftParen,
  kRightParen,
  kComma,
  kAssign,
  kEqual,
  kNotEqual,
  kLess,
  kLessEqual,
  kGreater,
  kGreaterEqual,
  kPlus,
  kMinus,
  kStar,
  kSlash,
  kAmpAmp,
  kPipePipe,
  kBang,
  kLeftBracket,
  kRightBracket,
  kDot,
  kColon,
  // Reserved words.
  kAmbient,
  kCamera,
  kProc,
  kEnd,
  kLet,
  kPut,
  kIf,
  kThen,
  kElse,
  kSphere,
  kPlane,
  kBox,
  kLight,
  kTranslate,
  kRotate,
  kScale,
  kBy,
  kAnd,
  kOr,
  kNot,
  kTrue,
  kFalse,
  kPi,
  kFor,
  kFunc,
  kReturn,
  kInclude,
  kCylinder,
  kCone,
  kDisc,
  kTorus,
  kTriangle,
  kUnion,
  kIntersection,
  kDifference,
  kMesh,
};

// How a token reads in a message: "'end'", "end of file", "number '3.5'".
std::string_view TokenKindSpelling(TokenKind kind);
bool IsReservedWord(TokenKind kind);
// The reserved word spelled `text`, or kIdentifier.
TokenKind KeywordKind(std::string_view text);

using Symbol = std::uint32_t;

struct Token {
  TokenKind kind = TokenKind::kEof;
  Span span;
  union {
    std::int64_t integer;
    double number;
    Symbol symbol;
  };
  Token() : integer(0) {}
};

}  // namespace lancer::lang
