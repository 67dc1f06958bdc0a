#include "serve/text_position.h"

#include <algorithm>

namespace lancer::serve {
namespace {

// Bytes in the UTF-8 sequence led by `lead` (1 for a stray continuation byte).
int SequenceLength(unsigned char lead) {
  if (lead >= 0xF0) return 4;
  if (lead >= 0xE0) return 3;
  if (lead >= 0xC0) return 2;
  return 1;
}

}  // namespace

LineIndex::LineIndex(std::string_view text) : text_(text) {
  line_starts_.push_back(0);
  for (std::uint32_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') line_starts_.push_back(i + 1);
  }
}

Utf16Position LineIndex::ToPosition(std::uint32_t offset) const {
  offset = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text_.size()));
  const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const int line = static_cast<int>(it - line_starts_.begin()) - 1;
  int character = 0;
  for (std::uint32_t i = line_starts_[line]; i < offset;) {
    const int length = SequenceLength(static_cast<unsigned char>(text_[i]));
    character += length == 4 ? 2 : 1;
    i += length;
  }
  return {line, character};
}

std::uint32_t LineIndex::ToOffset(Utf16Position position) const {
  if (position.line < 0) return 0;
  if (position.line >= line_count()) return static_cast<std::uint32_t>(text_.size());
  std::uint32_t i = line_starts_[position.line];
  const std::uint32_t line_end = position.line + 1 < line_count()
                                     ? line_starts_[position.line + 1] - 1
                                     : static_cast<std::uint32_t>(text_.size());
  for (int character = 0; character < position.character && i < line_end;) {
    const int length = SequenceLength(static_cast<unsigned char>(text_[i]));
    character += length == 4 ? 2 : 1;
    i = std::min<std::uint32_t>(i + length, line_end);
  }
  return i;
}

}  // namespace lancer::serve
