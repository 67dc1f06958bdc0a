#include "lang/formatter.h"

#include <algorithm>
#include <string>

#include "base/arena.h"
#include "lang/interner.h"
#include "lang/lexer.h"
#include "lang/parser.h"

namespace lancer::lang {
namespace {

bool Opens(TokenKind kind) {
  return IsBlockOpener(kind) || kind == TokenKind::kLeftParen || kind == TokenKind::kLeftBracket;
}

bool Closes(TokenKind kind) {
  return kind == TokenKind::kEnd || kind == TokenKind::kElse || kind == TokenKind::kRightParen ||
         kind == TokenKind::kRightBracket;
}

// A token after which a '-' can only be unary.
bool ExpectsOperand(TokenKind kind) {
  switch (kind) {
    case TokenKind::kIdentifier:
    case TokenKind::kInteger:
    case TokenKind::kFloat:
    case TokenKind::kString:
    case TokenKind::kRightParen:
    case TokenKind::kRightBracket:
    case TokenKind::kEnd:
    case TokenKind::kTrue:
    case TokenKind::kFalse:
    case TokenKind::kPi:
    case TokenKind::kError:
      return false;
    default:
      return true;
  }
}

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Columns taken by `text`: its characters (UTF-8 code points), as the diagnostics count them.
std::size_t Width(std::string_view text) {
  std::size_t width = 0;
  for (const char c : text) width += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return width;
}

struct Line {
  std::vector<Token> tokens;
  std::string comment;  // with its '#', or empty
};

// An opener still open: the indentation of the line it is on, and of its body (two more:
// what several openers on one line open is one level).
struct Open {
  TokenKind kind;
  std::size_t line_indent;
};

// The indentation of a line inside everything in `open`.
std::size_t BodyIndent(const std::vector<Open>& open) {
  return open.empty() ? 0 : open.back().line_indent + 2;
}

// Pops what `kind` closes from `open` (tolerant of unbalanced input); returns the indentation
// of the line of the opener it closes, or BodyIndent when it closes nothing.
std::size_t Close(TokenKind kind, std::vector<Open>& open) {
  const bool block = kind == TokenKind::kEnd || kind == TokenKind::kElse;
  const std::size_t body = BodyIndent(open);
  while (!open.empty()) {
    const Open opener = open.back();
    open.pop_back();
    if (block ? IsBlockOpener(opener.kind)
              : opener.kind == (kind == TokenKind::kRightParen ? TokenKind::kLeftParen
                                                               : TokenKind::kLeftBracket)) {
      return opener.line_indent;
    }
  }
  return body;
}

// Errors the parser reports about well-formed text (a property a block does not have, a
// wrong number of values, an unknown type name, a 'camera' inside a procedure): every token
// is read as written and the blocks are as they look, so the file can be formatted.
bool KeepsTheTokens(DiagnosticKind kind) {
  return kind == DiagnosticKind::UnknownProperty || kind == DiagnosticKind::WrongValueCount ||
         kind == DiagnosticKind::UnknownType || kind == DiagnosticKind::MisplacedDefinition;
}

// The syntax errors of `text` (lexical ones included), as the parser reports them.
std::vector<Diagnostic> SyntaxErrors(std::string_view text, const Limits& limits) {
  DiagnosticSink sink;
  Interner interner;
  Arena arena;
  Parser parser(text, interner, sink, limits);
  parser.SetArena(&arena);
  TopLevel item;
  while (parser.Next(item)) arena.Reset();
  if (sink.error_count() == 0) return {};
  std::vector<Diagnostic> errors;
  for (Diagnostic& diagnostic : sink.TakeSorted())
    if (diagnostic.severity == Severity::Error && !KeepsTheTokens(diagnostic.kind))
      errors.push_back(std::move(diagnostic));
  return errors;
}

// Lays the text out line by line as it is lexed: only the open blocks and the current run of
// commented lines are kept, so a large flat scene costs little more than its output.
class Formatter {
 public:
  explicit Formatter(std::string_view text) : text_(text) {}

  std::string Run() {
    DiagnosticSink sink;
    Interner interner;
    Lexer lexer(text_, interner, sink, ~std::size_t{0});
    std::uint32_t previous_end = 0;
    for (;;) {
      const Token token = lexer.Next();
      ReadGap(previous_end, token.span.begin);
      if (token.kind == TokenKind::kEof) break;
      line_.tokens.push_back(token);
      previous_end = token.span.end;
    }
    EndLine();
    FlushRun();
    return std::move(out_);
  }

 private:
  // White space and comments between two tokens: line breaks and comments.
  void ReadGap(std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t i = begin; i < end; ++i) {
      if (text_[i] == '\n') {
        EndLine();
      } else if (text_[i] == '#') {
        std::uint32_t stop = i;
        while (stop < end && text_[stop] != '\n') ++stop;
        std::uint32_t last = stop;
        while (last > i && IsBlank(text_[last - 1])) --last;
        line_.comment.assign(text_.substr(i, last - i));
        i = stop - 1;
      }
    }
  }

  std::string_view Spelling(const Token& token) const {
    return text_.substr(token.span.begin, token.span.end - token.span.begin);
  }

  bool Space(const Token& before, const Token& token, const Token* previous_before) const;
  // The code of one line, indented, without its comment; updates the open blocks.
  std::string PrintCode(const Line& line);
  // Prints line_ (or holds it in the run of commented lines) and empties it.
  void EndLine();
  // Prints the run of lines with code and a comment, the comments in one column.
  void FlushRun();

  std::string_view text_;
  std::string out_;
  Line line_;               // the line being read
  std::vector<Open> open_;  // the blocks and brackets open after the lines printed
  std::vector<Line> run_;   // lines with code and a comment: code in `tokens`' place
  std::vector<std::string> run_code_;
  bool pending_blank_ = false;        // blank lines were read since the last line printed
  Token previous_, previous_before_;  // the last two tokens printed
  int printed_ = 0;                   // tokens printed, up to 2
};

// Whether one space separates `before` and `token` on a line; `previous_before` is the token
// before `before` (nullptr at the start of the file).
bool Formatter::Space(const Token& before, const Token& token, const Token* previous_before) const {
  const TokenKind a = before.kind, b = token.kind;
  if (a == TokenKind::kLeftParen || a == TokenKind::kLeftBracket) return false;
  if (b == TokenKind::kRightParen || b == TokenKind::kRightBracket || b == TokenKind::kComma)
    return false;
  // '1 .x' keeps its space: '1.' would read as a number.
  if (b == TokenKind::kDot) return a == TokenKind::kInteger || a == TokenKind::kFloat;
  if (a == TokenKind::kDot) return false;
  if (b == TokenKind::kLeftParen) return a != TokenKind::kIdentifier;
  if (a == TokenKind::kBang) return b == TokenKind::kAssign || b == TokenKind::kEqual;
  if (a == TokenKind::kMinus) {
    // A unary minus sticks to its operand. After a value, the author's spacing decides
    // ('x -1' and 'x - 1' read the same; 'center -1' is a property and a negative number).
    if (!previous_before || ExpectsOperand(previous_before->kind)) return false;
    const bool space_before = before.span.begin > 0 && (IsBlank(text_[before.span.begin - 1]) ||
                                                        text_[before.span.begin - 1] == '\n');
    const bool space_after = token.span.begin > before.span.end;
    return !(space_before && !space_after);
  }
  return true;
}

std::string Formatter::PrintCode(const Line& line) {
  std::string code;
  // A line that starts with closers ('end', 'else', ')', ']') lines up with the line that
  // opened what they close; any other, with the body of what is open.
  std::size_t indent = BodyIndent(open_);
  if (line.tokens.empty()) return code.append(indent, ' ');
  std::vector<Open> shown = open_;
  for (const Token& token : line.tokens) {
    if (!Closes(token.kind)) break;
    indent = Close(token.kind, shown);
  }
  // A 'then' on its own line belongs to the header of its 'if'.
  if (line.tokens.front().kind == TokenKind::kThen && !open_.empty())
    indent = open_.back().line_indent;
  code.append(indent, ' ');
  for (std::size_t t = 0; t < line.tokens.size(); ++t) {
    const Token& token = line.tokens[t];
    if (t > 0 && Space(previous_, token, printed_ >= 2 ? &previous_before_ : nullptr)) code += ' ';
    code += Spelling(token);
    if (Closes(token.kind)) Close(token.kind, open_);
    if (Opens(token.kind) || token.kind == TokenKind::kElse) {
      open_.push_back({token.kind == TokenKind::kElse ? TokenKind::kIf : token.kind, indent});
    }
    previous_before_ = previous_;
    previous_ = token;
    printed_ = std::min(printed_ + 1, 2);
  }
  return code;
}

void Formatter::EndLine() {
  if (line_.tokens.empty() && line_.comment.empty()) {
    pending_blank_ = !out_.empty() || !run_code_.empty();
    return;
  }
  if (pending_blank_) {
    FlushRun();
    out_ += '\n';
    pending_blank_ = false;
  }
  std::string code = PrintCode(line_);
  if (!line_.tokens.empty() && !line_.comment.empty()) {
    run_code_.push_back(std::move(code));
    run_.push_back({{}, std::move(line_.comment)});
  } else {
    FlushRun();
    out_ += code;
    out_ += line_.comment;
    out_ += '\n';
  }
  line_.tokens.clear();
  line_.comment.clear();
}

void Formatter::FlushRun() {
  std::size_t column = 0;
  for (const std::string& code : run_code_) column = std::max(column, Width(code) + 2);
  for (std::size_t i = 0; i < run_code_.size(); ++i) {
    out_ += run_code_[i];
    out_.append(column - Width(run_code_[i]), ' ');
    out_ += run_[i].comment;
    out_ += '\n';
  }
  run_code_.clear();
  run_.clear();
}

}  // namespace

FormatResult FormatScene(std::string_view text, const Limits& limits) {
  // A copy: the lexer needs a NUL byte after the text.
  const std::string owned(text);
  FormatResult result;
  result.diagnostics = SyntaxErrors(owned, limits);
  if (!result.diagnostics.empty()) return result;
  result.ok = true;
  result.text = Formatter(owned).Run();
  return result;
}

}  // namespace lancer::lang
