// String literals: "…" with the escapes \" \\ \n \t and \u{X…}, UTF-8 text, on one line.
#include <cstdio>
#include <string>

#include "lang/lexer.h"
#include "lang/utf8.h"

namespace lancer::lang {
namespace {

void AppendUtf8(std::uint32_t code, std::string& out) {
  if (code < 0x80) {
    out += static_cast<char>(code);
  } else if (code < 0x800) {
    out += static_cast<char>(0xC0 | (code >> 6));
    out += static_cast<char>(0x80 | (code & 0x3F));
  } else if (code < 0x10000) {
    out += static_cast<char>(0xE0 | (code >> 12));
    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (code & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (code >> 18));
    out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (code & 0x3F));
  }
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

// escape -> "\" ( '"' | "\" | "n" | "t" | "u{" HEX{1..6} "}" )
bool Lexer::LexEscape(std::string& out) {
  const std::uint32_t begin = pos_ - 1;  // the backslash
  const char c = text_.data()[pos_];
  switch (c) {
    case '"':
    case '\\':
      out += c;
      ++pos_;
      return true;
    case 'n':
      out += '\n';
      ++pos_;
      return true;
    case 't':
      out += '\t';
      ++pos_;
      return true;
    case 'u':
      break;
    default: {
      // One bad escape: report the backslash and the character after it (if printable).
      if (static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7F) ++pos_;
      const std::string spelled(text_.substr(begin, pos_ - begin));
      sink_.Error(DiagnosticKind::InvalidEscape, At(begin, pos_),
                  "unknown escape '" + spelled +
                      "' in a string; the escapes are \\\", \\\\, \\n, \\t and \\u{…}");
      return false;
    }
  }
  ++pos_;  // the 'u'
  std::uint32_t code = 0;
  int digits = 0;
  bool braced = text_.data()[pos_] == '{';
  if (braced) {
    ++pos_;
    for (int digit; (digit = HexDigit(text_.data()[pos_])) >= 0 && digits < 7; ++pos_, ++digits)
      code = code * 16 + static_cast<std::uint32_t>(digit);
    braced = text_.data()[pos_] == '}';
    if (braced) ++pos_;
  }
  if (!braced || digits == 0 || digits > 6 || code > 0x10FFFF ||
      (code >= 0xD800 && code <= 0xDFFF)) {
    sink_.Error(DiagnosticKind::InvalidEscape, At(begin, pos_),
                "invalid escape '" + std::string(text_.substr(begin, pos_ - begin)) +
                    "'; write \\u{…} with 1 to 6 hexadecimal digits of a Unicode scalar value "
                    "(at most 10FFFF, not D800..DFFF)");
    return false;
  }
  AppendUtf8(code, out);
  return true;
}

// string -> '"' { character | escape } '"', on one line.
Token Lexer::LexString(std::uint32_t begin) {
  std::string value;
  bool valid = true;
  for (;;) {
    if (pos_ >= text_.size() || text_[pos_] == '\n' || text_[pos_] == '\r') {
      sink_.Error(DiagnosticKind::UnterminatedString, At(begin, pos_),
                  "this string has no closing '\"' before the end of the line");
      return Make(TokenKind::kError, begin);
    }
    const char c = text_[pos_];
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"') {
      ++pos_;
      break;
    }
    if (c == '\\') {
      ++pos_;
      valid = LexEscape(value) && valid;
    } else if (byte >= 0x80) {
      const std::size_t length = Utf8Length(nullptr);
      if (length == 0) {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02x", byte);
        sink_.Error(DiagnosticKind::InvalidUtf8, At(pos_, pos_ + 1),
                    std::string("invalid UTF-8 byte ") + code +
                        " in a string (scene files are UTF-8 text)");
        ++pos_;
        valid = false;
      } else {
        value.append(text_.substr(pos_, length));
        pos_ += static_cast<std::uint32_t>(length);
      }
    } else if ((byte < 0x20 && c != '\t') || byte == 0x7F) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02x", byte);
      sink_.Error(DiagnosticKind::InvalidCharacter, At(pos_, pos_ + 1),
                  std::string("control character ") + code +
                      " in a string; write it as an escape (\\n, \\t, \\u{…})");
      ++pos_;
      valid = false;
    } else {
      value += c;
      ++pos_;
    }
  }
  if (!valid) return Make(TokenKind::kError, begin);
  Token token = Make(TokenKind::kString, begin);
  token.symbol = interner_.Intern(value);
  return token;
}

}  // namespace lancer::lang
