#pragma once

#include <cstdint>
#include <string_view>

#include "lang/ast.h"
#include "lang/interner.h"
#include "lang/limits.h"
#include "lang/operations.h"
#include "lang/properties.h"

// The loader's fast path for the lines of an exported scene: a top-level
// `put sphere center 1, -2, 3 radius 0.5 … end` whose values are all number literals is read
// from its bytes straight into property values, without tokens, syntax tree, constants or
// `Value`s. It is taken only where the general path (parse, check, run) would accept the block
// without a word: anything else is left to that path, which then reports what it reports.
namespace lancer::lang {

// More properties than any block has (a block with more repeats one: an error).
inline constexpr std::uint32_t kMaxFlatProperties = 24;

// More numbers than a pattern (FlatPut::pattern) holds, and the bytes of its text around them.
inline constexpr std::uint32_t kMaxPatternNumbers = 32;
inline constexpr std::uint32_t kMaxPatternBytes = 240;

// A block read by ScanFlatPut: its kind, its properties' values in the order given (a flag
// with no value), and where it ends.
struct FlatPut {
  FlatPut();
  ObjectKind kind = ObjectKind::kSphere;
  PropertyValues properties[kMaxFlatProperties];
  std::uint32_t count = 0;
  std::uint32_t end = 0;  // offset in the text just past the block's 'end'
  // The block's object as the reading thread built it (ScanAhead::Take; until the next Take),
  // or null: BuildObject(kind, properties) is to be called.
  const Object* built = nullptr;
  Span statement;  // the 'put' statement (set by the parser, with the file's base)
  Span value;      // the block, from its keyword
  // The bits of the last value CheckPropertyValue accepted, per kind of block, property and
  // place (a NaN's at first): it is a function of these alone, and an exported scene repeats
  // most of its values from line to line. Kept from one ScanFlatPut to the next.
  std::uint64_t accepted[static_cast<int>(ObjectKind::kMesh) + 1][kFirstType][3];

  // The last block read word by word, as a pattern for the next: an exported scene's lines
  // differ in their numbers only. Its text around the numbers in pieces (piece i before number
  // i, the last one up to and with 'end'), and its properties' names, specs and number of
  // values. A block whose pieces are these bytes and whose numbers read as numbers is read
  // with the same words, blanks and separators, so the word-by-word reading would take the
  // same steps: only the numbers are read and checked again.
  struct Pattern {
    bool valid = false;
    ObjectKind kind = ObjectKind::kSphere;
    std::uint32_t max_length = 0;  // Limits::max_identifier_length it was read with
    std::uint32_t numbers = 0, properties = 0;
    const PropertySpec* specs[kMaxFlatProperties];
    std::uint8_t counts[kMaxFlatProperties];
    std::uint16_t piece_begin[kMaxPatternNumbers + 1];
    std::uint8_t piece_length[kMaxPatternNumbers + 1];
    char bytes[kMaxPatternBytes + 8];  // 8 to spare: pieces are compared 8 bytes at a time
  } pattern;
  std::uint64_t by_pattern = 0;  // blocks read by the pattern
  // Where each number of the block being read word by word began and ended (offsets).
  std::uint32_t number_begin[kMaxPatternNumbers], number_end[kMaxPatternNumbers];
  std::uint32_t number_count = 0;
};

// The object kind a 'put' of this keyword puts, when the fast path takes it (not a mesh,
// whose file is read by the interpreter).
bool FlatPutKind(TokenKind keyword, ObjectKind& kind);

// Reads the properties of a `kind` block from `from` (just past its keyword) to its 'end'
// when the general path would accept it without any diagnostic: every property known to the
// block, given once, with the number of values it takes, each a number literal (optionally
// negated) in its range; the required properties given; the rules between properties kept;
// no colour on the 0..1 scale; and the block not followed by an operator or a '.' that would
// make it part of an expression. Blanks are any of the lexer's; a comment, a name, an
// expression, a string, a number with an exponent or more than 15 digits, a non-ASCII byte or
// anything else returns false, and `out` is then meaningless. The numbers read as the lexer
// reads them (the same correctly rounded fast path, so the same bits).
bool ScanFlatPut(std::string_view text, std::uint32_t from, ObjectKind kind,
                 const Interner& interner, const Limits& limits, FlatPut& out);
// The same answer, read word by word without the last block's pattern (FlatPut::pattern),
// as ScanFlatPut reads a block that does not follow it: the benchmarks' baseline.
bool ScanFlatPutByWords(std::string_view text, std::uint32_t from, ObjectKind kind,
                        const Interner& interner, const Limits& limits, FlatPut& out);

// The 'put' and the block keyword of the statement after `from` (after blanks), as the lexer
// would read them: false when anything else comes.
bool ReadPutKeyword(std::string_view text, std::uint32_t from, std::size_t max_length, Span& put,
                    Span& keyword, TokenKind& kind);

}  // namespace lancer::lang
