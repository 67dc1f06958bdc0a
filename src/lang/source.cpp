#include "lang/source.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace lancer::lang {

SourceFile::SourceFile(std::string name, std::string text)
    : name_(std::move(name)), owned_(std::move(text)), text_(owned_), size_(text_.size()) {}

SourceFile::SourceFile(std::string name, void* mapping, std::size_t mapping_size, std::size_t size)
    : name_(std::move(name)),
      mapping_(mapping),
      mapping_size_(mapping_size),
      text_(static_cast<const char*>(mapping), size),
      size_(size) {}

SourceFile::SourceFile(SourceFile&& other) noexcept
    : name_(std::move(other.name_)),
      owned_(std::move(other.owned_)),
      mapping_(other.mapping_),
      mapping_size_(other.mapping_size_),
      text_(mapping_ ? other.text_ : std::string_view(owned_)),
      size_(other.size_),
      size_known_(other.size_known_),
      released_(other.released_),
      line_starts_(std::move(other.line_starts_)) {
  other.mapping_ = nullptr;
  other.text_ = {};
}

SourceFile::~SourceFile() {
  if (mapping_) ::munmap(mapping_, mapping_size_);
}

namespace {

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

}  // namespace

bool SourceFile::Read(const std::string& path, std::size_t max_bytes,
                      std::optional<SourceFile>& out, std::string& error) {
  if (path == "-") return ReadDescriptor(STDIN_FILENO, "<stdin>", max_bytes, out, error);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error = "cannot read '" + path + "': " + std::strerror(errno);
    return false;
  }
  const bool read = ReadDescriptor(fd, path, max_bytes, out, error);
  ::close(fd);
  return read;
}

bool SourceFile::ReadDescriptor(int fd, const std::string& name, std::size_t max_bytes,
                                std::optional<SourceFile>& out, std::string& error) {
  const auto fail = [&](int code) {
    error = "cannot read '" + name + "': " + (code ? std::strerror(code) : "it is a directory");
    return false;
  };
  struct stat info;
  if (::fstat(fd, &info) != 0) return fail(errno);
  if (S_ISDIR(info.st_mode)) return fail(0);
  if (S_ISREG(info.st_mode) && static_cast<std::uint64_t>(info.st_size) > max_bytes) {
    out.emplace(name, std::string());
    out->size_ = static_cast<std::uint64_t>(info.st_size);
    return true;
  }
  if (S_ISREG(info.st_mode) && info.st_size > 0 && ::lseek(fd, 0, SEEK_CUR) == 0) {
    // Reserve the file's pages plus one zero page (the NUL after the text), then map the file
    // over the front of it.
    const std::size_t size = static_cast<std::size_t>(info.st_size);
    const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    const std::size_t mapping_size = (size / page + 1) * page;
    void* reserved = ::mmap(nullptr, mapping_size, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (reserved != MAP_FAILED) {
      void* mapped =
          ::mmap(reserved, size, PROT_READ, MAP_PRIVATE | MAP_FIXED | MAP_POPULATE, fd, 0);
      if (mapped != MAP_FAILED) {
        out.emplace(SourceFile(name, mapped, mapping_size, size));
        return true;
      }
      ::munmap(reserved, mapping_size);
    }
  }
  return ReadStream(fd, name, max_bytes, out, error);
}

void SourceFile::ReleaseBefore(std::uint32_t offset) const {
  if (mapping_ == nullptr) return;
  const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t end = std::min<std::size_t>(offset, text_.size()) / page * page;
  if (end <= released_) return;
  // A private mapping of a file that is never written: its pages come back unchanged.
  ::madvise(static_cast<char*>(mapping_) + released_, end - released_, MADV_DONTNEED);
  released_ = end;
}

bool SourceFile::ReadStream(int fd, const std::string& name, std::size_t max_bytes,
                            std::optional<SourceFile>& out, std::string& error) {
  // Pipes, devices, empty files, or a failed mapping: read, never more than max_bytes + 1.
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const std::size_t room = std::min(sizeof buffer, max_bytes + 1 - text.size());
    const ssize_t got = ::read(fd, buffer, room);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      error = "cannot read '" + name + "': " + std::strerror(errno);
      return false;
    }
    text.append(buffer, static_cast<std::size_t>(got));
    if (text.size() > max_bytes) {
      // A stream with no end in sight (/dev/zero, a pipe): stop; it is too large anyway.
      out.emplace(name, std::string());
      out->size_ = text.size();
      out->size_known_ = false;
      return true;
    }
  }
  out.emplace(name, std::move(text));
  return true;
}

void SourceFile::IndexLines() const {
  if (!line_starts_.empty()) return;
  line_starts_.push_back(0);
  for (std::uint32_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
}

LineColumn SourceFile::Locate(std::uint32_t offset) const {
  IndexLines();
  offset = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text_.size()));
  auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const int line = static_cast<int>(it - line_starts_.begin());
  std::uint32_t from = line_starts_[line - 1];
  int column = 1;
  if (last_position_.line == line && last_offset_ <= offset && last_offset_ >= from) {
    from = last_offset_;
    column = last_position_.column;
  }
  if (line == 1 && from == 0 && text_.substr(0, 3) == kByteOrderMark && offset >= 3) from = 3;
  for (std::uint32_t i = from; i < offset; ++i) {
    // Continuation bytes of a multi-byte character do not start a new column.
    if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;
  }
  last_offset_ = offset;
  last_position_ = {line, column};
  return {line, column};
}

std::string_view SourceFile::Line(int line) const {
  IndexLines();
  if (line < 1 || line > static_cast<int>(line_starts_.size())) return {};
  std::uint32_t begin = line_starts_[line - 1];
  if (line == 1 && text_.substr(0, 3) == kByteOrderMark) begin = 3;
  std::uint32_t end = line < static_cast<int>(line_starts_.size())
                          ? line_starts_[line] - 1
                          : static_cast<std::uint32_t>(text_.size());
  if (end > begin && text_[end - 1] == '\r') --end;
  return std::string_view(text_).substr(begin, end - begin);
}

}  // namespace lancer::lang
