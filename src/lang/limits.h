#pragma once

#include <cstddef>
#include <cstdint>

namespace lancer::lang {

// Bounds that keep a hostile or mistaken scene within seconds and a few GiB. Each is settable
// from the command line; docs/language.md lists the defaults.
struct Limits {
  std::size_t max_nesting = 1000;                     // parentheses, blocks and operators, nested
  std::size_t max_recursion_depth = 200'000;          // procedure calls in progress at once
  std::uint64_t max_steps = 100'000'000;              // statements executed, in all
  std::uint64_t max_objects = 10'000'000;             // shapes and lights put into the scene
  std::size_t max_identifier_length = 1024;           // bytes
  std::size_t max_file_bytes = std::size_t{1} << 31;  // 2 GiB: spans are 32-bit offsets
};

}  // namespace lancer::lang
