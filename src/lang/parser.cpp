#include "lang/parser.h"

#include "base/big_stack.h"
#include "lang/properties.h"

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

Parser::Parser(std::string_view text, Interner& interner, DiagnosticSink& sink,
               const Limits& limits)
    : lexer_(text, interner, sink, limits.max_identifier_length),
      interner_(interner),
      sink_(sink),
      limits_(limits),
      text_(text) {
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
    if (text_[i - 1] == '\n') return true;
  }
  return previous_end_ == 0;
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
      const std::string_view text =
          text_.substr(token.span.begin, token.span.end - token.span.begin);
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
  // Only error paths count lines, so a plain scan is fine.
  int line = 1;
  for (std::uint32_t i = 0; i < opener.begin; ++i) line += text_[i] == '\n';
  // At the end of the file, point just past the last token rather than at trailing blank lines.
  const Span at = Check(TokenKind::kEof) ? Span{previous_end_, previous_end_} : current_.span;
  Diagnostic* error = ErrorAt(DiagnosticKind::UnclosedBlock, at,
                              "expected 'end' to close '" + std::string(name) + "' from line " +
                                  std::to_string(line) + ", found " + Describe(current_));
  if (error) error->notes.push_back({opener, "'" + std::string(name) + "' opened here"});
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
  item = {};
  while (!Check(TokenKind::kEof)) {
    if (Check(TokenKind::kProc) || Check(TokenKind::kFunc)) {
      item.procedure = ParseProcedure();
    } else if (Check(TokenKind::kEnd) || Check(TokenKind::kElse) || Check(TokenKind::kThen)) {
      const Token stray = current_;
      ErrorAt(DiagnosticKind::ExpectedStatement, current_.span,
              Describe(current_) + " has no block to close here");
      Advance();
      panic_ = false;
      // A stray 'else' or 'then' still heads statements up to an 'end': read them as a
      // block (they are checked), so that its 'end' is not a second stray.
      if (stray.kind != TokenKind::kEnd) {
        const bool was_abandoned = abandoned_;
        ParseBlockBody(stray.span, TokenKindSpelling(stray.kind).substr(1, 4), false, false);
        abandoned_ = was_abandoned;
      }
      Synchronize();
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
    name = interner_.Intern(
        text_.substr(current_.span.begin, current_.span.end - current_.span.begin));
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
  for (;;) {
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
  while (BinaryOf(current_.kind, info) && info.precedence >= min_precedence) {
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
  do {
    Expr* value = ParseExpression();
    expression_stack_.push_back(value);
  } while (!panic_ && Match(TokenKind::kComma));
  return PopList(expression_stack_, mark);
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
  const std::size_t mark = property_stack_.size();
  for (;;) {
    if (Match(TokenKind::kEnd)) {
      object->closed = true;
      break;
    }
    if (Check(TokenKind::kIdentifier)) {
      Property property{current_.symbol, current_.span, {}, false};
      const bool known = FindProperty(kind, property.name) != nullptr;
      if (!known && !panic_) {
        std::vector<std::string_view> names;
        for (const PropertySpec& spec : PropertiesOf(kind))
          names.push_back(interner_.Name(spec.name));
        const std::string_view close = ClosestName(interner_.Name(property.name), names);
        std::string message = "unknown property '" + std::string(interner_.Name(property.name)) +
                              "' in '" + ObjectKindName(kind) + "'";
        if (!close.empty()) {
          message += "; did you mean '" + std::string(close) + "'?";
        } else {
          message += "; it takes";
          for (std::size_t i = 0; i < names.size(); ++i) {
            message += (i == 0 ? " '" : (i + 1 == names.size() ? "' and '" : "', '"));
            message += names[i];
          }
          message += "'";
        }
        sink_.Error(DiagnosticKind::UnknownProperty, property.name_span, std::move(message));
        object->has_unknown_property = true;
        // Its values are skipped quietly.
        panic_ = true;
      }
      Advance();
      // Every property takes a value, so what follows its name is one, even a name that
      // spells a property ('radius radius' with a variable called radius).
      if (Check(TokenKind::kEnd) || Check(TokenKind::kEof)) {
        if (known) {
          ErrorAt(DiagnosticKind::ExpectedExpression, current_.span,
                  "expected a value for '" + std::string(interner_.Name(property.name)) +
                      "', found " + Describe(current_));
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
          if (blocks == 0 &&
              (Check(TokenKind::kEnd) || StartsStatement(current_.kind) ||
               (Check(TokenKind::kIdentifier) && FindProperty(kind, current_.symbol)))) {
            break;
          }
          if (OpensBlock(current_.kind)) ++blocks;
          if (Check(TokenKind::kEnd)) --blocks;
          Advance();
        }
        panic_ = false;
      }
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
  Leave();
  object->properties = PopList(property_stack_, mark);
  object->span = {opener.begin, previous_end_};
  return object;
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
  transform->target = ParseExpression();
  if (!panic_) {
    if (Match(TokenKind::kBy)) {
      transform->by = ParseValueList();
      if (!panic_ && !Match(TokenKind::kEnd)) UnclosedBlock(opener, name);
    } else {
      ErrorExpected("'by'", (std::string("after the object of '") + name + "'").c_str());
    }
  }
  if (panic_) {
    // The error is reported; this block's own 'end' must not look like a stray one.
    SkipToEnd();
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

}  // namespace lancer::lang
