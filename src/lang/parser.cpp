#include "lang/parser.h"

#include <algorithm>

#include "base/big_stack.h"
#include "lang/properties.h"
#include "lang/scan_ahead.h"

namespace lancer::lang {
namespace {

// Binary operators by precedence (higher binds tighter), as in Lua's table.
struct BinaryInfo {
  Operator op;
  int precedence;
};

bool BinaryOf(TokenKind kind, BinaryInfo& info) {
  switch (kind) {
    case TokenKind::kOr:
    case TokenKind::kPipePipe:
      info = {Operator::kOr, 1};
      return true;
    case TokenKind::kAnd:
    case TokenKind::kAmpAmp:
      info = {Operator::kAnd, 2};
      return true;
    case TokenKind::kEqual:
      info = {Operator::kEqual, 3};
      return true;
    case TokenKind::kNotEqual:
      info = {Operator::kNotEqual, 3};
      return true;
    case TokenKind::kLess:
      info = {Operator::kLess, 3};
      return true;
    case TokenKind::kLessEqual:
      info = {Operator::kLessEqual, 3};
      return true;
    case TokenKind::kGreater:
      info = {Operator::kGreater, 3};
      return true;
    case TokenKind::kGreaterEqual:
      info = {Operator::kGreaterEqual, 3};
      return true;
    case TokenKind::kPlus:
      info = {Operator::kAdd, 4};
      return true;
    case TokenKind::kMinus:
      info = {Operator::kSubtract, 4};
      return true;
    case TokenKind::kStar:
      info = {Operator::kMultiply, 5};
      return true;
    case TokenKind::kSlash:
      info = {Operator::kDivide, 5};
      return true;
    default:
      return false;
  }
}

bool StartsStatement(TokenKind kind) {
  switch (kind) {
    case TokenKind::kLet:
    case TokenKind::kPut:
    case TokenKind::kIf:
    case TokenKind::kProc:
    case TokenKind::kAmbient:
    case TokenKind::kCamera:
    case TokenKind::kFor:
    case TokenKind::kFunc:
    case TokenKind::kReturn:
    case TokenKind::kInclude:
      return true;
    default:
      return false;
  }
}

// Tokens that open a block closed by 'end'.
bool OpensBlock(TokenKind kind) {
  switch (kind) {
    case TokenKind::kCylinder:
    case TokenKind::kCone:
    case TokenKind::kDisc:
    case TokenKind::kTorus:
    case TokenKind::kTriangle:
    case TokenKind::kUnion:
    case TokenKind::kIntersection:
    case TokenKind::kDifference:
    case TokenKind::kMesh:
    case TokenKind::kSphere:
    case TokenKind::kPlane:
    case TokenKind::kBox:
    case TokenKind::kLight:
    case TokenKind::kTranslate:
    case TokenKind::kRotate:
    case TokenKind::kScale:
    case TokenKind::kIf:
    case TokenKind::kCamera:
    case TokenKind::kProc:
    case TokenKind::kFor:
    case TokenKind::kFunc:
      return true;
    default:
      return false;
  }
}

}  // namespace

bool IsBlockOpener(TokenKind kind) { return OpensBlock(kind); }
bool IsStatementStart(TokenKind kind) { return StartsStatement(kind); }

Parser::Parser(std::string_view text, Interner& interner, DiagnosticSink& sink,
               const Limits& limits, std::uint32_t base)
    : lexer_(text, interner, sink, limits.max_identifier_length, base),
      interner_(interner),
      sink_(sink),
      limits_(limits),
      text_(text),
      base_(base) {
  previous_end_ = base;
  current_ = lexer_.Next();
  next_ = lexer_.Next();
}

void Parser::Advance() {
  previous_end_ = current_.span.end;
  current_ = next_;
  next_ = lexer_.Next();
  // The lexer has reported a malformed token already: stay quiet until resynchronised.
  if (current_.kind == TokenKind::kError) panic_ = true;
}

bool Parser::Match(TokenKind kind) {
  if (!Check(kind)) return false;
  Advance();
  return true;
}

bool Parser::Expect(TokenKind kind, const char* context) {
  if (Match(kind)) return true;
  ErrorExpected(TokenKindSpelling(kind), context);
  return false;
}

bool Parser::AtLineStart() const {
  for (std::uint32_t i = current_.span.begin; i > previous_end_; --i) {
    if (CharAt(i - 1) == '\n') return true;
  }
  return previous_end_ == base_;
}

Diagnostic* Parser::ErrorAt(DiagnosticKind kind, Span span, std::string message) {
  if (panic_ || abandoned_) return nullptr;
  panic_ = true;
  return &sink_.Error(kind, span, std::move(message));
}

std::string Parser::Describe(const Token& token) const {
  switch (token.kind) {
    case TokenKind::kIdentifier:
      return "identifier '" + std::string(interner_.Name(token.symbol)) + "'";
    case TokenKind::kInteger:
    case TokenKind::kFloat: {
      const std::string_view text = TextOf(token.span);
      return "number '" + std::string(text.substr(0, 40)) + "'";
    }
    case TokenKind::kString:
      return "string \"" + std::string(interner_.Name(token.symbol).substr(0, 40)) + "\"";
    default:
      return std::string(TokenKindSpelling(token.kind));
  }
}

Diagnostic* Parser::ErrorExpected(std::string_view what, const char* context) {
  std::string message = "expected " + std::string(what);
  if (context && *context) message += std::string(" ") + context;
  message += ", found " + Describe(current_);
  return ErrorAt(DiagnosticKind::ExpectedToken, current_.span, std::move(message));
}

void Parser::UnclosedBlock(Span opener, std::string_view name) {
  if (panic_) return;
  const int line = LineOf(opener.begin);
  // At the end of the file, point just past the last token rather than at trailing blank lines.
  const Span at = Check(TokenKind::kEof) ? Span{previous_end_, previous_end_} : current_.span;
  Diagnostic* error = ErrorAt(DiagnosticKind::UnclosedBlock, at,
                              "expected 'end' to close '" + std::string(name) + "' from line " +
                                  std::to_string(line) + ", found " + Describe(current_));
  if (error) error->notes.push_back({opener, "'" + std::string(name) + "' opened here"});
}

int Parser::LineOf(std::uint32_t offset) const {
  // Only error paths count lines, so a plain scan is fine.
  int line = 1;
  for (std::uint32_t i = base_; i < offset; ++i) line += CharAt(i) == '\n';
  return line;
}

std::uint32_t Parser::LineIndent(std::uint32_t offset) const {
  std::uint32_t start = offset;
  while (start > base_ && CharAt(start - 1) != '\n') --start;
  std::uint32_t end = start;
  while (end < offset && (CharAt(end) == ' ' || CharAt(end) == '\t')) ++end;
  return end - start;
}

bool Parser::Respell(std::initializer_list<TokenKind> candidates) {
  if (!Check(TokenKind::kIdentifier)) return false;
  std::vector<std::string_view> words;
  for (TokenKind kind : candidates) {
    const std::string_view quoted = TokenKindSpelling(kind);
    words.push_back(quoted.substr(1, quoted.size() - 2));
  }
  const std::string_view name = interner_.Name(current_.symbol);
  const std::string_view close = ClosestName(name, words);
  if (close.empty()) return false;
  if (!panic_ && !abandoned_) {
    sink_.Error(
        DiagnosticKind::UnknownKeyword, current_.span,
        "unknown keyword '" + std::string(name) + "'; did you mean '" + std::string(close) + "'?");
  }
  current_.kind = KeywordKind(close);
  return true;
}

void Parser::RespellStatementKeyword(bool in_block, bool allow_else) {
  // A name followed by '(' is a call, by '=' an assignment: those are not misspelt keywords.
  if (!Check(TokenKind::kIdentifier) || next_.kind == TokenKind::kLeftParen ||
      next_.kind == TokenKind::kAssign) {
    return;
  }
  if (Respell({TokenKind::kLet, TokenKind::kPut, TokenKind::kIf, TokenKind::kProc,
               TokenKind::kAmbient, TokenKind::kCamera, TokenKind::kFor, TokenKind::kFunc,
               TokenKind::kReturn, TokenKind::kInclude})) {
    return;
  }
  if (in_block &&
      (allow_else ? Respell({TokenKind::kEnd, TokenKind::kElse}) : Respell({TokenKind::kEnd}))) {
    return;
  }
}

bool Parser::LooksLikeMisspeltBlock() const {
  // An expression's name followed on the same line by a name or a block keyword is never
  // valid, except a property value followed by the next property of the open block.
  if (next_.kind == TokenKind::kLeftParen || next_.span.begin == next_.span.end) return false;
  for (std::uint32_t i = current_.span.end; i < next_.span.begin; ++i) {
    if (CharAt(i) == '\n' || CharAt(i) == '#') return false;
  }
  if (next_.kind == TokenKind::kIdentifier) {
    for (std::size_t i = open_blocks_.size(); i-- > 0;) {
      if (open_blocks_[i].object < 0) continue;
      return !FindProperty(static_cast<ObjectKind>(open_blocks_[i].object), next_.symbol);
    }
    return true;
  }
  return OpensBlock(next_.kind) && next_.kind != TokenKind::kIf && next_.kind != TokenKind::kProc;
}

void Parser::OpenBlockAt(Span opener, std::string_view name, int object) {
  // The indentation is worked out only when an 'end' starting a line needs it.
  open_blocks_.push_back({opener, name, kUnknownIndent, object});
}

std::uint32_t Parser::IndentOf(OpenBlock& block) const {
  if (block.indent == kUnknownIndent) block.indent = LineIndent(block.opener.begin);
  return block.indent;
}

bool Parser::EndLinesUpWithEnclosingBlock() {
  const std::size_t self = open_blocks_.size() - 1;
  if (closing_for_ != kNoBlock) {
    if (closing_for_ < self) return true;
    closing_for_ = kNoBlock;  // this block is the one it closes
    return false;
  }
  if (!(Check(TokenKind::kEnd) || Check(TokenKind::kElse)) || !AtLineStart()) return false;
  const std::uint32_t indent = LineIndent(current_.span.begin);
  OpenBlock& inner = open_blocks_[self];
  if (indent >= IndentOf(inner)) return false;
  for (std::size_t i = self; i-- > 0;) {
    OpenBlock& outer = open_blocks_[i];
    const std::uint32_t outer_indent = IndentOf(outer);
    if (outer_indent < indent) return false;
    if (outer_indent != indent || (Check(TokenKind::kElse) && outer.name != "if")) continue;
    const std::string word(Check(TokenKind::kEnd) ? "end" : "else");
    Diagnostic* error =
        ErrorAt(DiagnosticKind::UnclosedBlock, current_.span,
                "expected 'end' to close '" + std::string(inner.name) + "' from line " +
                    std::to_string(LineOf(inner.opener.begin)) + " before this '" + word +
                    "', which lines up with '" + std::string(outer.name) + "' from line " +
                    std::to_string(LineOf(outer.opener.begin)));
    if (error) {
      error->notes.push_back(
          {inner.opener, "'" + std::string(inner.name) + "' opened here is never closed"});
    }
    closing_for_ = i;
    return true;
  }
  return false;
}

bool Parser::Enter() {
  // The limit, or the stack should a build's frames be larger than reserved for.
  if (++depth_ <= limits_.max_nesting && StackLeft() > 256 * 1024) return true;
  if (!nesting_reported_) {
    nesting_reported_ = true;
    panic_ = false;
    ErrorAt(DiagnosticKind::NestingTooDeep, current_.span,
            "nesting is deeper than the limit of " + std::to_string(limits_.max_nesting) +
                "; the rest of the file is not checked (raise the limit with --max-nesting)");
    // Nothing after this point can be trusted to pair up: skip to the end of the file,
    // without recursing, and report nothing more.
    while (!Check(TokenKind::kEof)) Advance();
    abandoned_ = true;
  }
  panic_ = true;
  return false;
}

// Skips tokens up to a plausible start of the next statement, stepping over whole blocks.
void Parser::Synchronize() {
  if (!panic_) return;
  int blocks = 0;
  while (!Check(TokenKind::kEof)) {
    if (blocks == 0) {
      if (StartsStatement(current_.kind) || Check(TokenKind::kEnd) || Check(TokenKind::kElse))
        break;
      if (Check(TokenKind::kIdentifier) && next_.kind == TokenKind::kLeftParen && AtLineStart())
        break;
    }
    if (OpensBlock(current_.kind)) {
      ++blocks;
    } else if (Check(TokenKind::kEnd)) {
      --blocks;
    }
    Advance();
  }
  panic_ = false;
}

// After an error inside a block that ends with 'end': skips to that 'end' (over nested
// blocks) and consumes it, unless a statement keyword comes first.
void Parser::SkipToEnd() {
  int blocks = 0;
  while (!Check(TokenKind::kEof)) {
    if (blocks == 0 && StartsStatement(current_.kind)) return;
    if (Check(TokenKind::kEnd)) {
      if (blocks == 0) {
        Advance();
        return;
      }
      --blocks;
    } else if (OpensBlock(current_.kind)) {
      ++blocks;
    }
    Advance();
  }
}

template <typename T>
List<T> Parser::PopList(std::vector<T>& stack, std::size_t mark) {
  List<T> list;
  list.size = static_cast<std::uint32_t>(stack.size() - mark);
  list.items = arena_->MakeArray<T>(list.size);
  for (std::uint32_t i = 0; i < list.size; ++i) list.items[i] = stack[mark + i];
  stack.resize(mark);
  return list;
}

bool Parser::Next(TopLevel& item) {
  // Lexing changes the interner, which the thread reading ahead must not be reading then.
  if (ahead_ != nullptr) ahead_->Park();
  item = {};
  while (!Check(TokenKind::kEof)) {
    RespellStatementKeyword(/*in_block=*/false, /*allow_else=*/false);
    if (Check(TokenKind::kProc) || Check(TokenKind::kFunc)) {
      item.procedure = ParseProcedure();
    } else if (Check(TokenKind::kEnd) && stray_openers_ > 0) {
      // The 'end' of what a stray 'else' or 'then' seemed to open: already reported.
      --stray_openers_;
      Advance();
      continue;
    } else if (Check(TokenKind::kEnd) || Check(TokenKind::kElse) || Check(TokenKind::kThen)) {
      // A stray keyword opens nothing: one error, and the statements after it are read as
      // the top-level statements they are.
      const bool is_end = Check(TokenKind::kEnd);
      ErrorAt(DiagnosticKind::ExpectedStatement, current_.span,
              is_end ? Describe(current_) + " has no block to close here"
                     : Describe(current_) + " without a matching 'if'");
      if (!is_end) ++stray_openers_;
      Advance();
      panic_ = false;
      continue;
    } else {
      item.statement = ParseStatement(/*top_level=*/true);
    }
    Synchronize();
    if (item.procedure || item.statement) return true;
  }
  return false;
}

// proc_decl -> "proc" IDENT "(" [ param { "," param } ] ")" { statement } "end"
// param     -> TYPE IDENT
ProcDecl* Parser::ParseProcedure() {
  const Span opener = current_.span;
  const bool is_function = Check(TokenKind::kFunc);
  Advance();
  ProcDecl* proc = arena_->Make<ProcDecl>();
  proc->is_function = is_function;
  proc->name = kNoName;
  proc->name_span = current_.span;
  if (IsReservedWord(current_.kind)) {
    ErrorAt(DiagnosticKind::ReservedWord, current_.span,
            Describe(current_) + " is a reserved word and cannot name a procedure");
    proc->broken = true;
    Advance();
  } else if (!Check(TokenKind::kIdentifier)) {
    ErrorExpected("a procedure name", "after 'proc'");
    proc->broken = true;
  } else {
    proc->name = current_.symbol;
    Advance();
  }
  std::vector<Parameter> parameters;
  reserved_name_ = false;
  if (!proc->broken && !ParseParameters(parameters)) proc->broken = true;
  if (!proc->broken && is_function && !ParseResultType(proc)) proc->broken = true;
  // A function whose result type was never read: its calls have an unknown type, which no use
  // reports again (the header's error is the one message).
  if (proc->broken && is_function && proc->result == Type::kVoid) proc->result = Type::kError;
  // A parameter named by a reserved word cannot be used in the body ('put light' starts a
  // light): checking the body would only report the consequences.
  const bool header_reported = reserved_name_;
  if (proc->broken) {
    // Skip the rest of the header, then read the body all the same: its 'end' closes this
    // procedure, and its statements are not mistaken for top-level ones.
    while (!Check(TokenKind::kEof) && !Check(TokenKind::kRightParen) &&
           !StartsStatement(current_.kind) && !Check(TokenKind::kEnd)) {
      Advance();
    }
    Match(TokenKind::kRightParen);
    panic_ = false;
  }
  proc->parameters = PopList(parameters, 0);
  proc->body = ParseBlockBody(opener, is_function ? "func" : "proc", /*top_level=*/false,
                              /*allow_else=*/false);
  proc->broken = proc->broken || header_reported;
  proc->span = {opener.begin, previous_end_};
  return proc;
}

// Reads the name a 'let' or a parameter introduces; false after reporting a reserved word or
// anything else where the name should be.
bool Parser::ExpectName(const char* what, const char* context, Symbol& name, Span& span) {
  if (IsReservedWord(current_.kind)) {
    // Reported, then read as the name it was meant to be, so that what follows (its '=',
    // its ',') is not mistaken for the start of a block.
    if (!panic_) {
      sink_.Error(DiagnosticKind::ReservedWord, current_.span,
                  Describe(current_) + " is a reserved word and cannot name a " + what);
    }
    name = interner_.Intern(TextOf(current_.span));
    reserved_name_ = true;
    span = current_.span;
    Advance();
    return true;
  }
  if (!Check(TokenKind::kIdentifier)) {
    ErrorExpected(std::string("a ") + what + " name", context);
    return false;
  }
  name = current_.symbol;
  span = current_.span;
  Advance();
  return true;
}

// parameters -> "(" [ TYPE IDENT { "," TYPE IDENT } ] ")"; false after a reported error.
bool Parser::ParseParameters(std::vector<Parameter>& parameters) {
  if (!Expect(TokenKind::kLeftParen, "after the procedure name")) return false;
  if (Match(TokenKind::kRightParen)) return true;
  do {
    Parameter parameter{};
    if (!Check(TokenKind::kIdentifier)) {
      ErrorExpected("a parameter type ('objet', 'flottant', 'entier' or 'booleen')", "");
      return false;
    }
    const Symbol type = current_.symbol;
    parameter.type_span = current_.span;
    Advance();
    if (Check(TokenKind::kComma) || Check(TokenKind::kRightParen)) {
      // A name without a type: report it, and keep the name (of unknown type) so that the
      // body's uses of it say nothing more.
      sink_.Error(DiagnosticKind::ExpectedToken, parameter.type_span,
                  "parameter '" + std::string(interner_.Name(type)) +
                      "' needs a type before its name, e.g. 'flottant " +
                      std::string(interner_.Name(type)) + "'");
      parameter.type = Type::kError;
      parameter.name = type;
      parameter.name_span = parameter.type_span;
      parameters.push_back(parameter);
      continue;
    }
    switch (type) {
      case kSymObjet:
      case kSymObject:
        parameter.type = Type::kObject;
        break;
      case kSymFlottant:
      case kSymFloat:
        parameter.type = Type::kFloat;
        break;
      case kSymEntier:
      case kSymInt:
        parameter.type = Type::kInt;
        break;
      case kSymBooleen:
      case kSymBool:
        parameter.type = Type::kBool;
        break;
      case kSymChaine:
      case kSymString:
        parameter.type = Type::kString;
        break;
      case kSymVecteur:
      case kSymVector:
        parameter.type = Type::kVector;
        break;
      default: {
        std::string message = "unknown type '" + std::string(interner_.Name(type)) + "'";
        std::vector<std::string_view> names;
        for (Symbol s = kFirstType; s < kFirstFunction; ++s) names.push_back(interner_.Name(s));
        const std::string_view close = ClosestName(interner_.Name(type), names);
        message +=
            close.empty()
                ? "; the types are 'objet', 'flottant', 'entier', 'booleen', 'chaine' and 'vecteur'"
                : "; did you mean '" + std::string(close) + "'?";
        // Reported, but parsing goes on: the type is simply unknown.
        sink_.Error(DiagnosticKind::UnknownType, parameter.type_span, std::move(message));
        parameter.type = Type::kError;
      }
    }
    if (!ExpectName("parameter", "after its type", parameter.name, parameter.name_span))
      return false;
    parameters.push_back(parameter);
  } while (Match(TokenKind::kComma));
  return Expect(TokenKind::kRightParen, "after the parameters");
}

// Statements up to the 'end' (or 'else', when allowed) that closes the block opened at
// `opener`; consumes that 'end' but not an 'else'.
List<Stmt*> Parser::ParseBlockBody(Span opener, std::string_view name, bool top_level,
                                   bool allow_else, bool* stopped_at_else) {
  if (stopped_at_else) *stopped_at_else = false;
  const std::size_t mark = statement_stack_.size();
  if (!Enter()) {
    Leave();
    return {};
  }
  OpenBlockAt(opener, name);
  for (;;) {
    RespellStatementKeyword(/*in_block=*/true, allow_else);
    if (BelongsToEnclosingBlock()) break;
    if (Match(TokenKind::kEnd)) break;
    if (allow_else && Check(TokenKind::kElse)) {
      if (stopped_at_else) *stopped_at_else = true;
      break;
    }
    if (Check(TokenKind::kEof) || Check(TokenKind::kProc) || Check(TokenKind::kFunc) ||
        (Check(TokenKind::kElse) && !allow_else)) {
      if (Check(TokenKind::kElse)) {
        ErrorAt(DiagnosticKind::ExpectedStatement, current_.span,
                "'else' without a matching 'if' in this '" + std::string(name) + "'");
        Advance();
        Synchronize();
        continue;
      }
      UnclosedBlock(opener, name);
      break;
    }
    if (Stmt* statement = ParseStatement(top_level)) statement_stack_.push_back(statement);
    Synchronize();
  }
  CloseBlock();
  Leave();
  return PopList(statement_stack_, mark);
}

// statement -> "let" IDENT "=" expr | "put" expr | IDENT "(" args ")"
//            | "if" expr "then" { statement } [ "else" { statement } ] "end"
//            | "ambient" expr { "," expr } | "camera" { property } "end"
Stmt* Parser::ParseStatement(bool top_level) {
  const Span start = current_.span;
  switch (current_.kind) {
    case TokenKind::kFor:
      return ParseFor();
    case TokenKind::kReturn:
      return ParseReturn();
    case TokenKind::kInclude:
      return ParseInclude(top_level);
    case TokenKind::kLet: {
      Advance();
      auto* let = Node<LetStmt>(StmtKind::kLet, start);
      if (!ExpectName("variable", "after 'let'", let->name, let->name_span)) return nullptr;
      if (!Expect(TokenKind::kAssign, "after the variable name")) return nullptr;
      let->value = ParseExpression();
      let->span = {start.begin, previous_end_};
      return let;
    }
    case TokenKind::kPut: {
      Advance();
      auto* put = Node<PutStmt>(StmtKind::kPut, start);
      put->value = ParseExpression();
      put->span = {start.begin, previous_end_};
      return put;
    }
    case TokenKind::kIf: {
      Advance();
      auto* statement = Node<IfStmt>(StmtKind::kIf, start);
      statement->condition = ParseExpression();
      Respell({TokenKind::kThen});
      if (!Expect(TokenKind::kThen, "after the condition of 'if'")) {
        // Read the branches all the same, so that the 'end' closes this 'if': skip what is
        // left of the condition, up to 'then' or the first statement.
        while (!Check(TokenKind::kEof) && !Check(TokenKind::kThen) &&
               !StartsStatement(current_.kind) && !Check(TokenKind::kEnd) &&
               !Check(TokenKind::kElse)) {
          Advance();
        }
        Match(TokenKind::kThen);
        panic_ = false;
        statement->condition = ErrorExpr(statement->condition->span);
      }
      // Branches are not the top level: 'ambient' and 'camera' are not allowed in them.
      bool has_else = false;
      statement->then_branch =
          ParseBlockBody(start, "if", /*top_level=*/false, /*allow_else=*/true, &has_else);
      // Only an 'else' that the then-branch stopped at belongs to this 'if': one after its
      // 'end' is an error for the enclosing block to report.
      if (has_else && Match(TokenKind::kElse)) {
        statement->else_branch =
            ParseBlockBody(start, "if", /*top_level=*/false, /*allow_else=*/false);
      }
      statement->span = {start.begin, previous_end_};
      return statement;
    }
    case TokenKind::kAmbient:
    case TokenKind::kCamera: {
      const bool is_camera = Check(TokenKind::kCamera);
      if (!top_level) {
        sink_.Error(
            DiagnosticKind::MisplacedDefinition, start,
            std::string("'") + (is_camera ? "camera" : "ambient") +
                "' may only appear at the top level of a file, outside procedures and 'if'");
      }
      Stmt* statement;
      if (is_camera) {
        auto* camera = Node<CameraStmt>(StmtKind::kCamera, start);
        camera->block = static_cast<ObjectExpr*>(ParseObject(ObjectKind::kCamera, start));
        if (camera->block->kind != ExprKind::kObject) return nullptr;
        statement = camera;
      } else {
        Advance();
        auto* ambient = Node<AmbientStmt>(StmtKind::kAmbient, start);
        ambient->values = ParseValueList();
        statement = ambient;
      }
      statement->span = {start.begin, previous_end_};
      return top_level ? statement : nullptr;
    }
    case TokenKind::kIdentifier: {
      // 'background r, g, b' is a global statement; the word is not reserved.
      if (current_.symbol == kSymBackground && next_.kind != TokenKind::kLeftParen &&
          next_.kind != TokenKind::kAssign) {
        Advance();
        if (!top_level) {
          sink_.Error(DiagnosticKind::MisplacedDefinition, start,
                      "'background' may only appear at the top level of a file, outside "
                      "procedures and 'if'");
        }
        auto* background = Node<AmbientStmt>(StmtKind::kBackground, start);
        background->values = ParseValueList();
        background->span = {start.begin, previous_end_};
        return top_level ? background : nullptr;
      }
      if (next_.kind == TokenKind::kLeftParen) {
        auto* call = Node<CallStmt>(StmtKind::kCall, start);
        call->call = static_cast<CallExpr*>(ParsePrimary());
        if (call->call->kind != ExprKind::kCall) return nullptr;
        call->span = call->call->span;
        return call;
      }
      const std::string name(interner_.Name(current_.symbol));
      if (next_.kind == TokenKind::kAssign) {
        ErrorAt(DiagnosticKind::ExpectedStatement, current_.span,
                "expected a statement, found '" + name + " ='; a binding is written 'let " + name +
                    " = …'");
      } else {
        ErrorAt(DiagnosticKind::ExpectedStatement, current_.span,
                "expected a statement, found identifier '" + name +
                    "'; to place an object write 'put " + name + "', to call a procedure '" + name +
                    "(…)'");
      }
      return nullptr;
    }
    default:
      if (!panic_ && current_.kind != TokenKind::kError) {
        ErrorAt(DiagnosticKind::ExpectedStatement, current_.span,
                "expected a statement ('let', 'put', 'if', a procedure call…), found " +
                    Describe(current_));
      }
      panic_ = true;
      Advance();
      return nullptr;
  }
}

// A stand-in for an expression that could not be parsed; its kError type silences the checker.
Expr* Parser::ErrorExpr(Span span) { return Node<Expr>(ExprKind::kError, span); }

Expr* Parser::ParseExpression() {
  if (!Enter()) {
    Leave();
    return ErrorExpr(current_.span);
  }
  Expr* expr = ParseBinary(1);
  Leave();
  return expr;
}

// binary -> unary { OP unary }, by precedence climbing; comparisons do not chain.
Expr* Parser::ParseBinary(int min_precedence) {
  Expr* left = ParseUnary();
  BinaryInfo info;
  // Each operator of a chain makes the (left-deep) tree one level deeper, and the checker and
  // the evaluator recurse on it: it counts as a level of nesting until the chain ends.
  std::size_t chain = 0;
  const auto leave_chain = [&] {
    for (; chain > 0; --chain) Leave();
  };
  while (BinaryOf(current_.kind, info) && info.precedence >= min_precedence &&
         !(angle_vector_ > 0 && Check(TokenKind::kGreater))) {
    const Span op_span = current_.span;
    Advance();
    ++chain;
    if (!Enter()) {
      leave_chain();
      return ErrorExpr(op_span);
    }
    Expr* right = ParseBinary(info.precedence + 1);
    auto* binary = Node<BinaryExpr>(ExprKind::kBinary, Join(left->span, right->span));
    binary->op = info.op;
    binary->op_span = op_span;
    binary->left = left;
    binary->right = right;
    left = binary;
    if (info.precedence == 3 && BinaryOf(current_.kind, info) && info.precedence == 3) {
      if (!panic_) {
        sink_.Error(DiagnosticKind::ExpectedToken, current_.span,
                    "comparisons do not chain: write 'a < b and b < c'");
      }
      // Read the rest of the chain, and stand an error node for all of it.
      while (BinaryOf(current_.kind, info) && info.precedence == 3) {
        Advance();
        ParseBinary(4);
      }
      left = ErrorExpr({left->span.begin, previous_end_});
    }
  }
  leave_chain();
  return left;
}

// unary -> ( "-" | "not" | "!" ) unary | primary
Expr* Parser::ParseUnary() {
  if (Check(TokenKind::kMinus) || Check(TokenKind::kNot) || Check(TokenKind::kBang)) {
    const Span op_span = current_.span;
    const Operator op = Check(TokenKind::kMinus) ? Operator::kNegate : Operator::kNot;
    Advance();
    if (!Enter()) {
      Leave();
      return ErrorExpr(op_span);
    }
    Expr* operand = ParseUnary();
    Leave();
    auto* unary = Node<UnaryExpr>(ExprKind::kUnary, Join(op_span, operand->span));
    unary->op = op;
    unary->op_span = op_span;
    unary->operand = operand;
    return unary;
  }
  return ParsePostfix(ParsePrimary());
}

// primary -> INTEGER | FLOAT | "true" | "false" | "pi" | IDENT [ "(" args ")" ] | "(" expr ")"
//          | object | transform
Expr* Parser::ParsePrimary() {
  const Token token = current_;
  switch (token.kind) {
    case TokenKind::kInteger: {
      Advance();
      auto* literal = Node<IntegerExpr>(ExprKind::kInteger, token.span);
      literal->value = token.integer;
      return literal;
    }
    case TokenKind::kFloat: {
      Advance();
      auto* literal = Node<FloatExpr>(ExprKind::kFloat, token.span);
      literal->value = token.number;
      return literal;
    }
    case TokenKind::kTrue:
    case TokenKind::kFalse: {
      Advance();
      auto* literal = Node<BoolExpr>(ExprKind::kBool, token.span);
      literal->value = token.kind == TokenKind::kTrue;
      return literal;
    }
    case TokenKind::kPi:
      Advance();
      return Node<Expr>(ExprKind::kPi, token.span);
    case TokenKind::kString: {
      Advance();
      auto* literal = Node<StringExpr>(ExprKind::kString, token.span);
      literal->value = token.symbol;
      return literal;
    }
    case TokenKind::kLeftBracket:
      return ParseVector();
    case TokenKind::kIdentifier: {
      if (LooksLikeMisspeltBlock() &&
          Respell({TokenKind::kSphere, TokenKind::kPlane, TokenKind::kBox, TokenKind::kLight,
                   TokenKind::kTranslate, TokenKind::kRotate, TokenKind::kScale,
                   TokenKind::kCylinder, TokenKind::kCone, TokenKind::kDisc, TokenKind::kTorus,
                   TokenKind::kTriangle, TokenKind::kUnion, TokenKind::kIntersection,
                   TokenKind::kDifference, TokenKind::kMesh})) {
        return ParsePrimary();
      }
      Advance();
      if (Check(TokenKind::kLeftParen)) {
        auto* call = Node<CallExpr>(ExprKind::kCall, token.span);
        call->name = token.symbol;
        call->name_span = token.span;
        call->arguments = ParseArguments();
        call->broken = panic_;
        call->span = {token.span.begin, previous_end_};
        return call;
      }
      auto* name = Node<NameExpr>(ExprKind::kName, token.span);
      name->name = token.symbol;
      return name;
    }
    case TokenKind::kLeftParen: {
      Advance();
      Expr* inner = ParseExpression();
      if (!Check(TokenKind::kRightParen)) {
        if (Diagnostic* error = ErrorExpected("')'", "")) {
          error->notes.push_back({token.span, "to match this '('"});
        }
        return inner;
      }
      Advance();
      return inner;
    }
    case TokenKind::kSphere:
      return ParseObject(ObjectKind::kSphere, token.span);
    case TokenKind::kPlane:
      return ParseObject(ObjectKind::kPlane, token.span);
    case TokenKind::kBox:
      return ParseObject(ObjectKind::kBox, token.span);
    case TokenKind::kLight:
      return ParseObject(ObjectKind::kLight, token.span);
    case TokenKind::kCylinder:
      return ParseObject(ObjectKind::kCylinder, token.span);
    case TokenKind::kCone:
      return ParseObject(ObjectKind::kCone, token.span);
    case TokenKind::kDisc:
      return ParseObject(ObjectKind::kDisc, token.span);
    case TokenKind::kTorus:
      return ParseObject(ObjectKind::kTorus, token.span);
    case TokenKind::kTriangle:
      return ParseObject(ObjectKind::kTriangle, token.span);
    case TokenKind::kMesh:
      return ParseObject(ObjectKind::kMesh, token.span);
    case TokenKind::kUnion:
      return ParseCsg(shapes::CsgOperation::kUnion);
    case TokenKind::kIntersection:
      return ParseCsg(shapes::CsgOperation::kIntersection);
    case TokenKind::kDifference:
      return ParseCsg(shapes::CsgOperation::kDifference);
    case TokenKind::kTranslate:
      return ParseTransform(TransformKind::kTranslate);
    case TokenKind::kRotate:
      return ParseTransform(TransformKind::kRotate);
    case TokenKind::kScale:
      return ParseTransform(TransformKind::kScale);
    default:
      if (token.kind != TokenKind::kError) {
        ErrorAt(DiagnosticKind::ExpectedExpression, token.span,
                "expected an expression, found " + Describe(token));
      }
      panic_ = true;
      return ErrorExpr(token.span);
  }
}

// args -> "(" [ expr { "," expr } ] ")"
List<Expr*> Parser::ParseArguments() {
  const Span open = current_.span;
  Advance();
  const std::size_t mark = expression_stack_.size();
  if (!Check(TokenKind::kRightParen)) {
    do {
      Expr* argument = ParseExpression();
      expression_stack_.push_back(argument);
      if (panic_) return PopList(expression_stack_, mark);
    } while (Match(TokenKind::kComma));
  }
  if (!Check(TokenKind::kRightParen)) {
    if (Diagnostic* error = ErrorExpected("',' or ')'", "in the arguments")) {
      error->notes.push_back({open, "to match this '('"});
    }
    return PopList(expression_stack_, mark);
  }
  Advance();
  return PopList(expression_stack_, mark);
}

// values -> expr { "," expr }
List<Expr*> Parser::ParseValueList() {
  const std::size_t mark = expression_stack_.size();
  const bool angled = Check(TokenKind::kLess);
  if (angled) {
    // POV-Ray's '<x, y, z>': said once, then read as the plain values it stands for.
    const Span open = current_.span;
    Advance();
    if (!panic_) {
      sink_.Error(DiagnosticKind::ForeignSyntax, open,
                  "values are written 'x, y, z', without '<' and '>'");
    }
    ++angle_vector_;
  }
  do {
    expression_stack_.push_back(ParseValue());
  } while (!panic_ && Match(TokenKind::kComma));
  if (angled) {
    --angle_vector_;
    Match(TokenKind::kGreater);
  }
  return PopList(expression_stack_, mark);
}

Expr* Parser::ParseValue() {
  const bool number = Check(TokenKind::kInteger) || Check(TokenKind::kFloat);
  // No operator can follow: a ',', the block's 'end' or the next property's name.
  const TokenKind after = next_.kind;
  if (number &&
      (after == TokenKind::kComma || after == TokenKind::kEnd || after == TokenKind::kIdentifier)) {
    return ParsePrimary();
  }
  return ParseExpression();
}

// object   -> ( "sphere" | "plane" | "box" | "light" | "camera" ) { property } "end"
// property -> IDENT expr { "," expr }
Expr* Parser::ParseObject(ObjectKind kind, Span opener) {
  Advance();  // the keyword
  auto* object = Node<ObjectExpr>(ExprKind::kObject, opener);
  object->object = kind;
  object->keyword_span = opener;
  object->closed = false;
  object->has_unknown_property = false;
  if (!Enter()) {
    Leave();
    return ErrorExpr(opener);
  }
  OpenBlockAt(opener, ObjectKindName(kind), static_cast<int>(kind));
  const std::size_t mark = property_stack_.size();
  for (;;) {
    if (BelongsToEnclosingBlock()) break;
    if (Match(TokenKind::kEnd)) {
      object->closed = true;
      break;
    }
    if (Check(TokenKind::kIdentifier)) {
      const PropertySpec* spec = FindProperty(kind, current_.symbol);
      // A name followed by '(' or '=' starts a statement, not a property: the block was left
      // open.
      if (!spec && (next_.kind == TokenKind::kLeftParen || next_.kind == TokenKind::kAssign)) {
        UnclosedBlock(opener, ObjectKindName(kind));
        break;
      }
      if (!spec && !StartsValueOnSameLine() && SuggestProperty(kind, current_.symbol).empty() &&
          Respell({TokenKind::kEnd})) {
        continue;
      }
      ParseProperty(kind, spec, *object);
      continue;
    }
    if (Check(TokenKind::kEof) || StartsStatement(current_.kind) || Check(TokenKind::kElse)) {
      UnclosedBlock(opener, ObjectKindName(kind));
      break;
    }
    ErrorExpected("a property of '" + std::string(ObjectKindName(kind)) + "' or 'end'", "");
    Advance();
    while (!Check(TokenKind::kEof) && !Check(TokenKind::kEnd) && !StartsStatement(current_.kind) &&
           !(Check(TokenKind::kIdentifier) && FindProperty(kind, current_.symbol))) {
      Advance();
    }
    panic_ = false;
  }
  CloseBlock();
  Leave();
  object->properties = PopList(property_stack_, mark);
  object->span = {opener.begin, previous_end_};
  return object;
}

bool Parser::StartsValueOnSameLine() const {
  for (std::uint32_t i = current_.span.end; i < next_.span.begin; ++i) {
    if (CharAt(i) == '\n' || CharAt(i) == '#') return false;
  }
  switch (next_.kind) {
    case TokenKind::kInteger:
    case TokenKind::kFloat:
    case TokenKind::kIdentifier:
    case TokenKind::kLeftParen:
    case TokenKind::kMinus:
    case TokenKind::kNot:
    case TokenKind::kBang:
    case TokenKind::kTrue:
    case TokenKind::kFalse:
    case TokenKind::kPi:
    case TokenKind::kLess:
      return true;
    default:
      return OpensBlock(next_.kind) && !StartsStatement(next_.kind);
  }
}

std::string Parser::SuggestProperty(ObjectKind kind, Symbol name) const {
  // Names other renderers use, and what Lancer calls them (when this block has that property).
  static constexpr std::pair<std::string_view, std::string_view> kAliases[] = {
      {"location", "position"},  {"sky", "up"},        {"diffuse", "kd"}, {"specular", "ks"},
      {"reflection", "reflect"}, {"pigment", "color"}, {"rgb", "color"},  {"size", "length"},
  };
  const std::string_view spelled = interner_.Name(name);
  std::vector<std::string_view> names;
  for (const PropertySpec& spec : PropertiesOf(kind)) names.push_back(interner_.Name(spec.name));
  for (const auto& [alias, ours] : kAliases) {
    if (alias == spelled && std::find(names.begin(), names.end(), ours) != names.end()) {
      return "; Lancer calls it '" + std::string(ours) + "'";
    }
  }
  const std::string_view close = ClosestName(spelled, names);
  return close.empty() ? "" : "; did you mean '" + std::string(close) + "'?";
}

void Parser::ReportUnknownProperty(ObjectKind kind, Symbol name, Span span, ObjectExpr& object) {
  std::string message = "unknown property '" + std::string(interner_.Name(name)) + "' in '" +
                        ObjectKindName(kind) + "'";
  const std::string suggestion = SuggestProperty(kind, name);
  if (!suggestion.empty()) {
    message += suggestion;
  } else {
    message += "; it takes";
    const std::span<const PropertySpec> specs = PropertiesOf(kind);
    for (std::size_t i = 0; i < specs.size(); ++i) {
      message += (i == 0 ? " '" : (i + 1 == specs.size() ? "' and '" : "', '"));
      message += interner_.Name(specs[i].name);
    }
    message += "'";
  }
  sink_.Error(DiagnosticKind::UnknownProperty, span, std::move(message));
  object.has_unknown_property = true;
}

// One `name values` line of a block at `object`; an unknown name is reported and its values
// read all the same, so that the next property is checked too.
void Parser::ParseProperty(ObjectKind kind, const PropertySpec* spec, ObjectExpr& object) {
  Property property{current_.symbol, current_.span, {}, false};
  const bool known = spec != nullptr;
  if (!known && !panic_) ReportUnknownProperty(kind, property.name, property.name_span, object);
  Advance();
  // A flag ('fresnel') takes no value: what follows is the next property.
  if (known && spec->max_values == 0) {
    property_stack_.push_back(property);
    return;
  }
  // Every property takes a value, so what follows its name is one, even a name that
  // spells a property ('radius radius' with a variable called radius).
  if (Check(TokenKind::kEnd) || Check(TokenKind::kEof) || StartsStatement(current_.kind)) {
    if (known) {
      ErrorAt(DiagnosticKind::ExpectedExpression, current_.span,
              "expected a value for '" + std::string(interner_.Name(property.name)) + "', found " +
                  Describe(current_));
    }
    property.broken = true;
  } else {
    property.values = ParseValueList();
    property.broken = panic_;
  }
  if (known) property_stack_.push_back(property);
  if (panic_) {
    // Recover inside the block: skip to its next property or its 'end'.
    int blocks = 0;
    while (!Check(TokenKind::kEof)) {
      if (blocks == 0 && (Check(TokenKind::kEnd) || StartsStatement(current_.kind) ||
                          (Check(TokenKind::kIdentifier) && FindProperty(kind, current_.symbol)))) {
        break;
      }
      if (OpensBlock(current_.kind)) ++blocks;
      if (Check(TokenKind::kEnd)) --blocks;
      Advance();
    }
    panic_ = false;
  }
}

// transform -> ( "translate" | "rotate" | "scale" ) expr "by" expr { "," expr } "end"
Expr* Parser::ParseTransform(TransformKind kind) {
  const Span opener = current_.span;
  const char* name = kind == TransformKind::kTranslate ? "translate"
                     : kind == TransformKind::kRotate  ? "rotate"
                                                       : "scale";
  Advance();
  auto* transform = Node<TransformExpr>(ExprKind::kTransform, opener);
  transform->transform = kind;
  transform->keyword_span = opener;
  if (!Enter()) {
    Leave();
    return ErrorExpr(opener);
  }
  OpenBlockAt(opener, name);
  transform->target = ParseExpression();
  if (!panic_) {
    Respell({TokenKind::kBy});
    if (Match(TokenKind::kBy)) {
      transform->by = ParseValueList();
      if (!panic_ && !BelongsToEnclosingBlock() && !Match(TokenKind::kEnd)) {
        UnclosedBlock(opener, name);
      }
    } else {
      ErrorExpected("'by'", (std::string("after the object of '") + name + "'").c_str());
    }
  }
  CloseBlock();
  if (panic_) {
    // The error is reported; this block's own 'end' must not look like a stray one (unless
    // indentation gave that 'end' to an enclosing block).
    if (closing_for_ == kNoBlock) SkipToEnd();
    panic_ = false;
    transform->type = Type::kError;
    Leave();
    transform->span = {opener.begin, previous_end_};
    return ErrorExpr(transform->span);
  }
  Leave();
  transform->span = {opener.begin, previous_end_};
  return transform;
}

// csg -> ( "union" | "intersection" | "difference" ) expr { "," expr } "end"
Expr* Parser::ParseCsg(shapes::CsgOperation operation) {
  const Span opener = current_.span;
  const char* name = operation == shapes::CsgOperation::kUnion          ? "union"
                     : operation == shapes::CsgOperation::kIntersection ? "intersection"
                                                                        : "difference";
  Advance();
  auto* csg = Node<CsgExpr>(ExprKind::kCsg, opener);
  csg->operation = operation;
  csg->keyword_span = opener;
  if (!Enter()) {
    Leave();
    return ErrorExpr(opener);
  }
  OpenBlockAt(opener, name);
  const std::size_t mark = expression_stack_.size();
  do {
    Expr* operand = ParseExpression();
    expression_stack_.push_back(operand);
  } while (!panic_ && Match(TokenKind::kComma));
  csg->operands = PopList(expression_stack_, mark);
  if (!panic_ && !BelongsToEnclosingBlock() && !Match(TokenKind::kEnd)) {
    UnclosedBlock(opener, name);
  }
  CloseBlock();
  Leave();
  csg->span = {opener.begin, previous_end_};
  if (panic_) return ErrorExpr(csg->span);
  return csg;
}

}  // namespace lancer::lang
