#pragma once

#include "lang/limits.h"

namespace lancer::fuzz {

// Limits small enough that every fuzzed input ends within milliseconds.
inline lang::Limits SmallLimits() {
  lang::Limits limits;
  limits.max_nesting = 200;
  limits.max_recursion_depth = 2000;
  limits.max_steps = 100'000;
  limits.max_objects = 2'000;
  return limits;
}

}  // namespace lancer::fuzz
