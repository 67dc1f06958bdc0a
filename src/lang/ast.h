#pragma once

#include <cstdint>

#include "lang/source.h"
#include "lang/token.h"
#include "lang/value.h"

// The abstract syntax tree. Nodes live in an Arena (trivially destructible, no owning
// pointers); the checker fills in the fields marked "checked".
namespace lancer::lang {

// A run of arena-allocated items.
template <typename T>
struct List {
  T* items = nullptr;
  std::uint32_t size = 0;
  T* begin() const { return items; }
  T* end() const { return items + size; }
  T& operator[](std::uint32_t i) const { return items[i]; }
};

// Where a name's value lives at run time.
struct Slot {
  enum class Scope : std::uint8_t { kNone, kGlobal, kLocal } scope = Scope::kNone;
  std::uint32_t index = 0;
};

enum class ExprKind : std::uint8_t {
  kInteger,
  kFloat,
  kBool,
  kString,
  kPi,
  kName,
  kUnary,
  kBinary,
  kCall,
  kObject,
  kTransform,
  kVector,     // [x, y, z]
  kComponent,  // v.x, v.y, v.z
  kCsg,        // union / intersection / difference a, b, … end
  kError,      // what the parser leaves where an expression could not be parsed
};

// Built-in functions and operators share one numbering for the evaluator.
enum class Operator : std::uint8_t {
  kNegate,
  kNot,
  kAdd,
  kSubtract,
  kMultiply,
  kDivide,
  kEqual,
  kNotEqual,
  kLess,
  kLessEqual,
  kGreater,
  kGreaterEqual,
  kAnd,
  kOr,
};

enum class ObjectKind : std::uint8_t {
  kSphere,
  kPlane,
  kBox,
  kLight,
  kCamera,
  kCylinder,
  kCone,
  kDisc,
  kTorus,
  kTriangle,
  kMesh,
};
enum class TransformKind : std::uint8_t { kTranslate, kRotate, kScale };

struct NumberProgram;

struct Expr {
  ExprKind kind;
  Type type = Type::kError;  // checked
  bool checked = false;      // checked: CheckExpr has been through it (it is checked once)
  Span span;
  const Value* constant = nullptr;  // checked: the value, when known before running
  // checked, where the checker was given an arena: the arithmetic of this node and all under
  // it as one program (lang/number_program.h), or null.
  const NumberProgram* program = nullptr;
};

struct IntegerExpr : Expr {
  std::int64_t value;
};
struct FloatExpr : Expr {
  double value;
};
struct BoolExpr : Expr {
  bool value;
};
// A string literal; `value` is its decoded text, interned.
struct StringExpr : Expr {
  Symbol value;
};
struct NameExpr : Expr {
  Symbol name;
  Slot slot;  // checked
};
struct UnaryExpr : Expr {
  Operator op;
  Span op_span;
  Expr* operand;
};
struct BinaryExpr : Expr {
  Operator op;
  Span op_span;
  Expr* left;
  Expr* right;
};
struct ProcDecl;
struct CallExpr : Expr {
  Symbol name;
  Span name_span;
  List<Expr*> arguments;
  bool broken;                    // its argument list had a syntax error (reported): no arity check
  ProcDecl* procedure = nullptr;  // checked, for a call statement
};

// One `name value, value…` line of a block.
struct Property {
  Symbol name;
  Span name_span;
  List<Expr*> values;
  bool broken;  // its values had a syntax error (reported): given, but not checked
};
struct ObjectExpr : Expr {
  ObjectKind object;
  Span keyword_span;
  List<Property> properties;
  bool closed;  // false when its 'end' is missing: the error said so, and nothing more is said
  bool has_unknown_property;  // reported; a missing property is then probably that one
};
struct TransformExpr : Expr {
  TransformKind transform;
  Span keyword_span;
  Expr* target;
  List<Expr*> by;
};

// 'union a, b end', 'intersection a, b end', 'difference a, b end': object operands.
struct CsgExpr : Expr {
  shapes::CsgOperation operation;
  Span keyword_span;
  List<Expr*> operands;
};

struct VectorExpr : Expr {
  Expr* components[3];
};
struct ComponentExpr : Expr {
  Expr* target;
  std::uint8_t index;  // 0, 1, 2 for x, y, z
};

enum class StmtKind : std::uint8_t {
  kLet,
  kPut,
  kCall,
  kIf,
  kAmbient,
  kCamera,
  kFor,
  kReturn,
  kInclude,
  kBackground
};

struct Stmt {
  StmtKind kind;
  Span span;
};
struct LetStmt : Stmt {
  Symbol name;
  Span name_span;
  Expr* value;
  Slot slot;  // checked
};
struct PutStmt : Stmt {
  Expr* value;
};
struct CallStmt : Stmt {
  CallExpr* call;
};
struct IfStmt : Stmt {
  Expr* condition;
  List<Stmt*> then_branch;
  List<Stmt*> else_branch;
};
// 'ambient' and 'background' (StmtKind tells which).
struct AmbientStmt : Stmt {
  List<Expr*> values;
};
struct CameraStmt : Stmt {
  ObjectExpr* block;
};

// for variable = from to to [step step] [do] body end
struct ForStmt : Stmt {
  Symbol variable;
  Span variable_span;
  Expr* from;
  Expr* to;
  Expr* step;   // nullptr: 1
  bool broken;  // its header had a syntax error (reported): the variable's type is unknown
  List<Stmt*> body;
  Slot slot;                     // checked: the variable's
  Type type = Type::kInt;        // checked: the variable's, entier or flottant
  std::uint32_t frame_size = 0;  // checked, at the top level: slots its body needs
};
// return value (in a function)
struct ReturnStmt : Stmt {
  Expr* value;
};
// include "path" (top level); LoadScene reads the file.
struct IncludeStmt : Stmt {
  Symbol path;
  Span path_span;
};

struct Parameter {
  Type type;
  Symbol name;
  Span name_span;
  Span type_span;
};
// The name of a procedure whose header lacks one.
inline constexpr Symbol kNoName = ~Symbol{0};

struct ProcDecl {
  Symbol name;  // kNoName when the header is broken before it
  Span span;    // the whole definition
  Span name_span;
  List<Parameter> parameters;
  List<Stmt*> body;
  bool broken = false;  // its header had a syntax error (reported): the body is not checked
  // checked: its definition had an error, or uses one; a call to it does not run (silently:
  // the error is reported where it is)
  bool faulty = false;
  std::uint32_t frame_size = 0;  // checked: parameters and lets of one activation
  bool is_function = false;      // 'func … : type': it returns a value and puts nothing
  Type result = Type::kVoid;     // a function's result type
  Span result_span;
  bool checked = false;  // checked: its body has been checked (a call may then be folded)
};

// What the parser hands over for each top-level item: a definition or a statement.
struct TopLevel {
  ProcDecl* procedure = nullptr;
  Stmt* statement = nullptr;
};

}  // namespace lancer::lang
