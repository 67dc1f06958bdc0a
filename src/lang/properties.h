#pragma once

#include <cstdint>
#include <span>

#include "lang/ast.h"
#include "lang/interner.h"

namespace lancer::lang {

// One property a block accepts: how many values it takes and whether it must be given.
struct PropertySpec {
  Symbol name;
  std::uint8_t min_values;
  std::uint8_t max_values;
  bool required;
};

// The properties of a sphere, plane, box, light or camera block.
std::span<const PropertySpec> PropertiesOf(ObjectKind kind);
// The spec of `name` in a block of `kind`, or nullptr when the block has no such property.
const PropertySpec* FindProperty(ObjectKind kind, Symbol name);
// "sphere", "plane", "box", "light", "camera".
const char* ObjectKindName(ObjectKind kind);

}  // namespace lancer::lang
