#include "lang/diagnostic.h"

#include <algorithm>
#include <cstdio>
#include <tuple>

#include "lang/utf8.h"

namespace lancer::lang {
namespace {

constexpr std::string_view kNames[] = {
#define X(name, text) text,
#include "lang/diagnostic_kinds.def"
#undef X
};

const char* kBold = "\033[1m";
const char* kRed = "\033[1;31m";
const char* kCyan = "\033[1;36m";
const char* kGreen = "\033[1;32m";
const char* kReset = "\033[0m";

bool IsContinuationByte(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

// Length of the well-formed character at text[i], or 0 for a byte that starts none.
std::size_t CharacterLength(std::string_view text, std::size_t i) {
  return static_cast<unsigned char>(text[i]) < 0x80 ? 1 : Utf8Sequence(text, i, nullptr);
}

// Lines longer than this are shown as a window around the span.
constexpr std::uint32_t kMaxShownBytes = 160;

// Appends the source line of `span` and a ^~~ underline under it.
void AppendExcerpt(const SourceFile& source, Span span, bool color, std::string& out) {
  const LineColumn start = source.Locate(span.begin);
  const std::string_view whole_line = source.Line(start.line);
  const std::string_view text = source.text();
  std::uint32_t line_begin = static_cast<std::uint32_t>(whole_line.data() - text.data());
  std::uint32_t line_end = line_begin + static_cast<std::uint32_t>(whole_line.size());
  const bool cut_front =
      span.begin > line_begin + kMaxShownBytes / 2 && line_end - line_begin > kMaxShownBytes;
  if (cut_front) line_begin = span.begin - kMaxShownBytes / 2;
  const bool cut_back = line_end - line_begin > kMaxShownBytes;
  if (cut_back) line_end = line_begin + kMaxShownBytes;
  // Never cut inside a character.
  while (line_begin < span.begin && IsContinuationByte(text[line_begin])) ++line_begin;
  while (line_end > line_begin && line_end < text.size() && IsContinuationByte(text[line_end]))
    --line_end;
  char number[32];
  std::snprintf(number, sizeof number, "%5d", start.line);
  out += number;
  out += " | ";
  if (cut_front) out += "...";
  // Control characters and bytes that are not UTF-8 would garble the terminal: show '?'.
  for (std::uint32_t i = line_begin; i < line_end;) {
    const char c = text[i];
    const std::size_t length = CharacterLength(text, i);
    if (length == 0 || (static_cast<unsigned char>(c) < 0x20 && c != '\t')) {
      out += '?';
      ++i;
    } else {
      out.append(text.substr(i, length));
      i += static_cast<std::uint32_t>(length);
    }
  }
  if (cut_back) out += "...";
  out += "\n      | ";
  if (cut_front) out += "   ";
  // The underline copies tabs from the prefix so that it lines up.
  for (std::uint32_t i = line_begin; i < span.begin && i < line_end;) {
    out += text[i] == '\t' ? '\t' : ' ';
    i += static_cast<std::uint32_t>(std::max<std::size_t>(1, CharacterLength(text, i)));
  }
  if (color) out += kGreen;
  out += '^';
  const std::uint32_t stop = std::min(span.end, line_end);
  for (std::uint32_t i = span.begin + 1; i < stop; ++i) {
    if (!IsContinuationByte(text[i])) out += '~';
  }
  if (color) out += kReset;
  out += '\n';
}

void AppendHeader(const SourceFile& source, Span span, const char* label, const char* label_color,
                  const std::string& message, bool color, std::string& out) {
  const LineColumn at = source.Locate(span.begin);
  if (color) out += kBold;
  out += source.name();
  out += ':' + std::to_string(at.line) + ':' + std::to_string(at.column) + ": ";
  if (color) out += label_color;
  out += label;
  if (color) {
    out += kReset;
    out += kBold;
  }
  out += ' ';
  out += message;
  if (color) out += kReset;
  out += '\n';
}

// A JSON string, valid UTF-8 whatever `text` holds (a file name is any bytes): a byte that
// starts no well-formed UTF-8 character becomes U+FFFD, control characters are escaped.
void AppendJsonString(std::string_view text, std::string& out) {
  out += '"';
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    const std::size_t length = CharacterLength(text, i);
    if (length == 0) {
      out += "\xEF\xBF\xBD";
      ++i;
      continue;
    }
    if (length > 1) {
      out.append(text.substr(i, length));
      i += length;
      continue;
    }
    ++i;
    if (c == '"') {
      out += "\\\"";
    } else if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
      out += escaped;
    } else {
      out += c;
    }
  }
  out += '"';
}

void AppendJsonLocation(const SourceFile& source, Span span, std::string& out) {
  const LineColumn begin = source.Locate(span.begin);
  const LineColumn end = source.Locate(span.end);
  out += "\"line\":" + std::to_string(begin.line) + ",\"column\":" + std::to_string(begin.column) +
         ",\"end_line\":" + std::to_string(end.line) +
         ",\"end_column\":" + std::to_string(end.column) +
         ",\"begin\":" + std::to_string(span.begin) + ",\"end\":" + std::to_string(span.end);
}

}  // namespace

std::string_view KindName(DiagnosticKind kind) { return kNames[static_cast<int>(kind)]; }

const std::vector<DiagnosticKind>& AllKinds() {
  static const std::vector<DiagnosticKind> kinds = [] {
    std::vector<DiagnosticKind> all;
    for (std::size_t i = 0; i < std::size(kNames); ++i)
      all.push_back(static_cast<DiagnosticKind>(i));
    return all;
  }();
  return kinds;
}

Diagnostic& DiagnosticSink::Error(DiagnosticKind kind, Span span, std::string message) {
  ++error_count_;
  diagnostics_.push_back({kind, Severity::Error, span, std::move(message), {}});
  return diagnostics_.back();
}

Diagnostic& DiagnosticSink::Warning(DiagnosticKind kind, Span span, std::string message) {
  diagnostics_.push_back({kind, Severity::Warning, span, std::move(message), {}});
  return diagnostics_.back();
}

std::vector<Diagnostic> DiagnosticSink::TakeSorted() {
  std::stable_sort(
      diagnostics_.begin(), diagnostics_.end(),
      [](const Diagnostic& a, const Diagnostic& b) { return a.span.begin < b.span.begin; });
  error_count_ = 0;
  return std::move(diagnostics_);
}

std::string RenderText(const SourceFile& source, const std::vector<Diagnostic>& diagnostics,
                       bool color) {
  std::string out;
  for (const Diagnostic& d : diagnostics) {
    const bool error = d.severity == Severity::Error;
    AppendHeader(source, d.span, error ? "error:" : "warning:", error ? kRed : kCyan, d.message,
                 color, out);
    AppendExcerpt(source, d.span, color, out);
    for (const Note& note : d.notes) {
      AppendHeader(source, note.span, "note:", kCyan, note.message, color, out);
      AppendExcerpt(source, note.span, color, out);
    }
  }
  return out;
}

void AppendJson(const SourceFile& source, const std::vector<Diagnostic>& diagnostics,
                std::string& out, bool& first) {
  for (const Diagnostic& d : diagnostics) {
    if (!first) out += ",\n";
    first = false;
    out += "{\"file\":";
    AppendJsonString(source.name(), out);
    out += ",\"severity\":";
    out += d.severity == Severity::Error ? "\"error\"" : "\"warning\"";
    out += ",\"kind\":";
    AppendJsonString(KindName(d.kind), out);
    out += ",\"message\":";
    AppendJsonString(d.message, out);
    out += ',';
    AppendJsonLocation(source, d.span, out);
    out += ",\"notes\":[";
    for (std::size_t i = 0; i < d.notes.size(); ++i) {
      if (i) out += ',';
      out += "{\"message\":";
      AppendJsonString(d.notes[i].message, out);
      out += ',';
      AppendJsonLocation(source, d.notes[i].span, out);
      out += '}';
    }
    out += "]}";
  }
}

namespace {

// The file a span is in, and the span as an offset in that file.
std::pair<const SourceFile*, Span> Localize(const std::vector<SourceRange>& files, Span span) {
  const SourceRange* in = &files.front();
  for (const SourceRange& range : files) {
    if (range.base <= span.begin && range.base >= in->base) in = &range;
  }
  return {in->file, {span.begin - in->base, span.end - in->base}};
}

Diagnostic Localized(const std::vector<SourceRange>& files, const Diagnostic& d,
                     const SourceFile*& file) {
  Diagnostic local = d;
  std::tie(file, local.span) = Localize(files, d.span);
  local.notes.clear();
  return local;
}

}  // namespace

std::string RenderText(const std::vector<SourceRange>& files,
                       const std::vector<Diagnostic>& diagnostics, bool color) {
  if (files.size() == 1) return RenderText(*files[0].file, diagnostics, color);
  std::string out;
  for (const Diagnostic& d : diagnostics) {
    const bool error = d.severity == Severity::Error;
    const auto [file, span] = Localize(files, d.span);
    AppendHeader(*file, span, error ? "error:" : "warning:", error ? kRed : kCyan, d.message, color,
                 out);
    AppendExcerpt(*file, span, color, out);
    for (const Note& note : d.notes) {
      const auto [note_file, note_span] = Localize(files, note.span);
      AppendHeader(*note_file, note_span, "note:", kCyan, note.message, color, out);
      AppendExcerpt(*note_file, note_span, color, out);
    }
  }
  return out;
}

void AppendJson(const std::vector<SourceRange>& files, const std::vector<Diagnostic>& diagnostics,
                std::string& out, bool& first) {
  if (files.size() == 1) return AppendJson(*files[0].file, diagnostics, out, first);
  for (const Diagnostic& d : diagnostics) {
    const SourceFile* file = nullptr;
    Diagnostic local = Localized(files, d, file);
    // Notes in another file than their diagnostic are shown at their place in theirs.
    for (const Note& note : d.notes) {
      const auto [note_file, note_span] = Localize(files, note.span);
      local.notes.push_back(
          {note_file == file ? note_span : Span{0, 0},
           note_file == file ? note.message : note_file->name() + ": " + note.message});
    }
    AppendJson(*file, {local}, out, first);
  }
}

std::string_view ClosestName(std::string_view name,
                             const std::vector<std::string_view>& candidates) {
  // At most one edit per three characters: a one- or two-letter name has no plausible typo.
  std::string_view best;
  std::size_t best_distance = name.size() / 3 + 1;  // strictly below counts
  std::vector<std::size_t> before, previous, row;
  for (std::string_view candidate : candidates) {
    if (candidate == name) continue;
    const std::size_t n = candidate.size();
    if ((n > name.size() ? n - name.size() : name.size() - n) >= best_distance) continue;
    // Edit distance with transpositions (optimal string alignment: 'ligth' is one edit from
    // 'light'), one row at a time, keeping the two rows before.
    before.assign(n + 1, 0);
    previous.resize(n + 1);
    row.resize(n + 1);
    for (std::size_t j = 0; j <= n; ++j) previous[j] = j;
    for (std::size_t i = 1; i <= name.size(); ++i) {
      row[0] = i;
      for (std::size_t j = 1; j <= n; ++j) {
        const std::size_t cost = name[i - 1] == candidate[j - 1] ? 0 : 1;
        row[j] = std::min({previous[j] + 1, row[j - 1] + 1, previous[j - 1] + cost});
        if (i > 1 && j > 1 && name[i - 1] == candidate[j - 2] && name[i - 2] == candidate[j - 1])
          row[j] = std::min(row[j], before[j - 2] + 1);
      }
      std::swap(before, previous);
      std::swap(previous, row);
    }
    row.swap(previous);
    if (row[n] < best_distance) {
      best_distance = row[n];
      best = candidate;
    }
  }
  return best;
}

}  // namespace lancer::lang
