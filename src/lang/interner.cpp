#include "lang/interner.h"

#include <algorithm>

namespace lancer::lang {

Interner::Interner() {
  // Order must follow enum WellKnown.
  static constexpr std::string_view kWellKnown[] = {"center",
                                                    "radius",
                                                    "rotation",
                                                    "shift",
                                                    "length",
                                                    "kd",
                                                    "ks",
                                                    "phong",
                                                    "color",
                                                    "colour",
                                                    "reflect",
                                                    "intensity",
                                                    "distance",
                                                    "angle",
                                                    "aperture",
                                                    "position",
                                                    "look_at",
                                                    "up",
                                                    "falloff",
                                                    "fade_distance",
                                                    "fade_power",
                                                    "samples",
                                                    "transparency",
                                                    "ior",
                                                    "fresnel",
                                                    "pattern",
                                                    "color2",
                                                    "pattern_scale",
                                                    "turbulence",
                                                    "image",
                                                    "mapping",
                                                    "base",
                                                    "apex",
                                                    "open",
                                                    "base_radius",
                                                    "apex_radius",
                                                    "normal",
                                                    "hole",
                                                    "major",
                                                    "minor",
                                                    "a",
                                                    "b",
                                                    "c",
                                                    "file",
                                                    "smooth",
                                                    "background",
                                                    "objet",
                                                    "object",
                                                    "flottant",
                                                    "float",
                                                    "entier",
                                                    "int",
                                                    "booleen",
                                                    "bool",
                                                    "chaine",
                                                    "string",
                                                    "vecteur",
                                                    "vector",
                                                    "sin",
                                                    "cos",
                                                    "tan",
                                                    "asin",
                                                    "acos",
                                                    "atan",
                                                    "atan2",
                                                    "sqrt",
                                                    "abs",
                                                    "min",
                                                    "max",
                                                    "floor",
                                                    "ceil",
                                                    "round",
                                                    "pow",
                                                    "exp",
                                                    "log",
                                                    "dot",
                                                    "cross",
                                                    "normalize",
                                                    "random",
                                                    "noise",
                                                    "to",
                                                    "step",
                                                    "do"};
  static_assert(std::size(kWellKnown) == kWellKnownCount);
  for (std::string_view name : kWellKnown) Intern(name);
}

namespace {

constexpr Symbol kEmpty = ~Symbol{0};

std::uint64_t Hash(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a
  for (char c : text) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return hash ^ (hash >> 32);
}

}  // namespace

void Interner::Grow() {
  table_.assign(std::max<std::size_t>(256, table_.size() * 2), kEmpty);
  const std::size_t mask = table_.size() - 1;
  for (Symbol symbol = 0; symbol < names_.size(); ++symbol) {
    std::size_t slot = hashes_[symbol] & mask;
    while (table_[slot] != kEmpty) slot = (slot + 1) & mask;
    table_[slot] = symbol;
  }
}

Symbol Interner::Intern(std::string_view text) {
  if ((names_.size() + 1) * 2 > table_.size()) Grow();
  const std::uint64_t hash = Hash(text);
  const std::size_t mask = table_.size() - 1;
  std::size_t slot = hash & mask;
  while (table_[slot] != kEmpty) {
    const Symbol symbol = table_[slot];
    if (hashes_[symbol] == hash && names_[symbol] == text) return symbol;
    slot = (slot + 1) & mask;
  }
  const std::string& stored = storage_.emplace_back(text);
  const Symbol symbol = static_cast<Symbol>(names_.size());
  names_.push_back(stored);
  hashes_.push_back(hash);
  table_[slot] = symbol;
  return symbol;
}

}  // namespace lancer::lang
