#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "lang/ast.h"
#include "lang/diagnostic.h"
#include "lang/interner.h"
#include "lang/limits.h"
#include "lang/operations.h"
#include "scene/scene.h"

namespace lancer::lang {

struct PropertyValues;  // lang/operations.h

// The values a 'for' loop's variable takes, by their index k from 0 (count of them, at most
// 2^64 - 1), and the variable's slot.
struct ForValues {
  bool integer = false;
  std::int64_t first_integer = 0, stride_integer = 0;
  double first = 0, stride = 0;
  std::uint64_t count = 0;
  std::size_t slot = 0;
  Value At(std::uint64_t k) const {
    if (integer) {
      return Value::Int(static_cast<std::int64_t>(static_cast<std::uint64_t>(first_integer) +
                                                  k * static_cast<std::uint64_t>(stride_integer)));
    }
    return Value::Float(first + static_cast<double>(k) * stride);
  }
};
// The values of a loop of variable type `type` (entier or flottant) from `from` to `to` by
// `step` (not 0), slot 0: an 'entier' loop ends at the last value it reaches without
// overflowing; the k-th value of a 'flottant' one is from + k * step (no rounding
// accumulates), the last within `to` with a slack of 1e-9 steps (so that 'for x = 0 to 1 step
// 0.1' reaches 1).
ForValues ValuesOf(Type type, const Value& from, const Value& to, const Value& step);

// Runs checked statements and builds the scene: a tree-walking evaluator over the AST, with
// values in slots the checker assigned. Each procedure activation is a frame on one stack.
class Interpreter {
 public:
  Interpreter(const Interner& interner, const Limits& limits, scene::Scene& scene);
  // The scene's file name: texture images are found relative to it.
  void set_scene_file(std::string name) { scene_file_ = std::move(name); }

  // Runs one top-level statement. A run-time error ends the statement: it comes back as a
  // diagnostic with a note for the calls on the way to it.
  std::optional<Diagnostic> Run(const Stmt& statement);
  // Runs a top-level 'put' of an object known before running (the loader's fast path,
  // lang/flat_put.h), as Run runs a PutStmt whose value is that constant: `statement` is the
  // statement's span, `value` its block's.
  std::optional<Diagnostic> RunPut(const Object& object, Span statement, Span value);
  // Evaluates a checked call of a user function whose arguments are constants, for the
  // checker (functions are pure, so such a call is a constant); a failure comes back as for Run.
  std::optional<Diagnostic> EvaluateConstantCall(const CallExpr& call, Value& result);
  // Evaluates a checked block whose values are all constants but that reads a file (a mesh,
  // an image), for the checker: the file is read into the scene now, and the block is a
  // constant; a failure comes back as for Run.
  std::optional<Diagnostic> EvaluateConstantBlock(const ObjectExpr& block, Value& result);
  // The warnings of the whole run (a 'put' whose objects are all behind the camera).
  std::vector<Diagnostic> TakeWarnings();
  // From `threads` 2 on, a top-level 'for' loop whose body only computes and places objects
  // and that takes at least `from_steps` steps runs its later iterations on a second thread
  // with a stack of `stack_bytes` (interpreter_parallel.cpp); the scene, its order and the
  // diagnostics are the same. That thread records at most about `record_bytes` of objects,
  // and leaves the rest to this one; with `takeover`, this one stops it once done with its
  // own half, and runs what it had not reached.
  void set_parallel_loops(int threads, std::uint64_t from_steps, std::size_t stack_bytes,
                          std::size_t record_bytes, bool takeover) {
    loop_threads_ = threads;
    parallel_loops_from_ = from_steps;
    loop_stack_bytes_ = stack_bytes;
    loop_record_bytes_ = record_bytes;
    loop_takeover_ = takeover;
  }
  // How many loops ran so, and how many of their iterations the second thread ran.
  std::uint64_t parallel_loops() const { return parallel_loops_; }
  std::uint64_t second_thread_iterations() const { return second_thread_iterations_; }

 private:
  // Records the first run-time error; every caller returns as soon as failure_ is set.
  void Fail(DiagnosticKind kind, Span span, std::string message);
  // Ends the statement without an error of its own (it depends on one reported elsewhere).
  void Abandon();
  // Ends a top-level statement: its failure (none when it only abandoned), the stacks reset.
  std::optional<Diagnostic> EndStatement();
  // Ends an evaluation for the checker (EvaluateConstantCall, EvaluateConstantBlock): its
  // failure, if any, taken and the stacks reset.
  std::optional<Diagnostic> TakeConstantFailure();
  // Counts one statement; false (and failed) past the limit.
  bool Step(Span span);

  void Execute(const Stmt& statement);
  void ExecuteBlock(List<Stmt*> statements);
  void Call(const CallExpr& call);
  // Rare statements, kept out of line so that Execute, on every level of a recursion, has a
  // small frame.
  [[gnu::noinline]] void Put(const Object& object, Span span);
  void WarnBehind(Span span);
  [[gnu::noinline]] void ExecuteAmbient(const AmbientStmt& ambient);
  [[gnu::noinline]] void FailTooDeep(const CallExpr& call, bool out_of_stack);
  Value Evaluate(const Expr& expr);
  // A numeric expression as a double, and an 'entier' one, without a Value on the way
  // (interpreter_numbers.cpp).
  double EvaluateNumber(const Expr& expr);
  std::int64_t EvaluateInteger(const Expr& expr);
  // A constant's or a local's value without a call (false for any other node).
  bool LeafNumber(const Expr& expr, double& value) const;
  bool LeafInteger(const Expr& expr, std::int64_t& value) const;
  [[gnu::cold]] void FailArithmetic(Operator op, double a, double b, Span span);
  [[gnu::cold]] void FailArithmetic(Operator op, std::int64_t a, std::int64_t b, Span span);
  [[gnu::cold]] void FailRounding(const CallExpr& call, double x);
  // Evaluates and range-checks a block's property values into `values`; returns their count.
  std::uint32_t EvaluateProperties(const ObjectExpr& object, PropertyValues* values);
  // Reads the image a texture's 'image' names (once per file; relative to the scene file)
  // into the scene; its index, or fails at the string.
  double LoadImage(const Expr& file);
  // Evaluates a block's properties into `values` (kMaxProperties of them) and checks how
  // they go together; false when it failed. The caller builds the object in place (an
  // Object is a few hundred bytes, and every 'put' of a loop builds one).
  bool EvaluateBlock(const ObjectExpr& object, PropertyValues* values, std::uint32_t& count);
  // Reads the OBJ file a mesh block names (once per file and shading; relative to the scene
  // file) into Scene::meshes and points the object's instance at it; false (failed) when it
  // cannot (interpreter_mesh.cpp).
  bool EvaluateMesh(const ObjectExpr& block, Object& object);
  std::optional<std::uint32_t> LoadMesh(const Expr& file, bool smooth);
  [[gnu::noinline]] Value EvaluateObject(const ObjectExpr& object);
  // `put` of a block: its object built in place, without the shared copy a value needs.
  [[gnu::noinline]] void PutBlock(const ObjectExpr& object, Span span);
  [[gnu::noinline]] void EvaluateCamera(const ObjectExpr& object);
  [[gnu::noinline]] Value EvaluateTransform(const TransformExpr& transform);
  [[gnu::noinline]] Value EvaluateCsg(const CsgExpr& csg);
  scene::MaterialId Intern(const scene::Material& material);
  // The table's id of a material, added when new.
  scene::MaterialId InternInTable(const scene::Material& material);

  // The extensions (interpreter_extensions.cpp).
  [[gnu::noinline]] void ExecuteFor(const ForStmt& loop);
  [[gnu::noinline]] Value CallFunction(const CallExpr& call);
  [[gnu::noinline]] Value EvaluateBuiltin(const CallExpr& call);
  [[gnu::noinline]] Value EvaluateVector(const VectorExpr& vector);
  // The three numbers of a property or a 'by' given as one 'vecteur'.
  bool EvaluateVectorInto(const Expr& expr, double* out);
  // Ends the run after a loop's step of 0 (known only when the loop starts).
  void FailZeroStep(const ForStmt& loop);
  // Runs iterations [begin, end) of a loop.
  void RunIterations(const ForStmt& loop, const ForValues& values, std::uint64_t begin,
                     std::uint64_t end);
  // The whole loop, its later iterations run on a second thread, when it may (see
  // set_parallel_loops); false, having done nothing, when it may not.
  bool RunLoopInParallel(const ForStmt& loop, const ForValues& values);

  // What a loop's iterations on the second thread put, for the first to place in order.
  struct Recording;
  // Put, on that thread: the object is recorded, not placed or counted.
  void Record(const Object& object, Span span);
  // Put's counting and warning, its placing apart: counts `leaves` shapes and lights (false,
  // failed, past the limit), and notes whether what the 'put' at `span` placed was behind the
  // camera (`behind`, for what is not a light; ignored after the camera moved).
  bool CountPut(std::uint64_t leaves, Span span);
  void NoteBehind(bool behind, Span span);

  bool returning_ = false;  // a 'return' has run: blocks stop until the function call ends
  Value return_value_;

  std::string scene_file_;
  std::unordered_map<std::string, std::size_t> image_ids_;  // resolved path -> Scene::images
  // Path (as resolved, and canonical) and shading ("\n1" smooth, "\n0" flat) -> Scene::meshes.
  std::unordered_map<std::string, std::uint32_t> mesh_ids_;
  const Interner& interner_;
  const Limits& limits_;
  scene::Scene& scene_;
  std::vector<Value> stack_;
  std::size_t frame_base_ = 0;
  std::vector<const CallExpr*> calls_;  // the calls in progress, outermost first
  std::optional<Diagnostic> failure_;
  bool abandoned_ = false;  // failure_ is an Abandon(), not an error
  std::uint64_t steps_ = 0;
  std::uint64_t objects_ = 0;
  // 'put's inside procedures run many times: each is warned about once, at the end, if all
  // it placed was behind the camera (top-level ones run once, and are warned about at once).
  struct PutSite {
    Span span;
    bool all_behind;
  };
  std::unordered_map<std::uint32_t, PutSite> put_sites_;  // node-based: pointers stay valid
  PutSite* last_site_ = nullptr;
  ViewPlane view_;  // of scene_.camera
  std::vector<Diagnostic> warnings_;
  bool camera_after_puts_ = false;  // objects were placed before the camera was set
  int loop_threads_ = 1;
  std::uint64_t parallel_loops_from_ = 0;
  std::size_t loop_stack_bytes_ = 0;
  std::size_t loop_record_bytes_ = 0;
  bool loop_takeover_ = false;
  std::uint64_t parallel_loops_ = 0, second_thread_iterations_ = 0;
  bool in_parallel_loop_ = false;   // running the first part of a loop that has a second thread
  Recording* recording_ = nullptr;  // set on a loop's second thread

  // Open-addressing set of material ids (kNoMaterial = empty), keyed by the material's value:
  // a million distinct textures cost 8 bytes each here, not a map node each.
  std::vector<scene::MaterialId> material_table_;
  // The ids the table gave last, tried before hashing (~0: none yet).
  scene::MaterialId recent_materials_[8] = {~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u};
  std::uint32_t next_recent_ = 0;
};

}  // namespace lancer::lang
