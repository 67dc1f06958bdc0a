#include "lang/lexer.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

namespace lancer::lang {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsIdentifierStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool IsIdentifierPart(char c) { return IsIdentifierStart(c) || IsDigit(c); }

struct Spelling {
  TokenKind kind;
  std::string_view text;
};

constexpr Spelling kSpellings[] = {
    {TokenKind::kEof, "end of file"}, {TokenKind::kError, "invalid token"},
    {TokenKind::kIdentifier, "identifier"}, {TokenKind::kInteger, "integer"},
    {TokenKind::kFloat, "number"}, {TokenKind::kLeftParen, "'('"},
    {TokenKind::kRightParen, "')'"}, {TokenKind::kComma, "','"},
    {TokenKind::kAssign, "'='"}, {TokenKind::kEqual, "'=='"},
    {TokenKind::kNotEqual, "'!='"}, {TokenKind::kLess, "'<'"},
    {TokenKind::kLessEqual, "'<='"}, {TokenKind::kGreater, "'>'"},
    {TokenKind::kGreaterEqual, "'>='"}, {TokenKind::kPlus, "'+'"},
    {TokenKind::kMinus, "'-'"}, {TokenKind::kStar, "'*'"},
    {TokenKind::kSlash, "'/'"}, {TokenKind::kAmpAmp, "'&&'"},
    {TokenKind::kPipePipe, "'||'"}, {TokenKind::kBang, "'!'"},
    {TokenKind::kAmbient, "'ambient'"}, {TokenKind::kCamera, "'camera'"},
    {TokenKind::kProc, "'proc'"}, {TokenKind::kEnd, "'end'"},
    {TokenKind::kLet, "'let'"}, {TokenKind::kPut, "'put'"},
    {TokenKind::kIf, "'if'"}, {TokenKind::kThen, "'then'"},
    {TokenKind::kElse, "'else'"}, {TokenKind::kSphere, "'sphere'"},
    {TokenKind::kPlane, "'plane'"}, {TokenKind::kBox, "'box'"},
    {TokenKind::kLight, "'light'"}, {TokenKind::kTranslate, "'translate'"},
    {TokenKind::kRotate, "'rotate'"}, {TokenKind::kScale, "'scale'"},
    {TokenKind::kBy, "'by'"}, {TokenKind::kAnd, "'and'"},
    {TokenKind::kOr, "'or'"}, {TokenKind::kNot, "'not'"},
    {TokenKind::kTrue, "'true'"}, {TokenKind::kFalse, "'false'"},
    {TokenKind::kPi, "'pi'"},
};

}  // namespace

std::string_view TokenKindSpelling(TokenKind kind) {
  return kSpellings[static_cast<int>(kind)].text;
}

bool IsReservedWord(TokenKind kind) { return kind >= TokenKind::kAmbient; }

TokenKind KeywordKind(std::string_view text) {
  // Reserved words are 2 to 9 ASCII letters; a linear scan over this short table is cheap
  // next to the hashing that interning an identifier costs anyway.
  if (text.size() < 2 || text.size() > 9) return TokenKind::kIdentifier;
  for (int k = static_cast<int>(TokenKind::kAmbient); k <= static_cast<int>(TokenKind::kPi); ++k) {
    const std::string_view spelled = kSpellings[k].text;
    if (spelled.size() == text.size() + 2 && spelled.substr(1, text.size()) == text) {
      return static_cast<TokenKind>(k);
    }
  }
  return TokenKind::kIdentifier;
}

Lexer::Lexer(std::string_view text, Interner& interner, DiagnosticSink& sink,
             std::size_t max_identifier_length)
    : text_(text), interner_(interner), sink_(sink), max_identifier_length_(max_identifier_length) {}

Token Lexer::Make(TokenKind kind, std::uint32_t begin) {
  Token token;
  token.kind = kind;
  token.span = {begin, pos_};
  return token;
}

Token Lexer::Error(DiagnosticKind kind, std::uint32_t begin, std::string message) {
  sink_.Error(kind, {begin, pos_}, std::move(message));
  return Make(TokenKind::kError, begin);
}

std::size_t Lexer::Utf8Length() const {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text_[i]); };
  const unsigned char lead = byte(pos_);
  std::size_t length;
  std::uint32_t code;
  if (lead >= 0xC2 && lead <= 0xDF) { length = 2; code = lead & 0x1F; }
  else if (lead >= 0xE0 && lead <= 0xEF) { length = 3; code = lead & 0x0F; }
  else if (lead >= 0xF0 && lead <= 0xF4) { length = 4; code = lead & 0x07; }
  else return 0;
  if (pos_ + length > text_.size()) return 0;
  for (std::size_t i = 1; i < length; ++i) {
    if ((byte(pos_ + i) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(pos_ + i) & 0x3F);
  }
  // Reject overlong forms, surrogates and code points past U+10FFFF.
  if ((length == 3 && code < 0x800) || (length == 4 && (code < 0x10000 || code > 0x10FFFF)) ||
      (code >= 0xD800 && code <= 0xDFFF)) {
    return 0;
  }
  return length;
}

Token Lexer::Next() {
  // Skip white space and comments.
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++pos_;
    } else if (c == '#') {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      break;
    }
  }
  const std::uint32_t begin = pos_;
  if (pos_ >= text_.size()) return Make(TokenKind::kEof, begin);
  const char c = text_[pos_];
  if (IsDigit(c) || (c == '.' && pos_ + 1 < text_.size() && IsDigit(text_[pos_ + 1]))) {
    return LexNumber(begin);
  }
  if (IsIdentifierStart(c) || static_cast<unsigned char>(c) >= 0x80) return LexIdentifier(begin);
  ++pos_;
  const auto follows = [&](char next) {
    if (pos_ < text_.size() && text_[pos_] == next) {
      ++pos_;
      return true;
    }
    return false;
  };
  switch (c) {
    case '(': return Make(TokenKind::kLeftParen, begin);
    case ')': return Make(TokenKind::kRightParen, begin);
    case ',': return Make(TokenKind::kComma, begin);
    case '+': return Make(TokenKind::kPlus, begin);
    case '-': return Make(TokenKind::kMinus, begin);
    case '*': return Make(TokenKind::kStar, begin);
    case '/': return Make(TokenKind::kSlash, begin);
    case '=': return Make(follows('=') ? TokenKind::kEqual : TokenKind::kAssign, begin);
    case '!': return Make(follows('=') ? TokenKind::kNotEqual : TokenKind::kBang, begin);
    case '<': return Make(follows('=') ? TokenKind::kLessEqual : TokenKind::kLess, begin);
    case '>': return Make(follows('=') ? TokenKind::kGreaterEqual : TokenKind::kGreater, begin);
    case '&':
      if (follows('&')) return Make(TokenKind::kAmpAmp, begin);
      return Error(DiagnosticKind::InvalidCharacter, begin, "unexpected character '&'; did you mean '&&'?");
    case '|':
      if (follows('|')) return Make(TokenKind::kPipePipe, begin);
      return Error(DiagnosticKind::InvalidCharacter, begin, "unexpected character '|'; did you mean '||'?");
    case '\0':
      return Error(DiagnosticKind::InvalidCharacter, begin, "unexpected NUL byte");
    default: break;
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
Token Lexer::LexNumber(std::uint32_t begin) {
  bool is_float = false;
  while (pos_ < text_.size() && IsDigit(text_[pos_])) ++pos_;
  if (pos_ < text_.size() && text_[pos_] == '.') {
    is_float = true;
    ++pos_;
    while (pos_ < text_.size() && IsDigit(text_[pos_])) ++pos_;
  }
  bool malformed = false;
  if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
    is_float = true;
    ++pos_;
    if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
    if (pos_ >= text_.size() || !IsDigit(text_[pos_])) malformed = true;
    while (pos_ < text_.size() && IsDigit(text_[pos_])) ++pos_;
  }
  // A number glued to letters or a second '.' ("12abc", "1.2.3") is one bad token.
  while (pos_ < text_.size() && (IsIdentifierPart(text_[pos_]) || text_[pos_] == '.')) {
    malformed = true;
    ++pos_;
  }
  const std::string_view spelled = text_.substr(begin, pos_ - begin);
  const std::string shown(spelled.substr(0, 40));
  if (malformed) {
    return Error(DiagnosticKind::InvalidNumber, begin, "invalid number '" + shown + "'");
  }
  Token token = Make(is_float ? TokenKind::kFloat : TokenKind::kInteger, begin);
  const char* first = spelled.data();
  const char* last = first + spelled.size();
  if (is_float) {
    const auto [end, error] = std::from_chars(first, last, token.number);
    if (error == std::errc::result_out_of_range && std::isfinite(std::strtod(std::string(spelled).c_str(), nullptr))) {
      token.number = 0;  // an underflow: the value is as close to zero as a double gets
    } else if (error != std::errc() || end != last || !std::isfinite(token.number)) {
      return Error(DiagnosticKind::NumberOutOfRange, begin,
                   "number '" + shown + "' is too large to be represented");
    }
  } else {
    const auto [end, error] = std::from_chars(first, last, token.integer);
    if (error != std::errc() || end != last) {
      return Error(DiagnosticKind::NumberOutOfRange, begin,
                   "integer '" + shown + "' is outside the range of 'entier' (64 bits); write '" +
                       shown.substr(0, 20) + ".0' for a 'flottant'");
    }
  }
  return token;
}

Token Lexer::LexIdentifier(std::uint32_t begin) {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (IsIdentifierPart(c)) {
      ++pos_;
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      const std::size_t length = Utf8Length();
      if (length == 0) {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02x", static_cast<unsigned char>(c));
        const std::uint32_t bad = pos_++;
        // Swallow the rest of the would-be identifier so one bad byte gives one message.
        while (pos_ < text_.size() && (IsIdentifierPart(text_[pos_]) ||
                                       static_cast<unsigned char>(text_[pos_]) >= 0x80)) {
          ++pos_;
        }
        sink_.Error(DiagnosticKind::InvalidUtf8, {bad, bad + 1},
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
                 "identifier of " + std::to_string(text.size()) + " bytes is longer than the limit of " +
                     std::to_string(max_identifier_length_));
  }
  Token token = Make(KeywordKind(text), begin);
  if (token.kind == TokenKind::kIdentifier) token.symbol = interner_.Intern(text);
  return token;
}

}  // namespace lancer::lang
