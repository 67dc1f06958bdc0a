#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "lang/source.h"

namespace lancer::lang {

enum class DiagnosticKind {
#define X(name, text) name,
#include "lang/diagnostic_kinds.def"
#undef X
};

// The catalogue name of a kind, e.g. "unknown-variable".
std::string_view KindName(DiagnosticKind kind);
// Every kind, in catalogue order.
const std::vector<DiagnosticKind>& AllKinds();

enum class Severity { Error, Warning };

// A secondary location that explains a diagnostic ("'if' opened here").
struct Note {
  Span span;
  std::string message;
};

// One problem found in a scene file: data only; printing is the renderer's job.
struct Diagnostic {
  DiagnosticKind kind;
  Severity severity = Severity::Error;
  Span span;
  std::string message;
  std::vector<Note> notes;
};

// Where the stages put what they find. Nothing is printed here.
class DiagnosticSink {
 public:
  Diagnostic& Error(DiagnosticKind kind, Span span, std::string message);
  // A warning does not make the scene incorrect.
  Diagnostic& Warning(DiagnosticKind kind, Span span, std::string message);
  std::size_t error_count() const { return error_count_; }
  bool empty() const { return diagnostics_.empty(); }
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  Diagnostic& at(std::size_t index) { return diagnostics_[index]; }
  // The diagnostics ordered by position (stable for equal positions).
  std::vector<Diagnostic> TakeSorted();

 private:
  std::vector<Diagnostic> diagnostics_;
  std::size_t error_count_ = 0;
};

enum class ColorMode { Auto, Always, Never };

// One file of a load and the offset of its spans (an included file's spans start past those
// of the files before it, so that a span alone says which file it is in).
struct SourceRange {
  const SourceFile* file;
  std::uint32_t base;
};

// Prints diagnostics clang-style: "file:line:col: error: message", the source line, a ^~~
// underline of the span, then each note the same way.
std::string RenderText(const SourceFile& source, const std::vector<Diagnostic>& diagnostics,
                       bool color);
// The same over the files of one load (LoadResult::files): each span is shown in its file.
std::string RenderText(const std::vector<SourceRange>& files,
                       const std::vector<Diagnostic>& diagnostics, bool color);
void AppendJson(const std::vector<SourceRange>& files, const std::vector<Diagnostic>& diagnostics,
                std::string& out, bool& first);
// Appends the diagnostics as JSON objects (without the enclosing brackets), comma-separated;
// `first` tracks whether a comma is owed across files.
void AppendJson(const SourceFile& source, const std::vector<Diagnostic>& diagnostics,
                std::string& out, bool& first);

// "Did you mean" helper: the candidate closest to `name` by edit distance, or empty when none
// is close enough to be a plausible typo.
std::string_view ClosestName(std::string_view name,
                             const std::vector<std::string_view>& candidates);

}  // namespace lancer::lang
