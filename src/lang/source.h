#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lancer::lang {

// A half-open byte range [begin, end) in one source file.
struct Span {
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
  friend bool operator==(const Span&, const Span&) = default;
};

// Joins two spans into the smallest span covering both.
inline Span Join(Span a, Span b) {
  return {a.begin < b.begin ? a.begin : b.begin, a.end > b.end ? a.end : b.end};
}

// 1-based line and column; the column counts UTF-8 code points.
struct LineColumn {
  int line = 1;
  int column = 1;
};

// The text of a scene file and its name as the user gave it. The text is always followed by
// a NUL byte (the lexer relies on it).
class SourceFile {
 public:
  SourceFile(std::string name, std::string text);
  SourceFile(SourceFile&& other) noexcept;
  SourceFile& operator=(SourceFile&&) = delete;
  SourceFile(const SourceFile&) = delete;
  ~SourceFile();

  // Reads a file: a regular file is mapped into memory rather than copied (a scene can be
  // hundreds of megabytes). On failure returns false and a one-line reason in `error`
  // ("cannot read 'a.scn': No such file or directory").
  // A file larger than `max_bytes` is not read: its text is empty and size() tells how large
  // it is (for a pipe, that it has more than max_bytes), so that LoadScene reports it.
  // The path "-" reads standard input, named "<stdin>" in messages.
  static bool Read(const std::string& path, std::size_t max_bytes, std::optional<SourceFile>& out,
                   std::string& error);
  // Reads an open descriptor (a file, a pipe, a terminal) as Read does; does not close it.
  static bool ReadDescriptor(int fd, const std::string& name, std::size_t max_bytes,
                             std::optional<SourceFile>& out, std::string& error);

  const std::string& name() const { return name_; }
  std::string_view text() const { return text_; }
  // Bytes in the file: the text's size, unless the file was too large to be read.
  std::uint64_t size() const { return size_; }
  // False for a stream (a pipe) that was too large: it was read no further, and size() is
  // only how much was read.
  bool size_known() const { return size_known_; }

  // Line and column of a byte offset (computed on demand: only printing needs them). A
  // byte-order mark at the start of the file takes no column.
  LineColumn Locate(std::uint32_t offset) const;
  // The text of a 1-based line, without its line break.
  std::string_view Line(int line) const;
  // Gives back to the kernel the mapped pages before `offset` (a read file's): the text stays
  // readable, its pages read again from the page cache if ever needed (a diagnostic's line),
  // so that a long file read front to back does not stay in the process's memory as a whole.
  void ReleaseBefore(std::uint32_t offset) const;

 private:
  void IndexLines() const;
  static bool ReadStream(int fd, const std::string& name, std::size_t max_bytes,
                         std::optional<SourceFile>& out, std::string& error);

  SourceFile(std::string name, void* mapping, std::size_t mapping_size, std::size_t size);

  std::string name_;
  std::string owned_;
  void* mapping_ = nullptr;
  std::size_t mapping_size_ = 0;
  std::string_view text_;
  std::uint64_t size_ = 0;
  bool size_known_ = true;
  mutable std::size_t released_ = 0;  // ReleaseBefore's pages, from the start
  mutable std::vector<std::uint32_t> line_starts_;
  // The last position located: diagnostics come in order, so columns are counted onward
  // from it rather than from the start of the line (a long line with many errors).
  mutable std::uint32_t last_offset_ = 0;
  mutable LineColumn last_position_;
};

}  // namespace lancer::lang
