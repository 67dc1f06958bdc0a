#include "lang/parser.h"

#include <gtest/gtest.h>

#include <string>

#include "lang/lexer.h"

namespace lancer::lang {
namespace {

// Parses `text` and prints each top-level item as an S-expression, for compact expectations.
class Parsed {
 public:
  explicit Parsed(const std::string& text)
      : text_(text), parser_(text_, interner_, sink_, limits_) {
    parser_.SetArena(&arena_);
    TopLevel item;
    while (parser_.Next(item)) items_.push_back(item);
  }
  std::string Expr(const lang::Expr* e) const {
    switch (e->kind) {
      case ExprKind::kInteger:
        return std::to_string(static_cast<const IntegerExpr*>(e)->value);
      case ExprKind::kFloat:
        return std::to_string(static_cast<const FloatExpr*>(e)->value).substr(0, 4);
      case ExprKind::kBool:
        return static_cast<const BoolExpr*>(e)->value ? "true" : "false";
      case ExprKind::kPi:
        return "pi";
      case ExprKind::kString:
        return "\"" + std::string(interner_.Name(static_cast<const StringExpr*>(e)->value)) + "\"";
      case ExprKind::kName:
        return std::string(interner_.Name(static_cast<const NameExpr*>(e)->name));
      case ExprKind::kUnary: {
        const auto* u = static_cast<const UnaryExpr*>(e);
        return std::string("(") + (u->op == Operator::kNegate ? "-" : "not") + " " +
               Expr(u->operand) + ")";
      }
      case ExprKind::kBinary: {
        const auto* b = static_cast<const BinaryExpr*>(e);
        std::string op = OperatorName(b->op);
        return "(" + op + " " + Expr(b->left) + " " + Expr(b->right) + ")";
      }
      case ExprKind::kCall: {
        const auto* c = static_cast<const CallExpr*>(e);
        std::string out = "(call " + std::string(interner_.Name(c->name));
        for (const lang::Expr* a : c->arguments) out += " " + Expr(a);
        return out + ")";
      }
      case ExprKind::kObject: {
        const auto* o = static_cast<const ObjectExpr*>(e);
        std::string out = "(object";
        for (const Property& p : o->properties) out += " " + std::string(interner_.Name(p.name));
        return out + ")";
      }
      case ExprKind::kTransform: {
        const auto* t = static_cast<const TransformExpr*>(e);
        return "(transform " + Expr(t->target) + " by " + std::to_string(t->by.size) + ")";
      }
      case ExprKind::kVector: {
        const auto* v = static_cast<const VectorExpr*>(e);
        return "[" + Expr(v->components[0]) + " " + Expr(v->components[1]) + " " +
               Expr(v->components[2]) + "]";
      }
      case ExprKind::kComponent: {
        const auto* c = static_cast<const ComponentExpr*>(e);
        return "(." + std::string(1, static_cast<char>('x' + c->index)) + " " + Expr(c->target) +
               ")";
      }
      case ExprKind::kCsg: {
        const auto* c = static_cast<const CsgExpr*>(e);
        static constexpr const char* kNames[] = {"union", "intersection", "difference"};
        std::string out = std::string("(") + kNames[static_cast<int>(c->operation)];
        for (const lang::Expr* operand : c->operands) out += " " + Expr(operand);
        return out + ")";
      }
      case ExprKind::kError:
        return "<error>";
    }
    return "?";
  }
  static std::string OperatorName(Operator op) {
    switch (op) {
      case Operator::kAdd:
        return "+";
      case Operator::kSubtract:
        return "-";
      case Operator::kMultiply:
        return "*";
      case Operator::kDivide:
        return "/";
      case Operator::kLess:
        return "<";
      case Operator::kEqual:
        return "==";
      case Operator::kAnd:
        return "and";
      case Operator::kOr:
        return "or";
      default:
        return "op";
    }
  }
  // The value of the n-th top-level `let`.
  std::string LetValue(std::size_t n) const {
    return Expr(static_cast<const LetStmt*>(items_.at(n).statement)->value);
  }
  const std::vector<TopLevel>& items() const { return items_; }
  const DiagnosticSink& sink() const { return sink_; }

 private:
  std::string text_;
  Interner interner_;
  DiagnosticSink sink_;
  Limits limits_;
  Arena arena_;
  Parser parser_;
  std::vector<TopLevel> items_;
};

TEST(Parser, StatementStartsAreTheWordsThatBeginAStatement) {
  // The editor support (serve/symbols.cpp) finds statement boundaries with this list.
  for (const char* word :
       {"let", "put", "if", "proc", "ambient", "camera", "for", "func", "return", "include"})
    EXPECT_TRUE(IsStatementStart(KeywordKind(word))) << word;
  for (const char* word : {"end", "else", "then", "sphere", "translate", "by", "and", "pi", "x"})
    EXPECT_FALSE(IsStatementStart(KeywordKind(word))) << word;
}

TEST(Parser, PrecedenceFollowsTheTable) {
  const Parsed parsed("let a = 1 + 2 * 3 - 4 let b = not x and y or z let c = -2 * 3 < 4 + 5");
  EXPECT_EQ(parsed.sink().error_count(), 0u);
  EXPECT_EQ(parsed.LetValue(0), "(- (+ 1 (* 2 3)) 4)");
  EXPECT_EQ(parsed.LetValue(1), "(or (and (not x) y) z)");
  EXPECT_EQ(parsed.LetValue(2), "(< (* (- 2) 3) (+ 4 5))");
}

TEST(Parser, AStringIsAPrimary) {
  Parsed parsed("let f = \"wood.png\"\nlet g = \"a\\tb\"");
  EXPECT_EQ(parsed.LetValue(0), "\"wood.png\"");
  EXPECT_EQ(parsed.LetValue(1), "\"a\tb\"");
  EXPECT_TRUE(parsed.sink().empty());
}

TEST(Parser, VectorsAndComponents) {
  Parsed parsed("let v = [1, 2 + 3, -x]\nlet c = -v.y * 2\nlet d = [1, 2, 3].z");
  EXPECT_EQ(parsed.LetValue(0), "[1 (+ 2 3) (- x)]");
  // A component binds tighter than the unary minus.
  EXPECT_EQ(parsed.LetValue(1), "(* (- (.y v)) 2)");
  EXPECT_EQ(parsed.LetValue(2), "(.z [1 2 3])");
  EXPECT_TRUE(parsed.sink().empty());
}

TEST(Parser, AVectorHasThreeComponents) {
  Parsed parsed("let v = [1, 2]\nlet w = [1, 2, 3, 4]\nlet u = v.w");
  ASSERT_EQ(parsed.sink().diagnostics().size(), 3u);
  EXPECT_EQ(parsed.sink().diagnostics()[0].message, "a vector has 3 components, found 2");
  EXPECT_EQ(parsed.sink().diagnostics()[1].message, "a vector has 3 components, found 4");
  EXPECT_EQ(parsed.sink().diagnostics()[2].message,
            "expected 'x', 'y' or 'z' after '.', found identifier 'w'");
}

TEST(Parser, ForLoopsWithAndWithoutStepAndDo) {
  Parsed parsed(
      "for i = 1 to 5 put o end\n"
      "for x = 0 to 1 step 0.25 do put o end\n"
      "for k = 10 to 1 step -1 do end");
  ASSERT_EQ(parsed.items().size(), 3u);
  EXPECT_TRUE(parsed.sink().empty());
  const auto* first = static_cast<const ForStmt*>(parsed.items()[0].statement);
  EXPECT_EQ(first->kind, StmtKind::kFor);
  EXPECT_EQ(parsed.Expr(first->from), "1");
  EXPECT_EQ(parsed.Expr(first->to), "5");
  EXPECT_EQ(first->step, nullptr);
  EXPECT_EQ(first->body.size, 1u);
  const auto* second = static_cast<const ForStmt*>(parsed.items()[1].statement);
  EXPECT_EQ(parsed.Expr(second->step), "0.25");
  const auto* third = static_cast<const ForStmt*>(parsed.items()[2].statement);
  EXPECT_EQ(parsed.Expr(third->step), "(- 1)");
  EXPECT_EQ(third->body.size, 0u);
}

TEST(Parser, ABrokenLoopHeaderStillClosesWithItsEnd) {
  Parsed parsed("for i = 1 until 5 put o end\nput o");
  ASSERT_EQ(parsed.sink().diagnostics().size(), 1u);
  EXPECT_EQ(parsed.sink().diagnostics()[0].message,
            "expected 'to' after the first value of 'for', found identifier 'until'");
  EXPECT_EQ(parsed.items().size(), 2u);
}

TEST(Parser, FunctionsHaveAResultType) {
  Parsed parsed("func sq(flottant x) : flottant\n  return x * x\nend\nlet y = sq(2)");
  ASSERT_EQ(parsed.items().size(), 2u);
  EXPECT_TRUE(parsed.sink().empty());
  const ProcDecl* function = parsed.items()[0].procedure;
  ASSERT_NE(function, nullptr);
  EXPECT_TRUE(function->is_function);
  EXPECT_EQ(function->result, Type::kFloat);
  ASSERT_EQ(function->body.size, 1u);
  EXPECT_EQ(function->body[0]->kind, StmtKind::kReturn);
}

TEST(Parser, IncludeTakesAString) {
  Parsed parsed("include \"colors.scn\"\ninclude colors");
  ASSERT_EQ(parsed.items().size(), 1u);
  EXPECT_EQ(parsed.items()[0].statement->kind, StmtKind::kInclude);
  ASSERT_EQ(parsed.sink().diagnostics().size(), 1u);
  EXPECT_EQ(parsed.sink().diagnostics()[0].message,
            "expected a file name in quotes after 'include', found identifier 'colors'");
}

TEST(Parser, BothSpellingsOfTheLogicalOperators) {
  const Parsed parsed("let a = x && y || !z");
  EXPECT_EQ(parsed.LetValue(0), "(or (and x y) (not z))");
}

TEST(Parser, ANameFollowedByAParenthesisIsACallEvenWithASpace) {
  const Parsed parsed("let a = max (1, sin(pi)) repeat (b, 2)");
  EXPECT_EQ(parsed.LetValue(0), "(call max 1 (call sin pi))");
  ASSERT_EQ(parsed.items().size(), 2u);
  EXPECT_EQ(parsed.items()[1].statement->kind, StmtKind::kCall);
}

TEST(Parser, ObjectsAndTransformsNest) {
  const Parsed parsed(
      "let s = translate rotate sphere radius 1 center 0,0,0 end by 1,2,3 end by 4,5,6 end");
  EXPECT_EQ(parsed.LetValue(0), "(transform (transform (object radius center) by 3) by 3)");
}

TEST(Parser, CsgOperationsTakeObjectExpressionsAndNest) {
  const Parsed parsed(
      "let a = difference cylinder base 0,0,0 apex 0,1,0 radius 1 end, b, "
      "union torus major 1 minor 0.2 end, f(1) end, translate c by 1,0,0 end end "
      "let d = intersection disc radius 1 end end");
  EXPECT_EQ(parsed.LetValue(0),
            "(difference (object base apex radius) b (union (object major minor) (call f 1)) "
            "(transform c by 3))");
  EXPECT_EQ(parsed.LetValue(1), "(intersection (object radius))");
}

TEST(Parser, StatementsNeedNoSeparator) {
  const Parsed parsed("put a put b let c = 1 p(c) if true then put a else put b end");
  EXPECT_EQ(parsed.items().size(), 5u);
  EXPECT_EQ(parsed.sink().error_count(), 0u);
}

TEST(Parser, ProceduresKeepTheirParametersAndBody) {
  const Parsed parsed("proc repeat (objet object, flottant dx, entier n) put object end");
  ASSERT_EQ(parsed.items().size(), 1u);
  const ProcDecl* proc = parsed.items()[0].procedure;
  ASSERT_NE(proc, nullptr);
  ASSERT_EQ(proc->parameters.size, 3u);
  EXPECT_EQ(proc->parameters[0].type, Type::kObject);
  EXPECT_EQ(proc->parameters[1].type, Type::kFloat);
  EXPECT_EQ(proc->parameters[2].type, Type::kInt);
  EXPECT_EQ(proc->body.size, 1u);
}

TEST(Parser, ASyntaxErrorGivesOneMessageAndParsingGoesOn) {
  const Parsed parsed("let a = 1 + + 2 put b let c = ) put d");
  EXPECT_EQ(parsed.sink().error_count(), 2u);
  EXPECT_EQ(parsed.sink().diagnostics()[0].kind, DiagnosticKind::ExpectedExpression);
  // 'put b' and 'put d' survive.
  int puts = 0;
  for (const TopLevel& item : parsed.items())
    puts += item.statement && item.statement->kind == StmtKind::kPut;
  EXPECT_EQ(puts, 2);
}

TEST(Parser, AnUnclosedBlockPointsBackAtItsOpening) {
  const Parsed parsed("put sphere center 0,0,0 radius 1\nput light intensity 1 end");
  ASSERT_EQ(parsed.sink().error_count(), 1u);
  const Diagnostic& d = parsed.sink().diagnostics()[0];
  EXPECT_EQ(d.kind, DiagnosticKind::UnclosedBlock);
  ASSERT_EQ(d.notes.size(), 1u);
  EXPECT_EQ(d.notes[0].span.begin, 4u);  // the 'sphere' keyword
}

TEST(Parser, ReservedWordsCannotBeNames) {
  const Parsed parsed("let sphere = 1");
  ASSERT_EQ(parsed.sink().error_count(), 1u);
  EXPECT_EQ(parsed.sink().diagnostics()[0].kind, DiagnosticKind::ReservedWord);
}

}  // namespace
}  // namespace lancer::lang
