#include "lang/lexer.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "lang/scan.h"
#include "lang/utf8.h"

namespace lancer::lang {
namespace {

using scan::ClassOf;
using scan::IsDigit;
using scan::IsIdentifierPart;
using scan::IsIdentifierStart;
using scan::kForeign;
using scan::kLetter;
using scan::kSpace;

struct Spelling {
  TokenKind kind;
  std::string_view text;
};

constexpr Spelling kSpellings[] = {
    {TokenKind::kEof, "end of file"},
    {TokenKind::kError, "invalid token"},
    {TokenKind::kIdentifier, "identifier"},
    {TokenKind::kInteger, "integer"},
    {TokenKind::kFloat, "number"},
    {TokenKind::kString, "string"},
    {TokenKind::kLeftParen, "'('"},
    {TokenKind::kRightParen, "')'"},
    {TokenKind::kComma, "','"},
    {TokenKind::kAssign, "'='"},
    {TokenKind::kEqual, "'=='"},
    {TokenKind::kNotEqual, "'!='"},
    {TokenKind::kLess, "'<'"},
    {TokenKind::kLessEqual, "'<='"},
    {TokenKind::kGreater, "'>'"},
    {TokenKind::kGreaterEqual, "'>='"},
    {TokenKind::kPlus, "'+'"},
    {TokenKind::kMinus, "'-'"},
    {TokenKind::kStar, "'*'"},
    {TokenKind::kSlash, "'/'"},
    {TokenKind::kAmpAmp, "'&&'"},
    {TokenKind::kPipePipe, "'||'"},
    {TokenKind::kBang, "'!'"},
    {TokenKind::kLeftBracket, "'['"},
    {TokenKind::kRightBracket, "']'"},
    {TokenKind::kDot, "'.'"},
    {TokenKind::kColon, "':'"},
    {TokenKind::kAmbient, "'ambient'"},
    {TokenKind::kCamera, "'camera'"},
    {TokenKind::kProc, "'proc'"},
    {TokenKind::kEnd, "'end'"},
    {TokenKind::kLet, "'let'"},
    {TokenKind::kPut, "'put'"},
    {TokenKind::kIf, "'if'"},
    {TokenKind::kThen, "'then'"},
    {TokenKind::kElse, "'else'"},
    {TokenKind::kSphere, "'sphere'"},
    {TokenKind::kPlane, "'plane'"},
    {TokenKind::kBox, "'box'"},
    {TokenKind::kLight, "'light'"},
    {TokenKind::kTranslate, "'translate'"},
    {TokenKind::kRotate, "'rotate'"},
    {TokenKind::kScale, "'scale'"},
    {TokenKind::kBy, "'by'"},
    {TokenKind::kAnd, "'and'"},
    {TokenKind::kOr, "'or'"},
    {TokenKind::kNot, "'not'"},
    {TokenKind::kTrue, "'true'"},
    {TokenKind::kFalse, "'false'"},
    {TokenKind::kPi, "'pi'"},
    {TokenKind::kFor, "'for'"},
    {TokenKind::kFunc, "'func'"},
    {TokenKind::kReturn, "'return'"},
    {TokenKind::kInclude, "'include'"},
    {TokenKind::kCylinder, "'cylinder'"},
    {TokenKind::kCone, "'cone'"},
    {TokenKind::kDisc, "'disc'"},
    {TokenKind::kTorus, "'torus'"},
    {TokenKind::kTriangle, "'triangle'"},
    {TokenKind::kUnion, "'union'"},
    {TokenKind::kIntersection, "'intersection'"},
    {TokenKind::kDifference, "'difference'"},
    {TokenKind::kMesh, "'mesh'"},
};

constexpr bool SpellingsFollowTheEnum() {
  for (std::size_t i = 0; i < std::size(kSpellings); ++i) {
    if (static_cast<std::size_t>(kSpellings[i].kind) != i) return false;
  }
  return std::size(kSpellings) == static_cast<std::size_t>(TokenKind::kMesh) + 1;
}
static_assert(SpellingsFollowTheEnum(), "kSpellings must list every TokenKind in order");

// The reserved words added after the seed's ('for', 'func', 'return', 'include').
TokenKind LateKeywordKind(std::string_view text) {
  if (text == "for") return TokenKind::kFor;
  if (text == "func") return TokenKind::kFunc;
  if (text == "return") return TokenKind::kReturn;
  if (text == "include") return TokenKind::kInclude;
  return TokenKind::kIdentifier;
}

// The shapes' reserved words added after the seed's.
TokenKind ShapeKeywordKind(std::string_view text) {
  if (text == "cylinder") return TokenKind::kCylinder;
  if (text == "cone") return TokenKind::kCone;
  if (text == "disc") return TokenKind::kDisc;
  if (text == "torus") return TokenKind::kTorus;
  if (text == "triangle") return TokenKind::kTriangle;
  if (text == "union") return TokenKind::kUnion;
  if (text == "intersection") return TokenKind::kIntersection;
  if (text == "difference") return TokenKind::kDifference;
  if (text == "mesh") return TokenKind::kMesh;
  return TokenKind::kIdentifier;
}

}  // namespace

std::string_view TokenKindSpelling(TokenKind kind) {
  return kSpellings[static_cast<int>(kind)].text;
}

bool IsReservedWord(TokenKind kind) { return kind >= TokenKind::kAmbient; }

TokenKind KeywordKind(std::string_view text) {
  // Dispatch on the length and first letter, then compare with the one or two candidates:
  // every identifier of a file passes through here.
  const auto is = [&](std::string_view word, TokenKind kind) {
    return text == word ? kind : TokenKind::kIdentifier;
  };
  if (text.size() < 2 || text.size() > 12) return TokenKind::kIdentifier;
  if (text.size() >= 4 && (text[0] == 'c' || text[0] == 'd' || text[0] == 't' || text[0] == 'u' ||
                           text[0] == 'i' || text[0] == 'm')) {
    if (const TokenKind kind = ShapeKeywordKind(text); kind != TokenKind::kIdentifier) return kind;
  }
  if (text.size() >= 3 && text.size() <= 7 &&
      (text[0] == 'f' || text[0] == 'r' || text[0] == 'i')) {
    if (const TokenKind kind = LateKeywordKind(text); kind != TokenKind::kIdentifier) return kind;
  }
  switch (text[0]) {
    case 'a':
      if (text.size() == 3) return is("and", TokenKind::kAnd);
      return is("ambient", TokenKind::kAmbient);
    case 'b':
      if (text.size() == 2) return is("by", TokenKind::kBy);
      return is("box", TokenKind::kBox);
    case 'c':
      return is("camera", TokenKind::kCamera);
    case 'e':
      if (text.size() == 3) return is("end", TokenKind::kEnd);
      return is("else", TokenKind::kElse);
    case 'f':
      return is("false", TokenKind::kFalse);
    case 'i':
      return is("if", TokenKind::kIf);
    case 'l':
      if (text.size() == 3) return is("let", TokenKind::kLet);
      return is("light", TokenKind::kLight);
    case 'n':
      return is("not", TokenKind::kNot);
    case 'o':
      return is("or", TokenKind::kOr);
    case 'p':
      switch (text.size()) {
        case 2:
          return is("pi", TokenKind::kPi);
        case 3:
          return is("put", TokenKind::kPut);
        case 4:
          return is("proc", TokenKind::kProc);
        default:
          return is("plane", TokenKind::kPlane);
      }
    case 'r':
      return is("rotate", TokenKind::kRotate);
    case 's':
      if (text.size() == 5) return is("scale", TokenKind::kScale);
      return is("sphere", TokenKind::kSphere);
    case 't':
      if (text.size() == 4) {
        if (text == "then") return TokenKind::kThen;
        return is("true", TokenKind::kTrue);
      }
      return is("translate", TokenKind::kTranslate);
    default:
      return TokenKind::kIdentifier;
  }
}

Lexer::Lexer(std::string_view text, Interner& interner, DiagnosticSink& sink,
             std::size_t max_identifier_length, std::uint32_t base)
    : text_(text),
      // A UTF-8 byte-order mark at the start of a file (some editors write one) is skipped.
      pos_(text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0),
      interner_(interner),
      sink_(sink),
      max_identifier_length_(max_identifier_length),
      base_(base) {}

Token Lexer::Make(TokenKind kind, std::uint32_t begin) {
  Token token;
  token.kind = kind;
  token.span = At(begin, pos_);
  return token;
}

Token Lexer::Error(DiagnosticKind kind, std::uint32_t begin, std::string message) {
  sink_.Error(kind, At(begin, pos_), std::move(message));
  return Make(TokenKind::kError, begin);
}

// Code points that may appear in a name: letters of the Latin, Greek and Cyrillic alphabets
// and of the East Asian scripts. Other characters (x, −, a no-break space…) are errors, so that
// '2 × 3' does not read as a name.
bool IsLetterCodePoint(std::uint32_t code) {
  if (code >= 0xC0 && code <= 0x24F) return code != 0xD7 && code != 0xF7;
  return (code >= 0x370 && code <= 0x3FF && code != 0x37E && code != 0x387) ||
         (code >= 0x400 && code <= 0x52F) || (code >= 0x1E00 && code <= 0x1FFF) ||
         (code >= 0x3040 && code <= 0x9FFF) || (code >= 0xAC00 && code <= 0xD7AF);
}

// The message for a character that is not part of the language, with the ASCII one that
// was probably meant (text pasted from a word processor is full of them).
static std::string UnexpectedCodePoint(std::string_view spelled, std::uint32_t code) {
  char number[16];
  std::snprintf(number, sizeof number, "U+%04X", code);
  if (code == 0xA0 || code == 0x202F || code == 0x2007) {
    return std::string("unexpected no-break space (") + number + "); use an ordinary space";
  }
  const char* meant = nullptr;
  switch (code) {
    case 0xD7:
      meant = "*";
      break;
    case 0xF7:
      meant = "/";
      break;
    case 0x2212:
    case 0x2013:
    case 0x2014:
      meant = "-";
      break;
    case 0x2264:
      meant = "<=";
      break;
    case 0x2265:
      meant = ">=";
      break;
    case 0x2260:
      meant = "!=";
      break;
    case 0x2227:
      meant = "and";
      break;
    case 0x2228:
      meant = "or";
      break;
    case 0xAC:
      meant = "not";
      break;
    default:
      break;
  }
  std::string message = "unexpected character '" + std::string(spelled) + "' (" + number + ")";
  if (meant) message += std::string("; did you mean '") + meant + "'?";
  return message;
}

std::size_t Lexer::Utf8Length(std::uint32_t* code_point) const {
  return Utf8Sequence(text_, pos_, code_point);
}

bool Lexer::SkipForeignSyntax() {
  const char c = text_[pos_];
  const char next = text_.data()[pos_ + 1];
  const std::uint32_t begin = pos_;
  const auto report = [&](std::uint32_t length, std::string message) {
    const int habit = c == '/' ? 0 : c == ';' ? 1 : 2;
    if (foreign_reported_[habit]) return;
    foreign_reported_[habit] = true;
    sink_.Error(DiagnosticKind::ForeignSyntax, {begin, begin + length}, std::move(message));
  };
  if (c == '/' && (next == '/' || next == '*')) {
    // Read as the comment it was meant to be, so that nothing in it is checked.
    if (next == '/') {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      const std::size_t close = text_.find("*/", pos_ + 2);
      pos_ = close == std::string_view::npos ? static_cast<std::uint32_t>(text_.size())
                                             : static_cast<std::uint32_t>(close + 2);
    }
    report(2, std::string("'") + c + next + "' does not start a comment; comments start with '#'");
    return true;
  }
  if (c == ';') {
    ++pos_;
    report(1, "a statement needs no ';' at its end; remove it (and every other ';')");
    return true;
  }
  if (c == '{') {
    ++pos_;
    report(1, "blocks are not written with braces: a block is closed by 'end'");
    return true;
  }
  return false;
}

void Lexer::SkipComment() {
  while (pos_ < text_.size() && text_[pos_] != '\n') {
    // Comments are text too: their bytes must be UTF-8.
    if (static_cast<unsigned char>(text_[pos_]) >= 0x80) {
      const std::size_t length = Utf8Length(nullptr);
      if (length == 0) {
        // Only a warning: a comment does not change the scene, and files saved as
        // Latin-1 with accented comments are common. Once per file is enough.
        if (!warned_comment_encoding_) {
          warned_comment_encoding_ = true;
          char code[8];
          std::snprintf(code, sizeof code, "0x%02x", static_cast<unsigned char>(text_[pos_]));
          sink_.Warning(
              DiagnosticKind::InvalidUtf8, At(pos_, pos_ + 1),
              std::string("invalid UTF-8 byte ") + code +
                  " in a comment; scene files are UTF-8 text (was this one saved as Latin-1?)");
        }
        ++pos_;
      } else {
        pos_ += static_cast<std::uint32_t>(length);
      }
      continue;
    }
    ++pos_;
  }
}

Token Lexer::Next() {
  // Skip white space and comments. The text is followed by a NUL byte (see the header), which
  // belongs to no class: the scans stop at the end without a bounds check. The scans move a
  // local cursor: stores through a `char` pointer might alias pos_, which would keep it in
  // memory on every byte.
  const char* const data = text_.data();
  std::uint32_t pos = pos_;
  for (;;) {
    while (ClassOf(data[pos]) & kSpace) ++pos;
    pos_ = pos;
    if (data[pos] == '#') {
      SkipComment();
    } else if (!(ClassOf(data[pos]) & kForeign) || !SkipForeignSyntax()) {
      break;
    }
    pos = pos_;
  }
  const std::uint32_t begin = pos;
  if (pos >= text_.size()) return Make(TokenKind::kEof, begin);
  const char c = data[pos];
  if (IsDigit(c) || (c == '.' && IsDigit(data[pos + 1]))) return LexNumber(begin);
  if (IsIdentifierStart(c) || static_cast<unsigned char>(c) >= 0x80) return LexIdentifier(begin);
  pos_ = pos + 1;
  const auto either = [&](char next, TokenKind two, TokenKind one) {
    if (data[pos_] != next) return Make(one, begin);
    ++pos_;
    return Make(two, begin);
  };
  switch (c) {
    case '(':
      return Make(TokenKind::kLeftParen, begin);
    case ')':
      return Make(TokenKind::kRightParen, begin);
    case ',':
      return Make(TokenKind::kComma, begin);
    case '+':
      return Make(TokenKind::kPlus, begin);
    case '-':
      return Make(TokenKind::kMinus, begin);
    case '*':
      return Make(TokenKind::kStar, begin);
    case '/':
      return Make(TokenKind::kSlash, begin);
    case '[':
      return Make(TokenKind::kLeftBracket, begin);
    case ']':
      return Make(TokenKind::kRightBracket, begin);
    case '.':
      return Make(TokenKind::kDot, begin);
    case ':':
      return Make(TokenKind::kColon, begin);
    case '"':
      return LexString(begin);
    case '=':
      return either('=', TokenKind::kEqual, TokenKind::kAssign);
    case '!':
      return either('=', TokenKind::kNotEqual, TokenKind::kBang);
    case '<':
      return either('=', TokenKind::kLessEqual, TokenKind::kLess);
    case '>':
      return either('=', TokenKind::kGreaterEqual, TokenKind::kGreater);
    default:
      return LexUnusual(begin, c);
  }
}

Token Lexer::LexUnusual(std::uint32_t begin, char c) {
  const auto follows = [&](char next) {
    if (pos_ < text_.size() && text_[pos_] == next) {
      ++pos_;
      return true;
    }
    return false;
  };
  switch (c) {
    case '}':
      // Read as the 'end' it stands for; the brace that opened it was reported.
      if (!foreign_reported_[2]) {
        foreign_reported_[2] = true;
        sink_.Error(DiagnosticKind::ForeignSyntax, {begin, begin + 1},
                    "blocks are not written with braces: a block is closed by 'end'");
      }
      return Make(TokenKind::kEnd, begin);
    case '&':
      if (follows('&')) return Make(TokenKind::kAmpAmp, begin);
      return Error(DiagnosticKind::InvalidCharacter, begin,
                   "unexpected character '&'; did you mean '&&'?");
    case '|':
      if (follows('|')) return Make(TokenKind::kPipePipe, begin);
      return Error(DiagnosticKind::InvalidCharacter, begin,
                   "unexpected character '|'; did you mean '||'?");
    case '\0':
      return Error(DiagnosticKind::InvalidCharacter, begin, "unexpected NUL byte");
    default:
      break;
  }
  std::string message;
  if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
    char code[8];
    std::snprintf(code, sizeof code, "0x%02x", static_cast<unsigned char>(c));
    message = std::string("unexpected control character ") + code;
  } else {
    message = std::string("unexpected character '") + c + "'";
  }
  return Error(DiagnosticKind::InvalidCharacter, begin, std::move(message));
}

// number -> digits [ "." digits ] [ ("e" | "E") [ "+" | "-" ] digits ]  |  "." digits ...
// One pass over the digits gathers the value as it finds the token's end; only numbers with
// an exponent, more than 15 digits or a malformed tail take the slow path.
Token Lexer::LexNumber(std::uint32_t begin) {
  const char* const data = text_.data();
  const scan::Digits digits = scan::ScanDigits(data + pos_);
  pos_ = static_cast<std::uint32_t>(digits.end - data);
  const char after = *digits.end;
  if (after != 'e' && after != 'E' && !IsIdentifierPart(after) && after != '.') {
    Token token = Make(digits.is_float ? TokenKind::kFloat : TokenKind::kInteger, begin);
    if (scan::FitsInteger(digits)) {
      token.integer = static_cast<std::int64_t>(digits.mantissa);
      return token;
    }
    if (scan::FitsDecimal(digits)) {
      token.number = scan::DecimalValue(digits);
      return token;
    }
  }
  return LexNumberSlowly(begin, digits.is_float);
}

// The rest of a number LexNumber could not finish: its exponent, its malformed tail, and the
// values that need std::from_chars. pos_ is past the digits read so far.
Token Lexer::LexNumberSlowly(std::uint32_t begin, bool is_float) {
  bool malformed = false;
  if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
    is_float = true;
    ++pos_;
    if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
    if (pos_ >= text_.size() || !IsDigit(text_[pos_])) malformed = true;
    while (pos_ < text_.size() && IsDigit(text_[pos_])) ++pos_;
  }
  // A number glued to letters or a second '.' ("12abc", "1.2.3") is one bad token.
  const char* data = text_.data();
  while (IsIdentifierPart(data[pos_]) || data[pos_] == '.') {
    malformed = true;
    ++pos_;
  }
  const std::string_view spelled = text_.substr(begin, pos_ - begin);
  const auto shown = [&] { return std::string(spelled.substr(0, 40)); };
  if (malformed) {
    return Error(DiagnosticKind::InvalidNumber, begin, "invalid number '" + shown() + "'");
  }
  Token token = Make(is_float ? TokenKind::kFloat : TokenKind::kInteger, begin);
  const char* first = spelled.data();
  const char* last = first + spelled.size();
  if (is_float) {
    const auto [end, error] = std::from_chars(first, last, token.number);
    if (error == std::errc::result_out_of_range &&
        std::isfinite(std::strtod(std::string(spelled).c_str(), nullptr))) {
      token.number = 0;  // an underflow: the value is as close to zero as a double gets
    } else if (error != std::errc() || end != last || !std::isfinite(token.number)) {
      return Error(DiagnosticKind::NumberOutOfRange, begin,
                   "number '" + shown() + "' is too large to be represented");
    }
  } else {
    const auto [end, error] = std::from_chars(first, last, token.integer);
    if (error != std::errc() || end != last) {
      return Error(DiagnosticKind::NumberOutOfRange, begin,
                   "integer '" + shown() + "' is outside the range of 'entier' (64 bits); write '" +
                       shown().substr(0, 20) + ".0' for a 'flottant'");
    }
  }
  return token;
}

Token Lexer::LexIdentifier(std::uint32_t begin) {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (IsIdentifierPart(c)) {
      const char* p = text_.data() + pos_ + 1;  // a local cursor, as in Next
      while (IsIdentifierPart(*p)) ++p;
      pos_ = static_cast<std::uint32_t>(p - text_.data());
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      std::uint32_t code = 0;
      const std::size_t length = Utf8Length(&code);
      if (length != 0 && !IsLetterCodePoint(code)) {
        if (pos_ > begin) break;  // the name ends here; the character is lexed on its own
        pos_ += static_cast<std::uint32_t>(length);
        return Error(DiagnosticKind::InvalidCharacter, begin,
                     UnexpectedCodePoint(text_.substr(begin, length), code));
      }
      if (length == 0) {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02x", static_cast<unsigned char>(c));
        const std::uint32_t bad = pos_++;
        // Swallow the rest of the would-be identifier so one bad byte gives one message.
        while (pos_ < text_.size() &&
               (IsIdentifierPart(text_[pos_]) || static_cast<unsigned char>(text_[pos_]) >= 0x80)) {
          ++pos_;
        }
        sink_.Error(DiagnosticKind::InvalidUtf8, At(bad, bad + 1),
                    std::string("invalid UTF-8 byte ") + code + " (scene files are UTF-8 text)");
        return Make(TokenKind::kError, begin);
      }
      pos_ += static_cast<std::uint32_t>(length);
    } else {
      break;
    }
  }
  const std::string_view text = text_.substr(begin, pos_ - begin);
  if (text.size() > max_identifier_length_) {
    return Error(DiagnosticKind::IdentifierTooLong, begin,
                 "identifier of " + std::to_string(text.size()) +
                     " bytes is longer than the limit of " +
                     std::to_string(max_identifier_length_));
  }
  Token token = Make(KeywordKind(text), begin);
  if (token.kind == TokenKind::kIdentifier) token.symbol = interner_.Intern(text);
  return token;
}

}  // namespace lancer::lang
