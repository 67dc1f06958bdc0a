#include "lang/interner.h"

namespace lancer::lang {

Interner::Interner() {
  // Order must follow enum WellKnown.
  static constexpr std::string_view kWellKnown[] = {
      "center", "radius", "rotation", "shift", "length", "kd", "ks", "phong",
      "color", "colour", "reflect", "intensity", "distance", "angle", "aperture",
      "objet", "object", "flottant", "float", "entier", "int", "booleen", "bool",
      "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sqrt", "abs",
      "min", "max", "floor", "ceil", "round", "pow", "exp", "log"};
  static_assert(std::size(kWellKnown) == kWellKnownCount);
  for (std::string_view name : kWellKnown) Intern(name);
}

Symbol Interner::Intern(std::string_view text) {
  auto it = symbols_.find(text);
  if (it != symbols_.end()) return it->second;
  const std::string& stored = storage_.emplace_back(text);
  const Symbol symbol = static_cast<Symbol>(names_.size());
  names_.push_back(stored);
  symbols_.emplace(stored, symbol);
  return symbol;
}

}  // namespace lancer::lang
