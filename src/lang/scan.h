#pragma once

// What the lexer (lexer.cpp) and the literal-block fast path (flat_put.cpp) both scan with:
// the character classes of the language, and the digits of a number literal. One definition,
// so that the fast path reads a number exactly as the lexer does. Inline, for the scanners'
// inner loops.

#include <array>
#include <cstdint>

namespace lancer::lang::scan {

// Character classes, one table lookup per byte.
// kForeign: the first byte of another language's habit ('//', '/*', ';', '{').
enum : std::uint8_t { kSpace = 1, kDigit = 2, kLetter = 4, kForeign = 8 };
inline constexpr auto kClasses = [] {
  std::array<std::uint8_t, 256> classes{};
  for (char c : {' ', '\n', '\t', '\r', '\f', '\v'})
    classes[static_cast<unsigned char>(c)] = kSpace;
  for (int c = '0'; c <= '9'; ++c) classes[c] = kDigit;
  for (int c = 'a'; c <= 'z'; ++c) classes[c] = kLetter;
  for (int c = 'A'; c <= 'Z'; ++c) classes[c] = kLetter;
  classes['_'] = kLetter;
  for (char c : {'/', ';', '{'}) classes[static_cast<unsigned char>(c)] = kForeign;
  return classes;
}();
inline std::uint8_t ClassOf(char c) { return kClasses[static_cast<unsigned char>(c)]; }
inline bool IsDigit(char c) { return ClassOf(c) & kDigit; }
inline bool IsIdentifierStart(char c) { return ClassOf(c) & kLetter; }
inline bool IsIdentifierPart(char c) { return ClassOf(c) & (kLetter | kDigit); }

// The exact powers of ten a double holds.
inline constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                          1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                          1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// digits [ "." digits ] from `p`, gathered in one pass as the end is found.
struct Digits {
  const char* first;       // the first digit (or the '.')
  const char* fraction;    // past the '.' (is_float), else end
  const char* end;         // past the last digit (or the '.', with no digit after it)
  std::uint64_t mantissa;  // the digits as one integer, the '.' left out (exact to 19 digits)
  bool is_float;           // a '.' was read

  // How many digits, both sides of the '.'.
  std::int64_t count() const { return (end - first) - (is_float ? 1 : 0); }
};

[[gnu::always_inline]] inline Digits ScanDigits(const char* p) {
  std::uint64_t mantissa = 0;
  const char* const first = p;
  for (; IsDigit(*p); ++p) mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
  const bool is_float = *p == '.';
  const char* fraction = p;
  if (is_float) {
    for (fraction = ++p; IsDigit(*p); ++p)
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
  }
  return {first, fraction, p, mantissa, is_float};
}

// The fast paths' values: an integer of up to 18 digits cannot overflow 64 bits; a decimal
// of up to 15 digits (53 bits), scaled by at most 10^22, is the correctly rounded quotient of
// two exact doubles (Clinger's fast path).
inline bool FitsInteger(const Digits& d) { return !d.is_float && d.count() <= 18; }
inline bool FitsDecimal(const Digits& d) { return d.is_float && d.count() <= 15; }
inline double DecimalValue(const Digits& d) {
  return static_cast<double>(d.mantissa) / kPowersOfTen[d.end - d.fraction];
}

}  // namespace lancer::lang::scan
