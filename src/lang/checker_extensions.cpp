// Static checks of the extensions: 'for' loops, functions and 'return', vectors.
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "lang/checker.h"
#include "lang/operations.h"

namespace lancer::lang {
namespace {

std::string Quoted(std::string_view name) { return "'" + std::string(name) + "'"; }

// True when running `statements` surely ends with a 'return': one of them returns, or is an
// 'if' whose two branches both do. A loop may run zero times, so it never counts.
bool AlwaysReturns(List<Stmt*> statements) {
  for (const Stmt* statement : statements) {
    if (statement->kind == StmtKind::kReturn) return true;
    if (statement->kind == StmtKind::kIf) {
      const auto* branch = static_cast<const IfStmt*>(statement);
      if (AlwaysReturns(branch->then_branch) && AlwaysReturns(branch->else_branch)) return true;
    }
  }
  return false;
}

}  // namespace

// for i = from to to [step s]: numbers; i is an entier when all three are.
void Checker::CheckFor(ForStmt* loop) {
  const bool header = !loop->broken;
  Type type = loop->broken ? Type::kError : Type::kInt;
  if (header) {
    Expr* bounds[] = {loop->from, loop->to, loop->step};
    const char* names[] = {"the first value", "the last value", "the step"};
    for (int i = 0; i < 3; ++i) {
      if (!bounds[i]) continue;
      const Type found = CheckExpr(bounds[i]);
      if (found == Type::kFloat) type = Type::kFloat;
      if (found == Type::kError) continue;
      if (!IsNumeric(found)) {
        Report(
            DiagnosticKind::LoopType, bounds[i]->span,
            std::string(names[i]) + " of 'for' must be a number, found '" + TypeName(found) + "'");
      }
    }
    if (loop->step && loop->step->constant && IsNumeric(loop->step->constant->type) &&
        loop->step->constant->AsNumber() == 0) {
      Report(DiagnosticKind::LoopStepZero, loop->step->span,
             "the step of 'for' is 0: the loop would never end");
    }
  }
  loop->type = type;
  const bool top_level = !in_procedure_ && loop_depth_ == 0;
  ++loop_depth_;
  EnterScope();
  if (loop->variable != kNoName) {
    Bind(loop->variable, loop->variable_span, type, nullptr, loop->slot);
    bindings_[loop->variable].back().is_loop_variable = true;
  }
  EnterScope();
  CheckBlock(loop->body);
  LeaveScope();
  LeaveScope();
  --loop_depth_;
  if (top_level) loop->frame_size = frame_size_;
}

bool Checker::RebindsLoopVariable(const LetStmt* let) {
  const Binding* binding = Lookup(let->name);
  if (!binding || !binding->is_loop_variable) return false;
  Report(DiagnosticKind::LoopVariableAssigned, let->name_span,
         Quoted(interner_.Name(let->name)) +
             " is the variable of a 'for' loop: it takes each value in turn and cannot be "
             "bound again inside the loop")
      .notes.push_back({binding->span, "the loop variable"});
  return true;
}

bool Checker::ImpureInFunction(Span span, const char* what) {
  if (!function_) return false;
  Report(DiagnosticKind::PutInFunction, span,
         std::string(what) + " cannot be used in the function " +
             Quoted(interner_.Name(function_->name)) +
             ": a function only computes its value (use a procedure to put objects)")
      .notes.push_back({function_->name_span, "the function"});
  return true;
}

void Checker::CheckFunctionBody(ProcDecl* function) {
  function_ = function;
  CheckBlock(function->body);
  function_ = nullptr;
  if (!AlwaysReturns(function->body)) {
    Report(DiagnosticKind::MissingReturn, function->name_span,
           "the function " + Quoted(interner_.Name(function->name)) +
               " can reach its 'end' without a 'return': every path must return " +
               (function->result == Type::kInt ? "an '" : "a '") + TypeName(function->result) +
               "'");
  }
}

void Checker::CheckReturn(ReturnStmt* statement) {
  const Type found = CheckExpr(statement->value);
  if (!function_) {
    Report(DiagnosticKind::ReturnOutsideFunction, statement->span,
           "'return' outside a function; procedures and the top level have no value to return");
    return;
  }
  if (!Accepts(function_->result, found)) {
    Report(DiagnosticKind::ReturnType, statement->value->span,
           "the function " + Quoted(interner_.Name(function_->name)) + " returns '" +
               TypeName(function_->result) + "', found '" + TypeName(found) + "'")
        .notes.push_back({function_->result_span, "its result type"});
  }
}

Type Checker::CheckFunctionCall(CallExpr* call, ProcDecl& function) {
  const std::size_t errors = sink_.error_count();
  CheckProcedureArguments(call, function);
  call->type = function.result;
  if (call->broken || function.broken || sink_.error_count() != errors) return call->type;
  bool all_constant = true;
  for (Expr* argument : call->arguments) all_constant = all_constant && argument->constant;
  // A pure function of constants is a constant: run it now, unless its body is still being
  // checked (a recursive call) or something is wrong already (its nodes may not be sound).
  if (!all_constant || !function.checked || !evaluator_ || sink_.error_count() != 0)
    return call->type;
  Value result;
  if (std::optional<Diagnostic> failure = evaluator_(*call, result)) {
    ReportFailure(std::move(*failure));
    return call->type;
  }
  if (function.result == Type::kFloat && result.type == Type::kInt)
    result = Value::Float(static_cast<double>(result.integer));
  call->constant = Constant(std::move(result));
  return call->type;
}

Type Checker::CheckVector(VectorExpr* vector) {
  vector->type = Type::kVector;
  bool constant = true;
  double components[3];
  for (int i = 0; i < 3; ++i) {
    Expr* component = vector->components[i];
    const Type found = CheckExpr(component);
    if (found == Type::kError) {
      vector->type = Type::kError;
    } else if (!IsNumeric(found)) {
      Report(
          DiagnosticKind::OperandType, component->span,
          "a component of a vector must be a number, found '" + std::string(TypeName(found)) + "'");
      vector->type = Type::kError;
    }
    constant = constant && component->constant;
    if (component->constant) components[i] = component->constant->AsNumber();
  }
  if (vector->type == Type::kVector && constant) {
    vector->constant = Constant(Value::Vector(components[0], components[1], components[2]));
  }
  return vector->type;
}

Type Checker::CheckComponent(ComponentExpr* component) {
  const Type found = CheckExpr(component->target);
  component->type = Type::kFloat;
  if (found == Type::kError) return component->type;
  if (found != Type::kVector) {
    const char name[] = {'.', static_cast<char>('x' + component->index), 0};
    Report(DiagnosticKind::OperandType, component->span,
           std::string("'") + name + "' needs a 'vecteur', found '" + TypeName(found) + "'");
    return component->type;
  }
  if (component->target->constant) {
    component->constant =
        Constant(Value::Float(component->target->constant->vector[component->index]));
  }
  return component->type;
}

Type Checker::CheckVectorBinary(BinaryExpr* binary, Type left, Type right) {
  binary->type = VectorBinaryType(binary->op, left, right);
  if (binary->type == Type::kError) {
    const bool comparison = binary->op >= Operator::kEqual && binary->op <= Operator::kGreaterEqual;
    Report(DiagnosticKind::OperandType, binary->op_span,
           "operator " + OperatorSpelling(binary->op) + " does not apply to '" + TypeName(left) +
               "' and '" + TypeName(right) +
               "'; vectors take + and - between them, * and / by a number");
    // A comparison still gives a boolean: what uses it says nothing more.
    if (comparison || binary->op == Operator::kAnd || binary->op == Operator::kOr)
      binary->type = Type::kBool;
    return binary->type;
  }
  if (binary->left->constant && binary->right->constant) {
    Value value;
    if (auto error = ApplyVectorBinary(binary->op, *binary->left->constant,
                                       *binary->right->constant, value)) {
      Report(error->kind, binary->span, error->message);
    } else {
      binary->constant = Constant(value);
    }
  }
  return binary->type;
}

bool Checker::CheckVectorValues(List<Expr*> values, std::uint32_t wanted, double* out,
                                bool& constant, bool& valid) {
  if (values.size != 1 || wanted != 3) return false;
  if (CheckExpr(values[0]) != Type::kVector) return false;
  constant = values[0]->constant != nullptr;
  valid = true;
  if (constant) {
    for (int k = 0; k < 3; ++k) out[k] = values[0]->constant->vector[k];
  }
  return true;
}

}  // namespace lancer::lang

namespace lancer::lang {
namespace {

// The value of `text` as a `type`, for --set; nullopt when it is not one.
std::optional<Value> ParseOverride(Type type, const std::string& text) {
  const auto number = [](std::string_view part, double& out) {
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    while (!part.empty() && part.back() == ' ') part.remove_suffix(1);
    const std::string copy(part);
    char* end = nullptr;
    out = std::strtod(copy.c_str(), &end);
    return !copy.empty() && end == copy.c_str() + copy.size() && std::isfinite(out);
  };
  switch (type) {
    case Type::kInt: {
      std::int64_t value = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (error != std::errc() || end != text.data() + text.size() || text.empty()) break;
      return Value::Int(value);
    }
    case Type::kFloat: {
      double value;
      if (!number(text, value)) break;
      return Value::Float(value);
    }
    case Type::kBool:
      if (text == "true" || text == "false") return Value::Bool(text == "true");
      break;
    case Type::kVector: {
      std::string_view inside = text;
      if (inside.size() >= 2 && inside.front() == '[' && inside.back() == ']')
        inside = inside.substr(1, inside.size() - 2);
      double parts[3];
      for (int i = 0; i < 3; ++i) {
        const std::size_t comma = i < 2 ? inside.find(',') : inside.size();
        if (comma == std::string_view::npos || !number(inside.substr(0, comma), parts[i]))
          return std::nullopt;
        inside = i < 2 ? inside.substr(comma + 1) : std::string_view();
      }
      return Value::Vector(parts[0], parts[1], parts[2]);
    }
    default:
      break;
  }
  return std::nullopt;
}

}  // namespace

void Checker::SetOverrides(const std::vector<std::pair<std::string, std::string>>& overrides) {
  for (const auto& [name, value] : overrides) overrides_.push_back({name, value, false});
}

void Checker::ApplyOverride(LetStmt* let) {
  if (overrides_.empty()) return;
  const std::string_view name = interner_.Name(let->name);
  top_level_names_.push_back(name);
  for (Override& override : overrides_) {
    if (override.name != name) continue;
    override.used = true;
    const Type type = let->value->type;
    if (type == Type::kError) return;
    const std::optional<Value> value = type == Type::kString || type == Type::kObject
                                           ? std::nullopt
                                           : ParseOverride(type, override.value);
    const std::string what = "'--set " + override.name + "=" + override.value + "': ";
    if (!value) {
      const char* article = type == Type::kInt || type == Type::kObject ? "an '" : "a '";
      Report(DiagnosticKind::SetType, let->name_span,
             what + Quoted(name) + " is " + article + TypeName(type) + "'" +
                 (type == Type::kObject || type == Type::kString
                      ? ", which cannot be set from the command line"
                      : ""));
      return;
    }
    let->value->constant = Constant(*value);
  }
}

void Checker::ReportUnusedOverrides() {
  for (const Override& override : overrides_) {
    if (override.used) continue;
    if (override.name == "clock") {
      // The predefined one (animations) is no 'let': a scene's own 'let clock' would be.
      Report(DiagnosticKind::SetUnknown, {0, 0},
             "'--set clock=" + override.value +
                 "': 'clock' is predefined, not a top-level 'let'; set it with --clock " +
                 override.value + " (or --frames N)");
      continue;
    }
    const std::string_view close = ClosestName(override.name, top_level_names_);
    Report(DiagnosticKind::SetUnknown, {0, 0},
           "'--set " + override.name + "=" + override.value +
               "': the scene has no top-level 'let " + override.name + "'" +
               (close.empty() ? "" : "; did you mean '" + std::string(close) + "'?"));
  }
}

}  // namespace lancer::lang
