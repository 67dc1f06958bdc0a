#include "lang/flat_put.h"

#include <algorithm>
#include <array>
#include <cstring>

#include "lang/parser.h"
#include "lang/properties.h"
#include "lang/scan.h"
#include "lang/scan_ahead.h"

namespace lancer::lang {
namespace {

using scan::ClassOf;
using scan::IsDigit;
using scan::kDigit;
using scan::kLetter;
using scan::kSpace;

inline const char* SkipBlanks(const char* p) {
  while (ClassOf(*p) & kSpace) ++p;
  return p;
}

// A number literal at `cursor`, negated after a '-' glued to it, read as Lexer::LexNumber's
// fast path reads it (digits [ "." digits ], at most 18 digits for an 'entier', 15 for a
// 'flottant': Clinger's exact quotient) and negated as the checker folds '-'. Moves `cursor`
// past it; false for any other spelling.
inline bool ReadNumber(const char*& cursor, double& value) {
  const char* p = cursor;
  const bool negative = *p == '-';
  p += negative;
  if (!IsDigit(*p) && !(*p == '.' && IsDigit(p[1]))) return false;
  const scan::Digits digits = scan::ScanDigits(p);
  p = digits.end;
  // An exponent, a letter glued on or a second '.': the lexer's slow path (or its error).
  if (*p == '.' || (ClassOf(*p) & (kLetter | kDigit))) return false;
  if (digits.is_float) {
    if (!scan::FitsDecimal(digits)) return false;
    value = scan::DecimalValue(digits);
    if (negative) value = -value;
  } else {
    if (!scan::FitsInteger(digits)) return false;
    const auto integer = static_cast<std::int64_t>(digits.mantissa);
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

constexpr Symbol kNoProperty = kWellKnownCount;

// The symbol of the names an exported scene is made of (the seed's shapes, textures and
// lights), from their letters; kNoProperty for others, which FindByName looks up.
inline Symbol CommonProperty(std::string_view w) {
  const auto is = [&](const char* name, Symbol symbol) {
    return SameWord(w, name) ? symbol : kNoProperty;
  };
  switch (w.size()) {
    case 2:
      return w[0] != 'k' ? kNoProperty : w[1] == 'd' ? kSymKd : w[1] == 's' ? kSymKs : kNoProperty;
    case 5:
      return w[0] == 'c'   ? is("color", kSymColor)
             : w[0] == 'p' ? is("phong", kSymPhong)
                           : is("shift", kSymShift);
    case 6:
      return w[0] == 'r'   ? is("radius", kSymRadius)
             : w[0] == 'l' ? is("length", kSymLength)
             : w[1] == 'e' ? is("center", kSymCenter)
                           : is("colour", kSymColour);
    case 7:
      return is("reflect", kSymReflect);
    case 8:
      return is("rotation", kSymRotation);
    case 9:
      return is("intensity", kSymIntensity);
    default:
      return kNoProperty;
  }
}

// The required properties of each kind of block, as bits by their place in PropertiesOf.
std::uint32_t RequiredOf(ObjectKind kind) {
  static const auto kRequired = [] {
    std::array<std::uint32_t, static_cast<std::size_t>(ObjectKind::kMesh) + 1> required{};
    for (std::size_t k = 0; k < required.size(); ++k) {
      const std::span<const PropertySpec> specs = PropertiesOf(static_cast<ObjectKind>(k));
      for (std::size_t i = 0; i < specs.size() && i < 31; ++i) {
        if (specs[i].required) required[k] |= 1u << i;
      }
    }
    return required;
  }();
  return kRequired[static_cast<std::size_t>(kind)];
}

// The place in PropertiesOf(kind) of each well-known property (the first, as a search from
// the front finds it), or kNoPlace: one load where a search would loop over the specs.
constexpr std::uint8_t kNoPlace = 0xFF;
std::uint8_t PlaceOf(ObjectKind kind, Symbol symbol) {
  using Places = std::array<std::uint8_t, kWellKnownCount>;
  static const auto kPlaces = [] {
    std::array<Places, static_cast<std::size_t>(ObjectKind::kMesh) + 1> places;
    for (std::size_t k = 0; k < places.size(); ++k) {
      places[k].fill(kNoPlace);
      const std::span<const PropertySpec> specs = PropertiesOf(static_cast<ObjectKind>(k));
      for (std::size_t i = std::min<std::size_t>(specs.size(), kNoPlace); i-- > 0;) {
        if (specs[i].name < kWellKnownCount)
          places[k][specs[i].name] = static_cast<std::uint8_t>(i);
      }
    }
    return places;
  }();
  return kPlaces[static_cast<std::size_t>(kind)][symbol];
}

// Whether CheckObject takes `count` values of `spec` without a word.
bool AcceptValues(ObjectKind kind, const PropertySpec& spec, const Interner& interner,
                  const double (&values)[3], std::uint32_t count,
                  std::uint64_t (&accepted)[kFirstType][3]) {
  if (count != spec.min_values && count != spec.max_values) return false;
  if (spec.name >= kFirstType) return false;
  for (std::uint32_t k = 0; k < count; ++k) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[k], sizeof bits);
    if (bits == accepted[spec.name][k]) continue;
    if (CheckPropertyValue(kind, spec.name, interner, values[k])) return false;
    accepted[spec.name][k] = bits;
  }
  // The warning about a colour on POV-Ray's 0..1 scale.
  return !(Normalised(spec.name) == kSymColor && count == 3 &&
           !(values[0] > 1 || values[1] > 1 || values[2] > 1) && LooksLikeUnitColour(values));
}

// The values of one numeric property at `p`, checked as CheckObject checks them; false where
// it would report something. Locals, not `property`: a store through its byte-sized count
// could alias anything, and the compiler would reload everything after it. Where each number
// begins and ends goes to `out` (FlatPut::number_begin), for the pattern.
bool ReadValues(const char*& cursor, const char* data, ObjectKind kind, const PropertySpec& spec,
                const Interner& interner, PropertyValues& property, FlatPut& out) {
  const char* p = cursor;
  double values[3] = {0, 0, 0};
  std::uint32_t count = 0;
  for (;;) {
    p = SkipBlanks(p);
    const char* const begin = p;
    if (count == 3 || !ReadNumber(p, values[count])) return false;
    if (out.number_count < kMaxPatternNumbers) {
      out.number_begin[out.number_count] = static_cast<std::uint32_t>(begin - data);
      out.number_end[out.number_count] = static_cast<std::uint32_t>(p - data);
    }
    ++out.number_count;
    ++count;
    p = SkipBlanks(p);
    if (*p != ',') break;
    ++p;
  }
  cursor = p;
  if (!AcceptValues(kind, spec, interner, values, count, out.accepted[static_cast<int>(kind)]))
    return false;
  property = {spec.name, static_cast<std::uint8_t>(count), {values[0], values[1], values[2]}};
  return true;
}

// What follows a block at `p` must not go on with it as an expression ('end + 1', 'end.x',
// 'end or').
bool EndsTheStatement(std::string_view text, const char* p) {
  p = SkipBlanks(p);
  if (p == text.data() + text.size()) return true;
  const std::string_view next = ReadWord(p);
  return !next.empty() && !SameWord(next, "and") && !SameWord(next, "or");
}

// The end of a block read either way, its `count` properties in out.properties and its 'end'
// just before `p`: its kind, count and end in `out`, and whether nothing would be reported
// (the combination of its properties, what follows it).
bool FinishBlock(std::string_view text, const char* p, ObjectKind kind, std::uint32_t count,
                 FlatPut& out) {
  out.kind = kind;
  out.count = count;
  if (CheckCombination(kind, {out.properties, count})) return false;
  out.end = static_cast<std::uint32_t>(p - text.data());
  return EndsTheStatement(text, p);
}

// Whether the `length` bytes at `p` (before `end`) are `piece`'s, which has 8 bytes to spare.
inline bool SamePiece(const char* p, const char* end, const char* piece, std::uint32_t length) {
  if (length <= 8 && end - p >= 8) {
    std::uint64_t a, b;
    std::memcpy(&a, p, 8);
    std::memcpy(&b, piece, 8);
    const std::uint64_t mask =
        length == 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (8 * length)) - 1;
    return ((a ^ b) & mask) == 0;
  }
  return end - p >= static_cast<std::ptrdiff_t>(length) && std::memcmp(p, piece, length) == 0;
}

// The block at `from` read by the pattern of the last one (FlatPut::pattern): false when its
// bytes around the numbers differ, or when anything would be reported (the word-by-word
// reading then decides, and reports the same).
bool ReadByPattern(std::string_view text, std::uint32_t from, ObjectKind kind,
                   const Interner& interner, FlatPut& out) {
  const FlatPut::Pattern& pattern = out.pattern;
  const char* const data = text.data();
  const char* const text_end = data + text.size();
  const char* p = data + from;
  double numbers[kMaxPatternNumbers + 2];
  for (std::uint32_t i = 0;; ++i) {
    const std::uint32_t length = pattern.piece_length[i];
    if (!SamePiece(p, text_end, pattern.bytes + pattern.piece_begin[i], length)) return false;
    p += length;
    if (i == pattern.numbers) break;
    if (!ReadNumber(p, numbers[i])) return false;
  }
  // The last piece ends with 'end', which must be a word of its own (as ReadWord reads it).
  if ((ClassOf(*p) & (kLetter | kDigit)) || static_cast<unsigned char>(*p) >= 0x80) return false;
  std::uint32_t next = 0;
  for (std::uint32_t i = 0; i < pattern.properties; ++i) {
    const PropertySpec& spec = *pattern.specs[i];
    const std::uint32_t count = pattern.counts[i];
    double values[3] = {0, 0, 0};
    for (std::uint32_t k = 0; k < count; ++k) values[k] = numbers[next + k];
    next += count;
    if (count > 0 &&
        !AcceptValues(kind, spec, interner, values, count, out.accepted[static_cast<int>(kind)]))
      return false;
    out.properties[i] = {
        spec.name, static_cast<std::uint8_t>(count), {values[0], values[1], values[2]}};
  }
  if (!FinishBlock(text, p, kind, pattern.properties, out)) return false;
  ++out.by_pattern;
  return true;
}

// The pattern of the block just read word by word from `from` (FlatPut::pattern), when its
// numbers and the bytes around them fit.
void MakePattern(std::string_view text, std::uint32_t from, std::size_t max_length, FlatPut& out) {
  FlatPut::Pattern& pattern = out.pattern;
  if (out.number_count > kMaxPatternNumbers) return;
  std::uint32_t used = 0, previous = from;
  for (std::uint32_t i = 0; i <= out.number_count; ++i) {
    const std::uint32_t begin = i < out.number_count ? out.number_begin[i] : out.end;
    const std::uint32_t length = begin - previous;
    if (length > 0xFF || used + length > kMaxPatternBytes) return;
    // A number glued to the name before it ('radius-1'): a digit there would go on with the
    // name ('radius2'), which the pattern would not see.
    if (i < out.number_count && (ClassOf(text[begin - 1]) & (kLetter | kDigit))) return;
    std::memcpy(pattern.bytes + used, text.data() + previous, length);
    pattern.piece_begin[i] = static_cast<std::uint16_t>(used);
    pattern.piece_length[i] = static_cast<std::uint8_t>(length);
    used += length;
    if (i < out.number_count) previous = out.number_end[i];
  }
  pattern.kind = out.kind;
  pattern.max_length = static_cast<std::uint32_t>(max_length);
  pattern.numbers = out.number_count;
  pattern.properties = out.count;
  pattern.valid = true;
}

}  // namespace

FlatPut::FlatPut() {
  // ~0 is a NaN, which no literal reads as.
  std::memset(accepted, 0xFF, sizeof accepted);
}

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
  kind = SameWord(block, "sphere") ? TokenKind::kSphere : KeywordKind(block);
  if (block.size() > max_length || !FlatPutKind(kind, object)) return false;
  const auto at = [&](const char* q) { return static_cast<std::uint32_t>(q - data); };
  put = {at(put_begin), at(put_begin) + 3};
  keyword = {at(keyword_begin), at(p)};
  return true;
}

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

namespace {

// ScanFlatPut word by word.
bool ReadByWords(std::string_view text, std::uint32_t from, ObjectKind kind,
                 const Interner& interner, const Limits& limits, FlatPut& out) {
  const char* const data = text.data();  // followed by a NUL, as the lexer's text
  const char* p = data + from;
  const std::span<const PropertySpec> specs = PropertiesOf(kind);
  const std::size_t max_length = limits.max_identifier_length;
  std::uint32_t count = 0;
  std::uint32_t given = 0;  // bits by place in `specs`; the top one for 'color' or 'colour'
  out.pattern.valid = false;
  out.number_count = 0;
  for (;;) {
    p = SkipBlanks(p);
    const std::string_view word = ReadWord(p);
    if (word.empty() || word.size() > max_length) return false;
    if (SameWord(word, "end")) break;
    const Symbol symbol = CommonProperty(word);
    const PropertySpec* spec = nullptr;
    if (symbol == kNoProperty) {
      spec = FindByName(specs, word, interner);
    } else if (const std::uint8_t at = PlaceOf(kind, symbol); at != kNoPlace) {
      spec = &specs[at];
    }
    if (!spec || count == kMaxFlatProperties) return false;
    const auto place = static_cast<std::uint32_t>(spec - specs.data());
    if (place >= 31) return false;
    const std::uint32_t bit =
        Normalised(spec->name) == kSymColor ? (1u << 31) | (1u << place) : 1u << place;
    if (given & bit) return false;  // given twice
    given |= bit;
    out.pattern.specs[count] = spec;
    PropertyValues& property = out.properties[count++];
    if (spec->max_values == 0) {  // a flag
      property = {spec->name, 0, {0, 0, 0}};
      out.pattern.counts[count - 1] = 0;
      continue;
    }
    if (spec->kind != ValueKind::kNumber ||
        !ReadValues(p, data, kind, *spec, interner, property, out))
      return false;
    out.pattern.counts[count - 1] = property.count;
  }
  const std::uint32_t required = RequiredOf(kind);
  if ((given & required) != required) return false;
  if (!FinishBlock(text, p, kind, count, out)) return false;
  MakePattern(text, from, max_length, out);
  return true;
}

}  // namespace

bool ScanFlatPut(std::string_view text, std::uint32_t from, ObjectKind kind,
                 const Interner& interner, const Limits& limits, FlatPut& out) {
  const FlatPut::Pattern& pattern = out.pattern;
  if (pattern.valid && pattern.kind == kind && pattern.max_length == limits.max_identifier_length &&
      ReadByPattern(text, from, kind, interner, out))
    return true;
  return ReadByWords(text, from, kind, interner, limits, out);
}

bool ScanFlatPutByWords(std::string_view text, std::uint32_t from, ObjectKind kind,
                        const Interner& interner, const Limits& limits, FlatPut& out) {
  return ReadByWords(text, from, kind, interner, limits, out);
}

bool Parser::NextFlatPut(FlatPut& put) {
  // The general path nests at most 4 deep here (the put's expression, the block, a negated
  // value's expression and its '-').
  ObjectKind kind;
  if (panic_ || abandoned_ || !Check(TokenKind::kPut) || !open_blocks_.empty() ||
      closing_for_ != kNoBlock || limits_.max_nesting < 4 || !FlatPutKind(next_.kind, kind)) {
    return false;
  }
  const std::uint32_t from = next_.span.end - base_;
  put.built = nullptr;
  if (ahead_ != nullptr ? !ahead_->Take(from, kind, put)
                        : !ScanFlatPut(text_, from, kind, interner_, limits_, put)) {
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
  // The lexer reads names into the interner: the thread reading ahead must have stopped.
  if (ahead_ != nullptr) ahead_->Park();
  lexer_.Seek(put.end);
  current_ = lexer_.Next();
  next_ = lexer_.Next();
  // As Advance past the block's 'end' would.
  if (current_.kind == TokenKind::kError) panic_ = true;
  return true;
}

}  // namespace lancer::lang
