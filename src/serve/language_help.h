#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "lang/ast.h"

namespace lancer::serve {

// A property of a block as the reference describes it, for hovers and completion.
struct PropertyHelp {
  std::string name;
  std::string detail;         // "sphere property: 1 value, required"
  std::string documentation;  // meaning, range and default
};

// The properties a block of `kind` accepts, in the reference's order.
std::vector<PropertyHelp> PropertiesHelp(lang::ObjectKind kind);
// Markdown for a property of a block, or empty when the block has no such property.
std::string PropertyHover(lang::ObjectKind kind, std::string_view name);
// "sin(x: flottant) -> flottant" and its note, or empty when `name` is no built-in function.
std::string FunctionSignature(std::string_view name);
std::string FunctionHover(std::string_view name);
// One line about a reserved word, or empty.
std::string KeywordHover(std::string_view keyword);
// The reserved words, and the names of the built-in functions.
const std::vector<std::string_view>& Keywords();
const std::vector<std::string_view>& FunctionNames();

}  // namespace lancer::serve
