#include "lang/checker.h"

#include "lang/csg_values.h"
#include "lang/limits.h"
#include "lang/number_program.h"
#include "lang/operations.h"
#include "lang/properties.h"

namespace lancer::lang {
namespace {

std::string Quoted(std::string_view name) { return "'" + std::string(name) + "'"; }

constexpr Symbol kNoSymbol = ~Symbol{0};

}  // namespace

Checker::Checker(const Interner& interner, DiagnosticSink& sink)
    : interner_(interner), sink_(sink) {}

Diagnostic& Checker::Report(DiagnosticKind kind, Span span, std::string message) {
  const bool value_error =
      kind == DiagnosticKind::DivisionByZero || kind == DiagnosticKind::IntegerOverflow ||
      kind == DiagnosticKind::NotFinite || kind == DiagnosticKind::ColourOutOfRange ||
      kind == DiagnosticKind::ValueOutOfRange;
  if (value_error && quiet_values_ > 0) {
    discarded_ = {};
    return discarded_;
  }
  return sink_.Error(kind, span, std::move(message));
}

void Checker::ReportFailure(Diagnostic failure) {
  Diagnostic& reported = Report(failure.kind, failure.span, std::move(failure.message));
  for (Note& note : failure.notes) reported.notes.push_back(std::move(note));
}

const Value* Checker::Constant(Value value) {
  pool_->push_back(std::move(value));
  return &pool_->back();
}

void Checker::Bind(Symbol name, Span span, Type type, const Value* constant, Slot& slot,
                   bool broken) {
  if (in_procedure_ || loop_depth_ > 0) {
    slot = {Slot::Scope::kLocal, frame_size_++};
  } else {
    // Never stored: every top-level value is a constant (see Interpreter::Execute).
    slot = {Slot::Scope::kGlobal, 0};
  }
  if (constant) {
    binding_constants_.push_back(*constant);
    constant = &binding_constants_.back();
  }
  std::vector<Binding>& stack = bindings_[name];
  const Binding binding{name, type, slot, span, constant, depth_, broken};
  if (!stack.empty() && stack.back().depth == depth_) {
    // A new 'let' of a name in the same scope shadows the old one for good.
    stack.back() = binding;
  } else {
    stack.push_back(binding);
    undo_.emplace_back(name, depth_);
  }
}

void Checker::LeaveScope(Span branch_end) {
  while (!undo_.empty() && undo_.back().second == depth_) {
    std::vector<Binding>& stack = bindings_[undo_.back().first];
    gone_[undo_.back().first] = {stack.back().span, procedure_, branch_end};
    stack.pop_back();
    undo_.pop_back();
  }
  --depth_;
}

bool Checker::ExplainUnknownName(Diagnostic& diagnostic, Symbol name, Symbol used_in) {
  const std::string quoted = Quoted(interner_.Name(name));
  if (const Binding* binding = Lookup(name); binding && binding->depth == 0 && used_in != kNoName) {
    diagnostic.notes.push_back(
        {binding->span, quoted + " is defined here, below the procedure: a procedure sees only "
                                 "the top-level 'let's above it"});
    return true;
  }
  const auto it = gone_.find(name);
  if (it == gone_.end()) return false;
  const GoneBinding& gone = it->second;
  if (gone.procedure != kNoName && gone.procedure != used_in) {
    diagnostic.notes.push_back(
        {gone.span,
         quoted + " is a local of procedure " + Quoted(interner_.Name(gone.procedure)) +
             (used_in == kNoName ? ", not visible outside it"
                                 : ": a procedure sees only its parameters, its own 'let's and the "
                                   "top-level 'let's above it, not the variables of its callers")});
    return true;
  }
  if (gone.branch_end.end > gone.branch_end.begin) {
    diagnostic.notes.push_back(
        {gone.span, quoted + " is defined here, inside an 'if' branch: it is visible only "
                             "until the branch ends"});
    diagnostic.notes.push_back({gone.branch_end, "the branch ends here"});
    return true;
  }
  return false;
}

const Checker::Binding* Checker::Lookup(Symbol name) const {
  const auto it = bindings_.find(name);
  if (it == bindings_.end() || it->second.empty()) return nullptr;
  return &it->second.back();
}

std::string Checker::Suggest(Symbol name, bool variables, bool procedures) {
  // Suggestions cost a scan of every name: keep a file with thousands of errors fast.
  if (suggestions_left_ <= 0) return "";
  --suggestions_left_;
  std::vector<std::string_view> names;
  if (variables) {
    for (const auto& [symbol, stack] : bindings_) {
      if (!stack.empty()) names.push_back(interner_.Name(symbol));
    }
  }
  if (procedures) {
    for (const auto& [symbol, info] : procedures_) names.push_back(interner_.Name(symbol));
  } else if (!variables) {
    for (Symbol s = kFirstFunction; s < kEndFunctions; ++s) names.push_back(interner_.Name(s));
  }
  const std::string_view close = ClosestName(interner_.Name(name), names);
  return close.empty() ? "" : "; did you mean '" + std::string(close) + "'?";
}

void Checker::Predefine(Symbol name, Value value) {
  Slot slot;
  const Type type = value.type;
  Bind(name, {0, 0}, type, &value, slot);
}

void Checker::CheckProcedure(ProcDecl* procedure, ConstantPool& constants) {
  pool_ = &constants;
  tainted_ = false;
  if (procedure->name == kNoName) return;
  const std::string_view name = interner_.Name(procedure->name);
  if (IsBuiltinFunction(procedure->name)) {
    Report(DiagnosticKind::BuiltinRedefined, procedure->name_span,
           Quoted(name) + " is a built-in function and cannot be redefined");
  } else if (auto it = procedures_.find(procedure->name); it != procedures_.end()) {
    Report(DiagnosticKind::DuplicateProcedure, procedure->name_span,
           "procedure " + Quoted(name) + " is defined twice")
        .notes.push_back({it->second.decl->name_span, "first defined here"});
  } else {
    procedures_.emplace(procedure->name, ProcInfo{procedure});
    // Calls made before this definition can be checked now, and what waited on them need
    // not wait for the end of the file.
    std::erase_if(forward_calls_, [&](const ForwardCall& forward) {
      if (forward.call->name != procedure->name) return false;
      Resolve(forward);
      return true;
    });
  }
  // A broken header was reported; checking the body against it would only add noise.
  if (procedure->broken) return;
  in_procedure_ = true;
  procedure_ = procedure->name;
  frame_size_ = 0;
  EnterScope();
  for (std::uint32_t i = 0; i < procedure->parameters.size; ++i) {
    Parameter& parameter = procedure->parameters[i];
    for (std::uint32_t j = 0; j < i; ++j) {
      if (procedure->parameters[j].name == parameter.name) {
        Report(DiagnosticKind::DuplicateParameter, parameter.name_span,
               "parameter " + Quoted(interner_.Name(parameter.name)) + " appears twice in " +
                   Quoted(name));
        break;
      }
    }
    Slot slot;
    Bind(parameter.name, parameter.name_span, parameter.type, nullptr, slot);
  }
  // Parameters live in their own scope so that a 'let' in the body may shadow one.
  EnterScope();
  if (procedure->is_function) {
    CheckFunctionBody(procedure);
  } else {
    CheckBlock(procedure->body);
  }
  LeaveScope();
  LeaveScope();
  procedure->frame_size = frame_size_;
  procedure->checked = true;
  in_procedure_ = false;
  procedure_ = kNoName;
}

void Checker::CheckTopLevel(Stmt* statement, ConstantPool& constants) {
  pool_ = &constants;
  tainted_ = false;
  if (statement->kind == StmtKind::kAmbient || statement->kind == StmtKind::kCamera) {
    const bool camera = statement->kind == StmtKind::kCamera;
    Span& first = camera ? camera_span_ : ambient_span_;
    bool& seen = camera ? has_camera_ : has_ambient_;
    if (seen) {
      Report(DiagnosticKind::DuplicateGlobal,
             {statement->span.begin, statement->span.begin + (camera ? 6u : 7u)},
             std::string("the ") + (camera ? "camera" : "ambient light") + " is set twice")
          .notes.push_back({first, "first set here"});
    }
    seen = true;
    first = {statement->span.begin, statement->span.begin + (camera ? 6u : 7u)};
  }
  frame_size_ = 0;  // slots of the loops of this statement
  CheckStatement(statement);
}

void Checker::CheckBlock(List<Stmt*> statements) {
  for (Stmt* statement : statements) CheckStatement(statement);
}

void Checker::CheckStatement(Stmt* statement) {
  switch (statement->kind) {
    case StmtKind::kLet: {
      auto* let = static_cast<LetStmt*>(statement);
      const std::size_t errors = sink_.error_count();
      const bool was_tainted = tainted_;
      tainted_ = false;
      const Type type = CheckExpr(let->value);
      RebindsLoopVariable(let);
      if (depth_ == 0 && !in_procedure_ && loop_depth_ == 0) ApplyOverride(let);
      // A top-level value is a constant: without one (an error in it), it cannot be used.
      const bool broken = sink_.error_count() != errors || tainted_ || type == Type::kError ||
                          (!in_procedure_ && loop_depth_ == 0 && !let->value->constant);
      tainted_ = tainted_ || was_tainted;
      Bind(let->name, let->name_span, type, let->value->constant, let->slot, broken);
      return;
    }
    case StmtKind::kPut: {
      auto* put = static_cast<PutStmt*>(statement);
      ImpureInFunction(put->span, "'put'");
      const Type type = CheckExpr(put->value);
      if (type != Type::kObject && type != Type::kError) {
        Report(DiagnosticKind::ObjectExpected, put->value->span,
               std::string("'put' needs an object, found '") + TypeName(type) + "'");
      }
      return;
    }
    case StmtKind::kCall:
      CheckCallStatement(static_cast<CallStmt*>(statement)->call);
      return;
    case StmtKind::kIf: {
      auto* branch = static_cast<IfStmt*>(statement);
      const Type type = CheckExpr(branch->condition);
      if (type != Type::kBool && type != Type::kError) {
        Report(DiagnosticKind::ConditionType, branch->condition->span,
               std::string("the condition of 'if' must be a 'booleen', found '") + TypeName(type) +
                   "'");
      }
      const Span end = {branch->span.end >= 3 ? branch->span.end - 3 : branch->span.end,
                        branch->span.end};
      EnterScope();
      CheckBlock(branch->then_branch);
      LeaveScope(end);
      EnterScope();
      CheckBlock(branch->else_branch);
      LeaveScope(end);
      return;
    }
    case StmtKind::kAmbient: {
      auto* ambient = static_cast<AmbientStmt*>(statement);
      if (ambient->values.size != 1 && ambient->values.size != 3) {
        Report(DiagnosticKind::WrongValueCount, ambient->span,
               "'ambient' takes 1 value (white) or 3 (r, g, b), found " +
                   std::to_string(ambient->values.size));
      }
      if (CheckNumbers(ambient->values, kNoSymbol, "'ambient'")) {
        for (Expr* value : ambient->values) {
          if (!value->constant) continue;
          if (auto error = CheckAmbientValue(value->constant->AsNumber())) {
            Report(error->kind, value->span, error->message);
          }
        }
      }
      return;
    }
    case StmtKind::kCamera:
      CheckObject(static_cast<CameraStmt*>(statement)->block);
      return;
    case StmtKind::kFor:
      CheckFor(static_cast<ForStmt*>(statement));
      return;
    case StmtKind::kReturn:
      CheckReturn(static_cast<ReturnStmt*>(statement));
      return;
    case StmtKind::kInclude:
      return;  // LoadScene reads the file
    case StmtKind::kBackground: {
      auto* background = static_cast<AmbientStmt*>(statement);
      if (background->values.size != 3) {
        Report(DiagnosticKind::WrongValueCount, background->span,
               "'background' takes 3 values (r, g, b), found " +
                   std::to_string(background->values.size));
      }
      if (CheckNumbers(background->values, kNoSymbol, "'background'")) {
        for (Expr* value : background->values) {
          if (!value->constant) continue;
          if (auto error = CheckPropertyValue(ObjectKind::kCamera, kSymColor, interner_,
                                              value->constant->AsNumber())) {
            Report(error->kind, value->span, error->message);
          }
        }
      }
      return;
    }
  }
}

bool Checker::CheckNumbers(List<Expr*> values, Symbol property, const char* what) {
  bool all_numbers = true;
  for (Expr* value : values) {
    const Type type = CheckExpr(value);
    if (!IsNumeric(type)) {
      const std::string subject = property == kNoSymbol ? what : Quoted(interner_.Name(property));
      Report(DiagnosticKind::PropertyType, value->span,
             subject + " needs a number, found '" + TypeName(type) + "'");
      all_numbers = false;
    }
  }
  return all_numbers;
}

void Checker::CheckCallStatement(CallExpr* call) {
  for (Expr* argument : call->arguments) CheckExpr(argument);
  call->type = Type::kVoid;
  const std::string name = Quoted(interner_.Name(call->name));
  if (IsBuiltinFunction(call->name)) {
    Report(DiagnosticKind::FunctionAsStatement, call->name_span,
           name + " is a function: its value would be lost here; use it in an expression");
    return;
  }
  const auto it = procedures_.find(call->name);
  if (it == procedures_.end()) {
    forward_calls_.push_back({call, true});
    ++forward_calls_seen_;
    return;
  }
  if (it->second.decl->is_function) {
    Report(DiagnosticKind::FunctionAsStatement, call->name_span,
           name + " is a function: its value would be lost here; use it in an expression");
    return;
  }
  if (ImpureInFunction(call->span, "a procedure")) return;
  CheckProcedureArguments(call, *it->second.decl);
}

void Checker::CheckProcedureArguments(CallExpr* call, ProcDecl& procedure) {
  call->procedure = &procedure;
  if (call->broken || procedure.broken) return;  // reported already
  const std::string name = Quoted(interner_.Name(call->name));
  if (call->arguments.size != procedure.parameters.size) {
    const auto plural = [](std::uint32_t n) {
      return std::to_string(n) + (n == 1 ? " argument" : " arguments");
    };
    call->procedure = nullptr;  // a wrong call never runs
    Report(DiagnosticKind::WrongArgumentCount, call->span,
           name + " takes " + plural(procedure.parameters.size) + ", found " +
               std::to_string(call->arguments.size))
        .notes.push_back({procedure.name_span, name + " is defined here"});
    return;
  }
  for (std::uint32_t i = 0; i < call->arguments.size; ++i) {
    const Parameter& parameter = procedure.parameters[i];
    const Type found = call->arguments[i]->type;
    if (Accepts(parameter.type, found)) continue;
    call->procedure = nullptr;  // a wrong call never runs
    Report(DiagnosticKind::ArgumentType, call->arguments[i]->span,
           "argument " + std::to_string(i + 1) + " of " + name + " must be '" +
               TypeName(parameter.type) + "', found '" + TypeName(found) + "'")
        .notes.push_back(
            {parameter.name_span,
             "parameter '" + std::string(interner_.Name(parameter.name)) + "' is declared here"});
  }
}

void Checker::ReportNoValue(const CallExpr* call) {
  Report(DiagnosticKind::ProcedureHasNoValue, call->span,
         "procedure " + Quoted(interner_.Name(call->name)) +
             " has no value; only functions such as 'sin' can be used in expressions");
}

void Checker::Finish() {
  for (const ForwardCall& forward : forward_calls_) Resolve(forward);
  forward_calls_.clear();
  // Names unknown where they were used, that a definition further down explains.
  for (const UnexplainedName& unexplained : unexplained_) {
    ExplainUnknownName(sink_.at(unexplained.diagnostic), unexplained.name, unexplained.procedure);
  }
  unexplained_.clear();
  ReportUnusedOverrides();
}

void Checker::Resolve(const ForwardCall& forward) {
  {
    CallExpr* call = forward.call;
    const std::string name = Quoted(interner_.Name(call->name));
    const auto it = procedures_.find(call->name);
    if (it == procedures_.end()) {
      if (forward.is_statement) {
        std::string message = "unknown procedure " + name + Suggest(call->name, false, true);
        Report(DiagnosticKind::UnknownProcedure, call->name_span, std::move(message));
      } else {
        Report(DiagnosticKind::UnknownFunction, call->name_span,
               "unknown function " + name + Suggest(call->name, false, false));
      }
    } else if (!forward.is_statement && it->second.decl->is_function) {
      Report(DiagnosticKind::UnknownFunction, call->name_span,
             "function " + name + " is used above its definition; define it before its first use");
    } else if (!forward.is_statement) {
      ReportNoValue(call);
    } else {
      CheckProcedureArguments(call, *it->second.decl);
    }
  }
}

Type Checker::CheckExpr(Expr* expr) {
  if (expr->checked) return expr->type;
  expr->checked = true;
  switch (expr->kind) {
    case ExprKind::kInteger:
      expr->type = Type::kInt;
      expr->constant = Constant(Value::Int(static_cast<IntegerExpr*>(expr)->value));
      break;
    case ExprKind::kFloat:
      expr->type = Type::kFloat;
      expr->constant = Constant(Value::Float(static_cast<FloatExpr*>(expr)->value));
      break;
    case ExprKind::kBool:
      expr->type = Type::kBool;
      expr->constant = Constant(Value::Bool(static_cast<BoolExpr*>(expr)->value));
      break;
    case ExprKind::kString:
      expr->type = Type::kString;
      expr->constant = Constant(Value::String(static_cast<StringExpr*>(expr)->value));
      break;
    case ExprKind::kError:
      expr->type = Type::kError;
      break;
    case ExprKind::kPi:
      expr->type = Type::kFloat;
      expr->constant = Constant(Value::Float(3.14159265358979323846));
      break;
    case ExprKind::kName:
      return CheckName(static_cast<NameExpr*>(expr));
    case ExprKind::kUnary:
      CheckUnary(static_cast<UnaryExpr*>(expr));
      return Compile(expr);
    case ExprKind::kBinary:
      CheckBinary(static_cast<BinaryExpr*>(expr));
      return Compile(expr);
    case ExprKind::kCall:
      CheckCall(static_cast<CallExpr*>(expr));
      return Compile(expr);
    case ExprKind::kObject:
      return CheckObject(static_cast<ObjectExpr*>(expr));
    case ExprKind::kTransform:
      return CheckTransform(static_cast<TransformExpr*>(expr));
    case ExprKind::kVector:
      return CheckVector(static_cast<VectorExpr*>(expr));
    case ExprKind::kComponent:
      return CheckComponent(static_cast<ComponentExpr*>(expr));
    case ExprKind::kCsg:
      return CheckCsg(static_cast<CsgExpr*>(expr));
  }
  return expr->type;
}

Type Checker::Compile(Expr* expr) {
  // A constant needs no program; nor does a node with an error (it never runs).
  if (arena_ != nullptr && !expr->constant &&
      (expr->type == Type::kInt || expr->type == Type::kFloat))
    expr->program = CompileNumber(*expr, *arena_);
  return expr->type;
}

Type Checker::CheckName(NameExpr* name) {
  const Binding* binding = Lookup(name->name);
  if (!binding) {
    std::string message = "unknown variable " + Quoted(interner_.Name(name->name));
    if (procedures_.count(name->name)) {
      message += "; " + Quoted(interner_.Name(name->name)) +
                 " is a procedure, and procedures are not values";
    } else if (interner_.Name(name->name) == "π") {
      message += "; did you mean 'pi'?";
    } else {
      message += Suggest(name->name, true, false);
    }
    const std::size_t index = sink_.diagnostics().size();
    Diagnostic& error = Report(DiagnosticKind::UnknownVariable, name->span, std::move(message));
    if (!ExplainUnknownName(error, name->name, procedure_) && unexplained_.size() < 100 &&
        sink_.diagnostics().size() > index) {
      unexplained_.push_back({index, name->name, procedure_});
    }
    name->type = Type::kError;
    return name->type;
  }
  if (binding->broken) tainted_ = true;
  name->slot = binding->slot;
  name->type = binding->type;
  name->constant = binding->constant;
  return name->type;
}

Type Checker::CheckUnary(UnaryExpr* unary) {
  const Type operand = CheckExpr(unary->operand);
  const bool is_not = unary->op == Operator::kNot;
  if (operand == Type::kError) {
    unary->type = is_not ? Type::kBool : Type::kError;
    return unary->type;
  }
  if (is_not ? operand != Type::kBool : !IsNumeric(operand) && operand != Type::kVector) {
    Report(DiagnosticKind::OperandType, unary->span,
           "operator " + OperatorSpelling(unary->op) + " needs " +
               (is_not ? "a 'booleen'" : "a number") + ", found '" + TypeName(operand) + "'");
    unary->type = is_not ? Type::kBool : Type::kError;
    return unary->type;
  }
  unary->type = operand;
  if (unary->operand->constant) {
    Value result;
    if (auto error = ApplyUnary(unary->op, *unary->operand->constant, result)) {
      Report(error->kind, unary->span, error->message);
    } else {
      unary->constant = Constant(result);
    }
  }
  return unary->type;
}

Type Checker::CheckBinary(BinaryExpr* binary) {
  const Operator op = binary->op;
  const Type left = CheckExpr(binary->left);
  // 'false and …' and 'true or …' never evaluate their right operand: check its names and
  // types, but not its values (so 'x != 0 and 1 / x > 1' is fine with x = 0).
  const Value* decided = nullptr;
  if ((op == Operator::kAnd || op == Operator::kOr) && binary->left->constant &&
      binary->left->constant->type == Type::kBool &&
      binary->left->constant->boolean == (op == Operator::kOr)) {
    decided = binary->left->constant;
  }
  if (decided) ++quiet_values_;
  const Type right = CheckExpr(binary->right);
  if (decided) --quiet_values_;
  const bool logical = op == Operator::kAnd || op == Operator::kOr;
  const bool comparison = op >= Operator::kEqual && op <= Operator::kGreaterEqual;
  const bool equality = op == Operator::kEqual || op == Operator::kNotEqual;
  Type result;
  if (logical || comparison) {
    result = Type::kBool;
  } else if (op == Operator::kDivide) {
    result = Type::kFloat;
  } else {
    result = left == Type::kInt && right == Type::kInt ? Type::kInt : Type::kFloat;
  }
  binary->type = result;
  const bool unknown = left == Type::kError || right == Type::kError;
  if (unknown) {
    if (!logical && !comparison) binary->type = Type::kError;
    return binary->type;
  }
  if (left == Type::kVector || right == Type::kVector)
    return CheckVectorBinary(binary, left, right);
  bool fits;
  const char* needs;
  if (logical) {
    fits = left == Type::kBool && right == Type::kBool;
    needs = "two 'booleen' values";
  } else if (equality) {
    fits = (IsNumeric(left) && IsNumeric(right)) || (left == Type::kBool && right == Type::kBool);
    needs = "two numbers or two 'booleen' values";
  } else {
    fits = IsNumeric(left) && IsNumeric(right);
    needs = "numbers";
  }
  if (!fits) {
    Report(DiagnosticKind::OperandType, binary->op_span,
           "operator " + OperatorSpelling(op) + " needs " + needs + ", found '" + TypeName(left) +
               "' and '" + TypeName(right) + "'");
    if (!logical && !comparison) binary->type = Type::kError;
    return binary->type;
  }
  if (decided) {
    binary->constant = decided;
  } else if (binary->left->constant && binary->right->constant) {
    Value value;
    if (auto error = ApplyBinary(op, *binary->left->constant, *binary->right->constant, value)) {
      Report(error->kind, binary->span, error->message);
    } else {
      binary->constant = Constant(value);
    }
  }
  return binary->type;
}

Type Checker::CheckCall(CallExpr* call) {
  std::vector<Type> types;
  bool all_constant = true;
  for (Expr* argument : call->arguments) {
    types.push_back(CheckExpr(argument));
    all_constant = all_constant && argument->constant;
  }
  call->type = Type::kError;
  const std::string name = Quoted(interner_.Name(call->name));
  if (!IsBuiltinFunction(call->name)) {
    const auto it = procedures_.find(call->name);
    if (it != procedures_.end() && it->second.decl->is_function) {
      return CheckFunctionCall(call, *it->second.decl);
    }
    // Reported now or when the file ends: either way the statement cannot run.
    tainted_ = true;
    if (it != procedures_.end()) {
      ReportNoValue(call);
    } else {
      forward_calls_.push_back({call, false});
      ++forward_calls_seen_;
    }
    return call->type;
  }
  const int arity = BuiltinArity(call->name);
  if (call->broken) return call->type;
  if (static_cast<int>(call->arguments.size) != arity) {
    Report(DiagnosticKind::WrongArgumentCount, call->span,
           name + " takes " + std::to_string(arity) + (arity == 1 ? " argument" : " arguments") +
               ", found " + std::to_string(call->arguments.size));
    return call->type;
  }
  for (std::uint32_t i = 0; i < call->arguments.size; ++i) {
    if (types[i] == Type::kError) return call->type;
    const bool vector = BuiltinParameterType(call->name, static_cast<int>(i)) == Type::kVector;
    if (vector ? types[i] != Type::kVector : !IsNumeric(types[i])) {
      Report(DiagnosticKind::ArgumentType, call->arguments[i]->span,
             "argument " + std::to_string(i + 1) + " of " + name + " must be " +
                 (vector ? "a 'vecteur'" : "a number") + ", found '" + TypeName(types[i]) + "'");
      return call->type;
    }
  }
  call->type = BuiltinResultType(call->name, types);
  if (all_constant) {
    std::vector<Value> values;
    for (Expr* argument : call->arguments) values.push_back(*argument->constant);
    Value result;
    if (auto error = CallBuiltin(call->name, interner_, values, result)) {
      Report(error->kind, call->span, error->message);
    } else {
      call->constant = Constant(result);
    }
  }
  return call->type;
}

bool Checker::CheckWord(Property& property) {
  const std::span<const char* const> words = WordsOf(property.name);
  Expr* value = property.values[0];
  const auto list = [&] {
    std::string text;
    for (std::size_t i = 0; i < words.size(); ++i)
      text += std::string(i == 0 ? "'" : "', '") + words[i];
    return text + "'";
  };
  const std::string what = Quoted(interner_.Name(property.name));
  if (property.values.size != 1 || value->kind != ExprKind::kName) {
    Report(DiagnosticKind::UnknownWord, value->span, what + " takes one of " + list());
    return false;
  }
  const std::string_view name = interner_.Name(static_cast<NameExpr*>(value)->name);
  std::vector<std::string_view> candidates(words.begin(), words.end());
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (name == words[i]) {
      value->type = Type::kInt;
      value->constant = Constant(Value::Int(static_cast<std::int64_t>(i)));
      return true;
    }
  }
  const std::string_view close = ClosestName(name, candidates);
  Report(DiagnosticKind::UnknownWord, value->span,
         "unknown " + what + " '" + std::string(name) + "'" +
             (close.empty() ? "; it takes one of " + list()
                            : "; did you mean '" + std::string(close) + "'?"));
  return false;
}

Type Checker::CheckObject(ObjectExpr* object) {
  const ObjectKind kind = object->object;
  object->type = kind == ObjectKind::kCamera ? Type::kVoid : Type::kObject;
  bool all_constant = true;
  bool reads_file = false;  // a mesh's 'file' or an 'image'
  bool valid = true;
  // A valid block has each property once, so the values fit in a fixed array.
  PropertyValues values[32];
  std::uint32_t value_count = 0;
  for (std::uint32_t i = 0; i < object->properties.size; ++i) {
    Property& property = object->properties[i];
    const PropertySpec& spec = *FindProperty(kind, property.name);
    // Messages only: built when one is reported.
    const auto name_of = [&] { return Quoted(interner_.Name(property.name)); };
    // 'color' and 'colour' are one property.
    const auto same = [](Symbol a, Symbol b) {
      const auto norm = [](Symbol s) { return s == kSymColour ? Symbol{kSymColor} : s; };
      return norm(a) == norm(b);
    };
    for (std::uint32_t j = 0; j < i; ++j) {
      if (same(object->properties[j].name, property.name)) {
        Report(DiagnosticKind::DuplicateProperty, property.name_span,
               "property " + name_of() + " is given twice in '" + ObjectKindName(kind) + "'")
            .notes.push_back({object->properties[j].name_span, "first given here"});
        valid = false;
        break;
      }
    }
    if (spec.max_values == 0) {
      if (value_count < std::size(values)) values[value_count++] = {property.name, 0, {0, 0, 0}};
      continue;
    }
    if (property.broken || property.values.size == 0) {
      for (Expr* value : property.values) CheckExpr(value);
      valid = false;  // the parser reported the problem
      continue;
    }
    if (spec.kind == ValueKind::kString) {
      // The interpreter reads the file: now (block_evaluator_) if the block is otherwise
      // constant, else when the block runs.
      const Type type = CheckExpr(property.values[0]);
      if (property.values.size != 1 || (type != Type::kString && type != Type::kError)) {
        Report(DiagnosticKind::PropertyType, property.values[0]->span,
               Quoted(interner_.Name(property.name)) +
                   " needs a 'chaine' (a file name in quotes), found '" + TypeName(type) + "'");
        valid = false;
      }
      reads_file = true;
      all_constant = all_constant && property.values[0]->constant;
      // Present for the rules between properties ('mapping' goes with 'image').
      if (value_count < std::size(values)) values[value_count++] = {property.name, 1, {0, 0, 0}};
      continue;
    }
    if (spec.kind == ValueKind::kWord) {
      if (!CheckWord(property)) {
        valid = false;
        continue;
      }
      const double word = property.values[0]->constant->AsNumber();
      if (value_count < std::size(values)) values[value_count++] = {property.name, 1, {word, 0, 0}};
      continue;
    }
    if (spec.max_values == 3) {
      PropertyValues checked{property.name, 3, {0, 0, 0}};
      bool constant = true, fits = true;
      if (CheckVectorValues(property.values, 3, checked.values, constant, fits)) {
        for (int k = 0; fits && constant && k < 3; ++k) {
          if (auto error = CheckPropertyValue(kind, property.name, interner_, checked.values[k])) {
            Report(error->kind, property.values[0]->span, error->message);
            fits = false;
          }
        }
        valid = valid && fits;
        all_constant = all_constant && constant;
        if (value_count < std::size(values)) values[value_count++] = checked;
        continue;
      }
    }
    // A property takes exactly min or max values ('intensity': 1 or 3, not 2).
    if (property.values.size != spec.min_values && property.values.size != spec.max_values) {
      std::string expected = std::to_string(spec.min_values);
      if (spec.max_values != spec.min_values) expected += " or " + std::to_string(spec.max_values);
      Report(DiagnosticKind::WrongValueCount,
             Join(property.name_span, property.values[property.values.size - 1]->span),
             name_of() + " takes " + expected + (spec.max_values == 1 ? " value" : " values") +
                 ", found " + std::to_string(property.values.size));
      for (Expr* value : property.values) CheckExpr(value);
      valid = false;
      continue;
    }
    if (!CheckNumbers(property.values, property.name)) {
      valid = false;
      continue;
    }
    PropertyValues checked{
        property.name, static_cast<std::uint8_t>(property.values.size), {0, 0, 0}};
    for (std::uint32_t k = 0; k < property.values.size; ++k) {
      Expr* value = property.values[k];
      if (!value->constant) {
        all_constant = false;
        continue;
      }
      checked.values[k] = value->constant->AsNumber();
      if (auto error = CheckPropertyValue(kind, property.name, interner_, checked.values[k])) {
        Report(error->kind, value->span, error->message);
        valid = false;
      }
    }
    if (valid && (property.name == kSymColor || property.name == kSymColour) &&
        property.values.size == 3 && property.values[0]->constant && property.values[1]->constant &&
        property.values[2]->constant) {
      WarnUnitColour(checked.values, Join(property.name_span, property.values[2]->span));
    }
    if (value_count < std::size(values)) values[value_count++] = checked;
  }
  for (const PropertySpec& spec : PropertiesOf(kind)) {
    if (!spec.required || !object->closed || object->has_unknown_property) continue;
    bool given = false;
    for (const Property& property : object->properties) given = given || property.name == spec.name;
    if (!given) {
      const std::string_view property = interner_.Name(spec.name);
      const bool vowel = std::string_view("aeiou").find(property[0]) != std::string_view::npos;
      Report(DiagnosticKind::MissingProperty, object->keyword_span,
             std::string("'") + ObjectKindName(kind) + "' needs " + (vowel ? "an '" : "a '") +
                 std::string(property) + "'");
      valid = false;
    }
  }
  if (!valid || !object->closed) {
    object->type = kind == ObjectKind::kCamera ? Type::kVoid : Type::kError;
    return object->type;
  }
  if (all_constant && kind != ObjectKind::kCamera) {
    if (auto error = CheckCombination(kind, {values, value_count})) {
      Report(error->error.kind, PropertySpan(*object, error->property), error->error.message);
      object->type = Type::kError;
      return object->type;
    }
    if (!reads_file) {
      object->constant = Constant(
          Value::Obj(std::make_shared<const Object>(BuildObject(kind, {values, value_count}))));
    } else if (block_evaluator_ && sink_.error_count() == 0) {
      // Read now, so that the block is a constant like any other (bound by a top-level 'let',
      // put many times); a file that cannot be read is an error of the check.
      Value result;
      if (std::optional<Diagnostic> failure = block_evaluator_(*object, result)) {
        ReportFailure(std::move(*failure));
        object->type = Type::kError;
        return object->type;
      }
      object->constant = Constant(std::move(result));
    }
  }
  return object->type;
}

void Checker::WarnUnitColour(const double rgb[3], Span span) {
  if (!LooksLikeUnitColour(rgb)) return;
  std::string scaled;
  for (int i = 0; i < 3; ++i) {
    scaled += (i ? ", " : "") + FormatNumber(Value::Float(rgb[i] * 255));
  }
  sink_.Warning(DiagnosticKind::ColourScale, span,
                "colour " + FormatNumber(Value::Float(rgb[0])) + ", " +
                    FormatNumber(Value::Float(rgb[1])) + ", " + FormatNumber(Value::Float(rgb[2])) +
                    " looks like a 0..1 colour, but components are 0..255: it is almost black; "
                    "did you mean " +
                    scaled + "?");
}

Type Checker::CheckTransform(TransformExpr* transform) {
  const char* name = transform->transform == TransformKind::kTranslate ? "'translate'"
                     : transform->transform == TransformKind::kRotate  ? "'rotate'"
                                                                       : "'scale'";
  const Type target = CheckExpr(transform->target);
  transform->type = Type::kObject;
  bool valid = true;
  if (target != Type::kObject) {
    if (target != Type::kError) {
      Report(DiagnosticKind::ObjectExpected, transform->target->span,
             std::string(name) + " needs an object, found '" + TypeName(target) + "'");
    }
    valid = false;
  }
  const std::uint32_t expected = transform->transform == TransformKind::kScale ? 1 : 3;
  double vector_by[3] = {0, 0, 0};
  bool vector_constant = true, vector_valid = true;
  if (expected == 3 &&
      CheckVectorValues(transform->by, 3, vector_by, vector_constant, vector_valid)) {
    if (vector_valid && vector_constant && valid && transform->target->constant) {
      Object result;
      if (auto error = ApplyTransform(transform->transform, *transform->target->constant->object,
                                      {vector_by, 3}, result)) {
        Report(error->kind, transform->keyword_span, error->message);
        return transform->type;
      }
      transform->constant = Constant(Value::Obj(std::make_shared<const Object>(std::move(result))));
    }
    if (!valid) transform->type = target == Type::kObject ? Type::kObject : Type::kError;
    return transform->type;
  }
  if (transform->by.size != expected) {
    if (transform->by.size > 0) {
      Report(DiagnosticKind::WrongValueCount,
             Join(transform->by[0]->span, transform->by[transform->by.size - 1]->span),
             std::string(name) + " takes " + std::to_string(expected) +
                 (expected == 1 ? " value after 'by'" : " values after 'by'") + ", found " +
                 std::to_string(transform->by.size));
    }
    for (Expr* value : transform->by) CheckExpr(value);
    transform->type = Type::kError;
    return transform->type;
  }
  if (!CheckNumbers(transform->by, kNoSymbol, name)) valid = false;
  bool all_constant = valid && transform->target->constant;
  double by[3] = {0, 0, 0};
  for (std::uint32_t k = 0; valid && k < transform->by.size; ++k) {
    Expr* value = transform->by[k];
    if (!value->constant) {
      all_constant = false;
      continue;
    }
    by[k] = value->constant->AsNumber();
    if (transform->transform == TransformKind::kScale) {
      if (auto error = CheckScaleFactor(by[k])) {
        Report(error->kind, value->span, error->message);
        valid = false;
      }
    }
  }
  if (!valid) {
    transform->type = target == Type::kObject ? Type::kObject : Type::kError;
    return transform->type;
  }
  if (all_constant) {
    Object result;
    if (auto error = ApplyTransform(transform->transform, *transform->target->constant->object,
                                    {by, expected}, result)) {
      Report(error->kind, transform->keyword_span, error->message);
      return transform->type;
    }
    transform->constant = Constant(Value::Obj(std::make_shared<const Object>(std::move(result))));
  }
  return transform->type;
}

// Each operand an object, a solid for 'intersection' and 'difference'; folded when all are
// constant (unless it holds more shapes than the default limit: then the run decides).
Type Checker::CheckCsg(CsgExpr* csg) {
  const std::string name = CsgOperationName(csg->operation);
  bool valid = true, all_constant = true;
  std::vector<std::shared_ptr<const Object>> operands;
  for (Expr* operand : csg->operands) {
    const Type type = CheckExpr(operand);
    if (type != Type::kObject) {
      if (type != Type::kError) {
        Report(DiagnosticKind::ObjectExpected, operand->span,
               "'" + name + "' needs objects, found '" + TypeName(type) + "'");
      }
      valid = false;
      continue;
    }
    if (!operand->constant) {
      all_constant = false;
      continue;
    }
    if (auto error = CheckCsgOperand(csg->operation, *operand->constant->object)) {
      Report(error->kind, operand->span, error->message);
      valid = false;
    }
    operands.push_back(operand->constant->object);
  }
  csg->type = valid ? Type::kObject : Type::kError;
  if (!valid || !all_constant) return csg->type;
  Object result;
  if (auto error = MakeCsg(csg->operation, std::move(operands), Limits{}.max_objects, result)) {
    if (error->kind != DiagnosticKind::TooManyObjects) {
      Report(error->kind, csg->keyword_span, error->message);
      csg->type = Type::kError;
    }
    return csg->type;
  }
  csg->constant = Constant(Value::Obj(std::make_shared<const Object>(std::move(result))));
  return csg->type;
}

}  // namespace lancer::lang
