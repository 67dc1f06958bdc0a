#pragma once

#include <deque>
#include <functional>
#include <optional>
#include <unordered_map>
#include <vector>

#include "base/arena.h"
#include "lang/ast.h"
#include "lang/diagnostic.h"
#include "lang/interner.h"
#include "lang/limits.h"

namespace lancer::lang {

// Constants found while checking one top-level item; they live as long as its nodes.
using ConstantPool = std::deque<Value>;

// Static checks before anything runs: resolves every name (lexical scopes), types every
// expression, folds constant expressions and checks their ranges. Calls to procedures that
// are defined further down are checked when the file ends (Finish).
class Checker {
 public:
  Checker(const Interner& interner, DiagnosticSink& sink);

  // Binds a name visible everywhere before the first line, as a constant (the `clock`); a
  // 'let' of the same name shadows it.
  void Predefine(Symbol name, Value value);
  // From here on, each arithmetic expression that can be one is compiled into a program
  // (Expr::program, lang/number_program.h) in `arena`, the arena of the nodes checked next
  // (its programs live and die with them). Null (the default): none is.
  void SetArena(Arena* arena) { arena_ = arena; }
  void CheckProcedure(ProcDecl* procedure, ConstantPool& constants);
  void CheckTopLevel(Stmt* statement, ConstantPool& constants);
  // Resolves calls to procedures defined after them; reports those still unknown.
  void Finish();

  // Runs a call of a user function whose arguments are constants, so that its value is a
  // constant too (functions are pure); set by LoadScene. Without it such calls run later.
  using FunctionEvaluator = std::function<std::optional<Diagnostic>(const CallExpr&, Value&)>;
  void SetFunctionEvaluator(FunctionEvaluator evaluator) { evaluator_ = std::move(evaluator); }
  // Evaluates a block that reads a file (a mesh's 'file', an 'image') and whose values are all
  // constants, so that it is a constant too (a top-level 'let' can then bind it); set by
  // LoadScene. Without it such blocks are evaluated when they run.
  using BlockEvaluator = std::function<std::optional<Diagnostic>(const ObjectExpr&, Value&)>;
  void SetBlockEvaluator(BlockEvaluator evaluator) { block_evaluator_ = std::move(evaluator); }

  // True when the item just checked uses a definition that failed (a 'let' whose value had
  // an error): it must not run, though it has no error of its own.
  bool tainted() const { return tainted_; }

  // --set name=value: replaces the value of each top-level 'let name' (LoadOptions::overrides).
  void SetOverrides(const std::vector<std::pair<std::string, std::string>>& overrides);

  // True once some call waits for a later definition: what follows cannot run yet.
  bool has_forward_calls() const { return !forward_calls_.empty(); }
  // Calls to procedures not yet defined met so far (whether resolved since or not).
  std::size_t forward_calls_seen() const { return forward_calls_seen_; }

 private:
  struct Binding {
    Symbol name;
    Type type;
    Slot slot;
    Span span;
    const Value* constant;  // in constants_, or nullptr
    std::uint32_t depth;    // scope depth that made it
    bool broken = false;    // its value had an error: what uses it cannot run
    bool is_loop_variable = false;
  };
  // A binding whose scope has ended, kept to explain why a later use cannot see it.
  struct GoneBinding {
    Span span;
    Symbol procedure;  // the procedure it was local to, or kNoName
    Span branch_end;   // the 'end' of the 'if' whose branch made it, or empty
  };
  // An unknown name that a later definition may explain (a caller's local, a 'let' below).
  struct UnexplainedName {
    std::size_t diagnostic;  // index in the sink
    Symbol name;
    Symbol procedure;  // where it was used, or kNoName
  };
  struct ProcInfo {
    ProcDecl* decl;
  };
  struct ForwardCall {
    CallExpr* call;
    bool is_statement;
  };

  void CheckBlock(List<Stmt*> statements);
  void CheckStatement(Stmt* statement);
  void CheckCallStatement(CallExpr* call);
  void CheckProcedureArguments(CallExpr* call, ProcDecl& procedure);
  // Checks a call made before its procedure was defined (or reports it unknown).
  void Resolve(const ForwardCall& forward);
  void ReportNoValue(const CallExpr* call);
  Type CheckExpr(Expr* expr);
  // Gives a checked arithmetic node its program (SetArena); returns its type.
  Type Compile(Expr* expr);
  Type CheckName(NameExpr* name);
  Type CheckUnary(UnaryExpr* unary);
  Type CheckBinary(BinaryExpr* binary);
  Type CheckCall(CallExpr* call);
  Type CheckObject(ObjectExpr* object);
  // A kWord property: its one value is a name from its list; sets the value's constant (the
  // word's index). Reports and returns false otherwise.
  bool CheckWord(Property& property);
  Type CheckTransform(TransformExpr* transform);
  Type CheckCsg(CsgExpr* csg);
  // Checks that the values of a property (or, when `property` is ~0, of `what`) are numbers.
  bool CheckNumbers(List<Expr*> values, Symbol property, const char* what = "");
  // Warns about a texture colour written on POV-Ray's 0..1 scale.
  void WarnUnitColour(const double rgb[3], Span span);

  void Bind(Symbol name, Span span, Type type, const Value* constant, Slot& slot,
            bool broken = false);
  void EnterScope() { ++depth_; }
  // `branch_end`: the 'end' of the 'if' whose branch the scope is, or empty.
  void LeaveScope(Span branch_end = {});
  // Adds the note that says why an unknown name is not visible; false when nothing explains it.
  bool ExplainUnknownName(Diagnostic& diagnostic, Symbol name, Symbol used_in);
  const Binding* Lookup(Symbol name) const;
  // "; did you mean 'x'?" among visible variables, or procedures, or (neither) functions.
  std::string Suggest(Symbol name, bool variables, bool procedures);
  const Value* Constant(Value value);

  // The extensions (checker_extensions.cpp).
  void CheckFor(ForStmt* loop);
  // Replaces the value of a top-level 'let' named by --set; reports a value of the wrong type.
  void ApplyOverride(LetStmt* let);
  // Reports the --set names that no top-level 'let' had.
  void ReportUnusedOverrides();
  void CheckReturn(ReturnStmt* statement);
  // Reports a 'let' that rebinds the variable of an enclosing 'for'; true when it did.
  bool RebindsLoopVariable(const LetStmt* let);
  // Reports what a function may not do ('put', calling a procedure); true when it did.
  bool ImpureInFunction(Span span, const char* what);
  void CheckFunctionBody(ProcDecl* function);
  Type CheckFunctionCall(CallExpr* call, ProcDecl& function);
  Type CheckVector(VectorExpr* vector);
  Type CheckComponent(ComponentExpr* component);
  Type CheckVectorBinary(BinaryExpr* binary, Type left, Type right);
  // A property or 'by' given one 'vecteur' for its three numbers: checks it and, when it is a
  // constant, stores its components in `out`. False when `values` is not a single vector.
  bool CheckVectorValues(List<Expr*> values, std::uint32_t wanted, double* out, bool& constant,
                         bool& valid);
  Diagnostic& Report(DiagnosticKind kind, Span span, std::string message);
  // Reports what an evaluation for the checker failed with (a constant call, a block read now).
  void ReportFailure(Diagnostic failure);

  const Interner& interner_;
  DiagnosticSink& sink_;
  ConstantPool* pool_ = nullptr;         // the current item's constants
  Arena* arena_ = nullptr;               // SetArena's
  std::deque<Value> binding_constants_;  // constants of bindings, which outlive their item
  // Visible bindings, innermost last, per name; undo_ records what each scope added.
  std::unordered_map<Symbol, std::vector<Binding>> bindings_;
  std::vector<std::pair<Symbol, std::uint32_t>> undo_;
  std::unordered_map<Symbol, ProcInfo> procedures_;
  std::vector<ForwardCall> forward_calls_;
  std::size_t forward_calls_seen_ = 0;
  std::uint32_t depth_ = 0;
  bool in_procedure_ = false;
  std::uint32_t frame_size_ = 0;
  Symbol procedure_ = kNoName;  // the procedure being checked
  bool tainted_ = false;
  std::unordered_map<Symbol, GoneBinding> gone_;
  std::vector<UnexplainedName> unexplained_;
  Span ambient_span_, camera_span_;
  bool has_ambient_ = false, has_camera_ = false;
  int suggestions_left_ = 100;
  std::uint32_t loop_depth_ = 0;
  ProcDecl* function_ = nullptr;  // the function whose body is being checked
  FunctionEvaluator evaluator_;
  BlockEvaluator block_evaluator_;
  struct Override {
    std::string name, value;
    bool used = false;
  };
  std::vector<Override> overrides_;
  std::vector<std::string_view> top_level_names_;  // of the top-level lets, for suggestions
  // While positive, errors about values (not names or types) are dropped: the expression
  // being checked never runs.
  int quiet_values_ = 0;
  Diagnostic discarded_;
};

}  // namespace lancer::lang
