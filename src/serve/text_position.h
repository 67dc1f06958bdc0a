#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace lancer::serve {

// A position as the Language Server Protocol counts it: 0-based line, and 0-based character
// in UTF-16 code units (a letter outside the BMP counts two).
struct Utf16Position {
  int line = 0;
  int character = 0;
  friend bool operator==(const Utf16Position&, const Utf16Position&) = default;
};

// Converts between byte offsets of a UTF-8 text and protocol positions. Lines end at '\n'
// (a '\r' before it belongs to no column anyone can reach).
class LineIndex {
 public:
  explicit LineIndex(std::string_view text);

  Utf16Position ToPosition(std::uint32_t offset) const;
  // The byte offset of a position; a character past the end of its line clamps to the line's
  // end, a line past the last one to the end of the text.
  std::uint32_t ToOffset(Utf16Position position) const;
  int line_count() const { return static_cast<int>(line_starts_.size()); }

 private:
  std::string_view text_;
  std::vector<std::uint32_t> line_starts_;
};

}  // namespace lancer::serve
