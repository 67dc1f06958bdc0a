// The grammar added after the seed's: 'for' loops, functions' result types and 'return',
// 'include', vector literals and component access.
#include "lang/parser.h"

namespace lancer::lang {
namespace {

// Where a broken loop header gives up: the first token that surely belongs to the body.
bool EndsHeader(TokenKind kind) {
  switch (kind) {
    case TokenKind::kEof:
    case TokenKind::kEnd:
    case TokenKind::kLet:
    case TokenKind::kPut:
    case TokenKind::kIf:
    case TokenKind::kFor:
    case TokenKind::kReturn:
    case TokenKind::kProc:
    case TokenKind::kFunc:
      return true;
    default:
      return false;
  }
}

}  // namespace

// The type named `name`: false when it names none.
bool TypeFromName(Symbol name, Type& type) {
  switch (name) {
    case kSymObjet:
    case kSymObject:
      type = Type::kObject;
      return true;
    case kSymFlottant:
    case kSymFloat:
      type = Type::kFloat;
      return true;
    case kSymEntier:
    case kSymInt:
      type = Type::kInt;
      return true;
    case kSymBooleen:
    case kSymBool:
      type = Type::kBool;
      return true;
    case kSymChaine:
    case kSymString:
      type = Type::kString;
      return true;
    case kSymVecteur:
    case kSymVector:
      type = Type::kVector;
      return true;
    default:
      return false;
  }
}

// for -> "for" IDENT "=" expr "to" expr [ "step" expr ] [ "do" ] { statement } "end"
Stmt* Parser::ParseFor() {
  const Span start = current_.span;
  Advance();
  auto* loop = Node<ForStmt>(StmtKind::kFor, start);
  loop->variable = kNoName;
  loop->broken = false;
  bool ok = ExpectName("loop variable", "after 'for'", loop->variable, loop->variable_span) &&
            Expect(TokenKind::kAssign, "after the loop variable");
  if (ok) {
    loop->from = ParseExpression();
    ok = !panic_;
    if (ok && !CheckWord(kSymTo)) {
      ErrorExpected("'to'", "after the first value of 'for'");
      ok = false;
    }
  }
  if (ok) {
    Advance();
    loop->to = ParseExpression();
    ok = !panic_;
  }
  if (ok && CheckWord(kSymStep)) {
    Advance();
    loop->step = ParseExpression();
    ok = !panic_;
  }
  if (ok && CheckWord(kSymDo)) Advance();
  if (!ok) {
    // Reported. Read the body all the same, so that its 'end' closes this loop.
    while (!EndsHeader(current_.kind)) Advance();
    panic_ = false;
    loop->broken = true;  // the checker skips the header
  }
  loop->body = ParseBlockBody(start, "for", /*top_level=*/false, /*allow_else=*/false);
  loop->span = {start.begin, previous_end_};
  return loop;
}

// return -> "return" expr
Stmt* Parser::ParseReturn() {
  const Span start = current_.span;
  Advance();
  auto* statement = Node<ReturnStmt>(StmtKind::kReturn, start);
  statement->value = ParseExpression();
  statement->span = {start.begin, previous_end_};
  return statement;
}

// include -> "include" STRING
Stmt* Parser::ParseInclude(bool top_level) {
  const Span start = current_.span;
  Advance();
  if (!Check(TokenKind::kString)) {
    ErrorExpected("a file name in quotes", "after 'include'");
    return nullptr;
  }
  auto* include = Node<IncludeStmt>(StmtKind::kInclude, start);
  include->path = current_.symbol;
  include->path_span = current_.span;
  Advance();
  include->span = {start.begin, previous_end_};
  if (!top_level) {
    sink_.Error(DiagnosticKind::MisplacedDefinition, start,
                "'include' may only appear at the top level of a file, outside procedures, "
                "functions, 'if' and 'for'");
    return nullptr;
  }
  return include;
}

// result -> ":" type
bool Parser::ParseResultType(ProcDecl* function) {
  if (!Expect(TokenKind::kColon, "and a result type after the parameters of a function"))
    return false;
  if (!Check(TokenKind::kIdentifier)) {
    ErrorExpected("a result type ('flottant', 'entier', 'booleen', 'vecteur', …)", "after ':'");
    return false;
  }
  function->result_span = current_.span;
  const Symbol name = current_.symbol;
  Advance();
  if (TypeFromName(name, function->result)) return true;
  std::vector<std::string_view> names;
  for (Symbol s = kFirstType; s < kFirstFunction; ++s) names.push_back(interner_.Name(s));
  const std::string_view close = ClosestName(interner_.Name(name), names);
  sink_.Error(DiagnosticKind::UnknownType, function->result_span,
              "unknown type '" + std::string(interner_.Name(name)) + "'" +
                  (close.empty() ? "; the types are 'objet', 'flottant', 'entier', 'booleen', "
                                   "'chaine' and 'vecteur'"
                                 : "; did you mean '" + std::string(close) + "'?"));
  function->result = Type::kError;
  return true;
}

// vector -> "[" expr "," expr "," expr "]"
Expr* Parser::ParseVector() {
  const Span open = current_.span;
  Advance();
  if (!Enter()) {
    Leave();
    return ErrorExpr(open);
  }
  auto* vector = Node<VectorExpr>(ExprKind::kVector, open);
  std::uint32_t count = 0;
  do {
    if (Check(TokenKind::kRightBracket)) break;
    Expr* component = ParseExpression();
    if (count < 3) vector->components[count] = component;
    ++count;
  } while (!panic_ && Match(TokenKind::kComma));
  Leave();
  if (panic_) return ErrorExpr({open.begin, previous_end_});
  if (!Check(TokenKind::kRightBracket)) {
    if (Diagnostic* error = ErrorExpected("',' or ']'", "in the vector")) {
      error->notes.push_back({open, "to match this '['"});
    }
    return ErrorExpr({open.begin, previous_end_});
  }
  Advance();
  vector->span = {open.begin, previous_end_};
  if (count != 3) {
    sink_.Error(DiagnosticKind::WrongValueCount, vector->span,
                "a vector has 3 components, found " + std::to_string(count));
    return ErrorExpr(vector->span);
  }
  return vector;
}

// postfix -> primary { "." ( "x" | "y" | "z" ) }
Expr* Parser::ParsePostfix(Expr* expr) {
  while (Check(TokenKind::kDot)) {
    Advance();
    const std::string_view name =
        Check(TokenKind::kIdentifier) ? interner_.Name(current_.symbol) : std::string_view();
    if (name != "x" && name != "y" && name != "z") {
      ErrorExpected("'x', 'y' or 'z'", "after '.'");
      return ErrorExpr({expr->span.begin, current_.span.end});
    }
    auto* component = Node<ComponentExpr>(ExprKind::kComponent, expr->span);
    component->target = expr;
    component->index = static_cast<std::uint8_t>(name[0] - 'x');
    component->span = {expr->span.begin, current_.span.end};
    Advance();
    expr = component;
  }
  return expr;
}

}  // namespace lancer::lang
