#pragma once

#include <cstdint>
#include <span>

#include "lang/ast.h"
#include "lang/interner.h"

namespace lancer::lang {

// What a property's values are: numbers (expressions), one word from a fixed list
// (`pattern checker`), read as a name and never looked up as a variable, or a string.
enum class ValueKind : std::uint8_t { kNumber, kWord, kString };

// One property a block accepts: how many values it takes and whether it must be given. A
// property with max_values 0 is a flag (`fresnel`).
struct PropertySpec {
  Symbol name;
  std::uint8_t min_values;
  std::uint8_t max_values;
  bool required;
  ValueKind kind = ValueKind::kNumber;
};

// The properties of a sphere, plane, box, light or camera block.
std::span<const PropertySpec> PropertiesOf(ObjectKind kind);
// The spec of `name` in a block of `kind`, or nullptr when the block has no such property.
const PropertySpec* FindProperty(ObjectKind kind, Symbol name);
// The words a kWord property accepts, in the order of their values (0, 1, …).
std::span<const char* const> WordsOf(Symbol property);
// "sphere", "plane", "box", "light", "camera".
const char* ObjectKindName(ObjectKind kind);

}  // namespace lancer::lang
