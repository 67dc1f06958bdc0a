#include "lang/flat_put.h"

#include <array>

#include "lang/parser.h"
#include "lang/properties.h"

namespace lancer::lang {
namespace {

// The lexer's character classes (lexer.cpp): its blanks, digits and ASCII name characters.
enum : std::uint8_t { kSpace = 1, kDigit = 2, kLetter = 4 };
constexpr auto kClasses = [] {
  std::array<std::uint8_t, 256> classes{};
  for (char c : {' ', '\n', '\t', '\r', '\f', '\v'})
    classes[static_cast<unsigned char>(c)] = kSpace;
  for (int c = '0'; c <= '9'; ++c) classes[c] = kDigit;
  for (int c = 'a'; c <= 'z'; ++c) classes[c] = kLetter;
  for (int c = 'A'; c <= 'Z'; ++c) classes[c] = kLetter;
  classes['_'] = kLetter;
  return classes;
}();
inline std::uint8_t ClassOf(char c) { return kClasses[static_cast<unsigned char>(c)]; }
inline bool IsDigit(char c) { return ClassOf(c) & kDigit; }
inline const char* SkipBlanks(const char* p) {
  while (ClassOf(*p) & kSpace) ++p;
  return p;
}

constexpr double kPowersOfTen[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

// A number literal at `cursor`, negated after a '-' glued to it, read as Lexer::LexNumber's
// fast path reads it (digits [ "." digits ], at most 18 digits for an 'entier', 15 for a
// 'flottant': Clinger's exact quotient) and negated as the checker folds '-'. Moves `cursor`
// past it; false for any other spelling.
inline bool ReadNumber(const char*& cursor, double& value) {
  const char* p = cursor;
  const bool negative = *p == '-';
  p += negative;
  if (!IsDigit(*p) && !(*p == '.' && IsDigit(p[1]))) return false;
  std::uint64_t mantissa = 0;
  const char* const first = p;
  for (; IsDigit(*p); ++p) mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
  const bool is_float = *p == '.';
  const char* fraction = p;
  if (is_float) {
    for (fraction = ++p; IsDigit(*p); ++p)
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
  }
  const auto digits = (p - first) - (is_float ? 1 : 0);
  // An exponent, a letter glued on or a second '.': the lexer's slow path (or its error).
  if (*p == '.' || (ClassOf(*p) & (kLetter | kDigit))) return false;
  if (is_float) {
    if (digits > 15) return false;
    value = static_cast<double>(mantissa) / kPowersOfTen[p - fraction];
    if (negative) value = -value;
  } else {
    if (digits > 18) return false;
    const auto integer = static_cast<std::int64_t>(mantissa);
    value = static_cast<double>(negative ? -integer : integer);
  }
  cursor = p;
  return true;
}

// An ASCII name at `cursor` (empty when none starts there, or when a non-ASCII byte goes on
// with it: the lexer reads such a name, or reports it). Moves `cursor` past it.
inline std::string_view ReadWord(const char*& cursor) {
  const char* p = cursor;
  if (!(ClassOf(*p) & kLetter)) return {};
  while (ClassOf(*p) & (kLetter | kDigit)) ++p;
  if (static_cast<unsigned char>(*p) >= 0x80) return {};
  const std::string_view word(cursor, static_cast<std::size_t>(p - cursor));
  cursor = p;
  return word;
}

// Byte by byte: names are short, and a call to memcmp costs more than the comparison.
inline bool SameWord(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) return false;
  }
  return true;
}

const PropertySpec* FindByName(std::span<const PropertySpec> specs, std::string_view word,
                               const Interner& interner) {
  for (const PropertySpec& spec : specs) {
    if (SameWord(interner.Name(spec.name), word)) return &spec;
  }
  return nullptr;
}

// 'color' and 'colour' are one property (Checker::CheckObject).
inline Symbol Normalised(Symbol name) { return name == kSymColour ? Symbol{kSymColor} : name; }

// The values of one numeric property at `p`, checked as CheckObject checks them; false where
// it would report something.
bool ReadValues(const char*& p, ObjectKind kind, const PropertySpec& spec, const Interner& interner,
                PropertyValues& property) {
  for (;;) {
    p = SkipBlanks(p);
    if (property.count == 3 || !ReadNumber(p, property.values[property.count])) return false;
    ++property.count;
    p = SkipBlanks(p);
    if (*p != ',') break;
    ++p;
  }
  if (property.count != spec.min_values && property.count != spec.max_values) return false;
  for (std::uint32_t k = 0; k < property.count; ++k) {
    if (CheckPropertyValue(kind, spec.name, interner, property.values[k])) return false;
  }
  // The warning about a colour on POV-Ray's 0..1 scale.
  return !(Normalised(spec.name) == kSymColor && property.count == 3 &&
           LooksLikeUnitColour(property.values));
}

// The 'put' and the block keyword of the statement after `from` (after blanks), as the lexer
// would read them: false when anything else comes.
bool ReadPutKeyword(std::string_view text, std::uint32_t from, std::size_t max_length, Span& put,
                    Span& keyword, TokenKind& kind) {
  const char* const data = text.data();
  const char* p = SkipBlanks(data + from);
  const char* const put_begin = p;
  const std::string_view word = ReadWord(p);
  if (!SameWord(word, "put") || word.size() > max_length) return false;
  p = SkipBlanks(p);
  const char* const keyword_begin = p;
  const std::string_view block = ReadWord(p);
  ObjectKind object;
  kind = KeywordKind(block);
  if (block.size() > max_length || !FlatPutKind(kind, object)) return false;
  const auto at = [&](const char* q) { return static_cast<std::uint32_t>(q - data); };
  put = {at(put_begin), at(put_begin) + 3};
  keyword = {at(keyword_begin), at(p)};
  return true;
}

}  // namespace

bool FlatPutKind(TokenKind keyword, ObjectKind& kind) {
  switch (keyword) {
    case TokenKind::kSphere:
      kind = ObjectKind::kSphere;
      return true;
    case TokenKind::kPlane:
      kind = ObjectKind::kPlane;
      return true;
    case TokenKind::kBox:
      kind = ObjectKind::kBox;
      return true;
    case TokenKind::kLight:
      kind = ObjectKind::kLight;
      return true;
    case TokenKind::kCylinder:
      kind = ObjectKind::kCylinder;
      return true;
    case TokenKind::kCone:
      kind = ObjectKind::kCone;
      return true;
    case TokenKind::kDisc:
      kind = ObjectKind::kDisc;
      return true;
    case TokenKind::kTorus:
      kind = ObjectKind::kTorus;
      return true;
    case TokenKind::kTriangle:
      kind = ObjectKind::kTriangle;
      return true;
    default:
      return false;
  }
}

bool ScanFlatPut(std::string_view text, std::uint32_t from, ObjectKind kind,
                 const Interner& interner, const Limits& limits, FlatPut& out) {
  const char* const data = text.data();  // followed by a NUL, as the lexer's text
  const char* p = data + from;
  const std::span<const PropertySpec> specs = PropertiesOf(kind);
  out.kind = kind;
  out.count = 0;
  for (;;) {
    p = SkipBlanks(p);
    const std::string_view word = ReadWord(p);
    if (word.empty() || word.size() > limits.max_identifier_length) return false;
    if (SameWord(word, "end")) break;
    const PropertySpec* spec = FindByName(specs, word, interner);
    if (!spec || out.count == kMaxFlatProperties) return false;
    for (std::uint32_t i = 0; i < out.count; ++i) {
      if (Normalised(out.properties[i].name) == Normalised(spec->name)) return false;
    }
    PropertyValues& property = out.properties[out.count++];
    property = {spec->name, 0, {0, 0, 0}};
    if (spec->max_values == 0) continue;  // a flag
    if (spec->kind != ValueKind::kNumber || !ReadValues(p, kind, *spec, interner, property))
      return false;
  }
  for (const PropertySpec& spec : specs) {
    if (!spec.required) continue;
    bool given = false;
    for (std::uint32_t i = 0; i < out.count; ++i)
      given = given || out.properties[i].name == spec.name;
    if (!given) return false;
  }
  if (CheckCombination(kind, {out.properties, out.count})) return false;
  out.end = static_cast<std::uint32_t>(p - data);
  // What follows must not go on with the block as an expression ('end + 1', 'end.x', 'end or').
  p = SkipBlanks(p);
  if (p == data + text.size()) return true;
  const std::string_view next = ReadWord(p);
  return !next.empty() && next != "and" && next != "or";
}

bool Parser::NextFlatPut(FlatPut& put) {
  // The general path nests at most 4 deep here (the put's expression, the block, a negated
  // value's expression and its '-').
  ObjectKind kind;
  if (panic_ || abandoned_ || !Check(TokenKind::kPut) || !open_blocks_.empty() ||
      closing_for_ != kNoBlock || limits_.max_nesting < 4 || !FlatPutKind(next_.kind, kind) ||
      !ScanFlatPut(text_, next_.span.end - base_, kind, interner_, limits_, put)) {
    return false;
  }
  put.statement = {current_.span.begin, base_ + put.end};
  put.value = {next_.span.begin, base_ + put.end};
  previous_end_ = base_ + put.end;
  // The next statement is most often another such 'put': its tokens read without the lexer.
  Span put_word, keyword;
  TokenKind keyword_kind;
  if (ReadPutKeyword(text_, put.end, limits_.max_identifier_length, put_word, keyword,
                     keyword_kind)) {
    current_ = Token();
    current_.kind = TokenKind::kPut;
    current_.span = {base_ + put_word.begin, base_ + put_word.end};
    next_ = Token();
    next_.kind = keyword_kind;
    next_.span = {base_ + keyword.begin, base_ + keyword.end};
    lexer_.Seek(keyword.end);
    return true;
  }
  lexer_.Seek(put.end);
  current_ = lexer_.Next();
  next_ = lexer_.Next();
  // As Advance past the block's 'end' would.
  if (current_.kind == TokenKind::kError) panic_ = true;
  return true;
}

}  // namespace lancer::lang
