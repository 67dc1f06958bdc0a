// A long top-level 'for' loop on two threads.
//
// The calling thread runs the first half of the iterations as usual. A second Interpreter, on
// a thread of its own, runs the other half into a Recording: the spheres its puts made (their
// materials interned in a table of its own), the other objects, and for each put, in order,
// its span and whether what it placed lies behind the camera. When both halves are done, the
// first thread places what was recorded, in order, as its own Put would have: counting the
// objects against the limit, warning, interning each material, so that the material ids, the
// order of every shape list and the diagnostics are those of one thread.
//
// Only a loop whose iterations read nothing but constants and the frame's locals, change
// nothing but the locals and the objects placed, and take many steps together (Work: iterations
// times the steps of the body, inner loops whose bounds are constants counted whole) runs so:
// lets, puts, ifs and inner loops over arithmetic, built-in functions, vectors, blocks (neither
// meshes nor images, which read files into the scene), transforms and CSG. The second thread
// stops at the first iteration that fails (any run-time error), when what it recorded reaches
// its budget of bytes, or (LoadOptions::parallel_loop_takeover) when the first thread is done
// with its half; what it recorded of the whole iterations before is placed, and the first
// thread runs the rest itself, so that an error is found where one thread finds it, and a slow
// second core holds the loop up by one iteration at most.
// Should the two halves together run past the step limit, nothing recorded is used and the
// first thread runs the second half itself.
#include <algorithm>
#include <atomic>
#include <new>

#include "base/big_stack.h"
#include "base/huge_pages.h"
#include "lang/csg_values.h"
#include "lang/interpreter.h"
#include "lang/properties.h"

namespace lancer::lang {

struct Interpreter::Recording {
  // A put of the second half: a sphere (an index in scene.spheres) or another object (in
  // others).
  struct Event {
    Span span;
    std::uint32_t index;
    bool sphere;
    bool behind;
  };
  LargeVector<Event> events;
  std::vector<Object> others;
  scene::Scene scene;  // its spheres and their materials; the camera of the first thread
  // The iterations recorded whole end here, and took this many steps.
  std::uint64_t completed = 0;
  std::uint64_t steps = 0;
  // The first half failed (the second is of no use), or is done and the first thread takes
  // over: the second thread stops at the end of the iteration it is in.
  std::atomic<bool> stop{false};

  std::size_t Bytes() const {
    return events.size() * sizeof(Event) + others.size() * sizeof(Object) +
           scene.spheres.size() * sizeof(scene::Sphere);
  }
};

namespace {

bool Placeable(const Expr* expr);

bool AllPlaceable(List<Expr*> exprs) {
  for (const Expr* expr : exprs) {
    if (!Placeable(expr)) return false;
  }
  return true;
}

// Whether evaluating `expr` reads nothing but constants and locals and changes nothing.
bool Placeable(const Expr* expr) {
  if (expr == nullptr) return false;
  if (expr->constant) return true;
  switch (expr->kind) {
    case ExprKind::kInteger:
    case ExprKind::kFloat:
    case ExprKind::kBool:
    case ExprKind::kPi:
    case ExprKind::kName:
      return true;
    case ExprKind::kString:
    case ExprKind::kError:
      return false;
    case ExprKind::kUnary:
      return Placeable(static_cast<const UnaryExpr*>(expr)->operand);
    case ExprKind::kBinary: {
      const auto* binary = static_cast<const BinaryExpr*>(expr);
      return Placeable(binary->left) && Placeable(binary->right);
    }
    case ExprKind::kCall: {
      // A user function may recurse deeply (the calling thread's stack is measured for it).
      const auto* call = static_cast<const CallExpr*>(expr);
      return call->procedure == nullptr && IsBuiltinFunction(call->name) &&
             AllPlaceable(call->arguments);
    }
    case ExprKind::kObject: {
      const auto* object = static_cast<const ObjectExpr*>(expr);
      if (object->object == ObjectKind::kMesh || object->object == ObjectKind::kCamera)
        return false;
      for (const Property& property : object->properties) {
        if (property.name == kSymImage || property.name == kSymFile) return false;
        if (!AllPlaceable(property.values)) return false;
      }
      return true;
    }
    case ExprKind::kTransform: {
      const auto* transform = static_cast<const TransformExpr*>(expr);
      return Placeable(transform->target) && AllPlaceable(transform->by);
    }
    case ExprKind::kCsg:
      return AllPlaceable(static_cast<const CsgExpr*>(expr)->operands);
    case ExprKind::kVector: {
      const auto* vector = static_cast<const VectorExpr*>(expr);
      return Placeable(vector->components[0]) && Placeable(vector->components[1]) &&
             Placeable(vector->components[2]);
    }
    case ExprKind::kComponent:
      return Placeable(static_cast<const ComponentExpr*>(expr)->target);
  }
  return false;
}

// How many iterations a loop whose bounds are constants makes; 1 when they are not (or its
// step is 0, which fails).
double Iterations(const ForStmt& loop) {
  if (!loop.from->constant || !loop.to->constant || (loop.step && !loop.step->constant)) return 1;
  const Value step = loop.step ? *loop.step->constant : Value::Int(1);
  if (loop.type == Type::kInt ? step.integer == 0 : step.AsNumber() == 0) return 1;
  return static_cast<double>(
      ValuesOf(loop.type, *loop.from->constant, *loop.to->constant, step).count);
}

// The steps that running `statements` takes (about: the longer branch of each 'if', inner
// loops whose bounds are not constants once), or -1 when it reads anything but constants and
// locals or changes anything but the locals and the objects placed.
double Work(List<Stmt*> statements) {
  double work = 0;
  for (const Stmt* statement : statements) {
    switch (statement->kind) {
      case StmtKind::kLet:
        if (!Placeable(static_cast<const LetStmt*>(statement)->value)) return -1;
        work += 1;
        break;
      case StmtKind::kPut:
        if (!Placeable(static_cast<const PutStmt*>(statement)->value)) return -1;
        work += 1;
        break;
      case StmtKind::kIf: {
        const auto* branch = static_cast<const IfStmt*>(statement);
        const double then_work = Work(branch->then_branch), else_work = Work(branch->else_branch);
        if (!Placeable(branch->condition) || then_work < 0 || else_work < 0) return -1;
        work += 1 + std::max(then_work, else_work);
        break;
      }
      case StmtKind::kFor: {
        const auto* loop = static_cast<const ForStmt*>(statement);
        const double body = Work(loop->body);
        if (!Placeable(loop->from) || !Placeable(loop->to) ||
            (loop->step && !Placeable(loop->step)) || body < 0)
          return -1;
        work += 1 + Iterations(*loop) * (1 + body);
        break;
      }
      default:  // calls, the camera, the ambient light, the background, return, include
        return -1;
    }
  }
  return work;
}

}  // namespace

void Interpreter::Record(const Object& object, Span span) {
  Recording& recording = *recording_;
  const bool behind = !camera_after_puts_ && !std::holds_alternative<scene::Light>(object.shape) &&
                      BehindCamera(object, view_);
  if (const auto* sphere = std::get_if<scene::Sphere>(&object.shape)) {
    scene::Sphere placed = *sphere;
    placed.material = Intern(object.material);
    recording.events.push_back(
        {span, static_cast<std::uint32_t>(recording.scene.spheres.size()), true, behind});
    recording.scene.spheres.push_back(placed);
    return;
  }
  recording.events.push_back(
      {span, static_cast<std::uint32_t>(recording.others.size()), false, behind});
  recording.others.push_back(object);
}

bool Interpreter::RunLoopInParallel(const ForStmt& loop, const ForValues& values) {
  if (loop_threads_ < 2 || recording_ || in_parallel_loop_ || !calls_.empty() ||
      parallel_loops_from_ == 0 || values.count < 2)
    return false;
  const double work = Work(loop.body);
  if (work < 0 ||
      static_cast<double>(values.count) * (1 + work) < static_cast<double>(parallel_loops_from_))
    return false;
  // The first thread also places what the second recorded (on the 10^6 loop of
  // docs/performance.md, 12 ms after halves of 116 and 110 ms): it takes a little more.
  const std::uint64_t middle = values.count / 2 + values.count / 64;
  Recording recording;
  recording.scene.camera = scene_.camera;
  recording.completed = middle;
  Interpreter second(interner_, limits_, recording.scene);
  second.stack_ = stack_;
  second.frame_base_ = frame_base_;
  second.camera_after_puts_ = camera_after_puts_;
  second.recording_ = &recording;
  // Address space, in huge pages (base/huge_pages.h): filled without a copy as it grows.
  const std::uint64_t recorded =
      std::min<std::uint64_t>(values.count - middle, loop_record_bytes_ / 64 + 1);
  recording.scene.spheres.reserve(recorded);
  recording.events.reserve(recorded);
  scene_.spheres.reserve(scene_.spheres.size() + 2 * recorded);
  const bool ran = RunBeside(
      loop_stack_bytes_,
      [&] {
        for (std::uint64_t k = middle; k < values.count; ++k) {
          if (recording.stop.load(std::memory_order_relaxed) ||
              recording.Bytes() >= loop_record_bytes_)
            return;
          const std::size_t events = recording.events.size(), others = recording.others.size(),
                            spheres = recording.scene.spheres.size();
          bool failed = true;
          try {
            second.RunIterations(loop, values, k, k + 1);
            failed = second.failure_.has_value();
          } catch (const std::bad_alloc&) {
          }
          if (failed) {
            // The failed iteration is the first thread's to run again (and report).
            recording.events.resize(events);
            recording.others.resize(others);
            recording.scene.spheres.resize(spheres);
            return;
          }
          recording.completed = k + 1;
          recording.steps = second.steps_;
        }
      },
      [&] {
        in_parallel_loop_ = true;
        RunIterations(loop, values, 0, middle);
        in_parallel_loop_ = false;
        if (failure_ || loop_takeover_) recording.stop.store(true, std::memory_order_relaxed);
      });
  if (!ran) return false;
  if (failure_) return true;
  if (recording.steps > limits_.max_steps - std::min(steps_, limits_.max_steps)) {
    RunIterations(loop, values, middle, values.count);
    return true;
  }
  // Each material of the second half is interned when first used, in the order of the puts,
  // as one thread would have interned it.
  constexpr scene::MaterialId kUnmapped = ~scene::MaterialId{0};
  std::vector<scene::MaterialId> materials(recording.scene.materials.size(), kUnmapped);
  for (const Recording::Event& event : recording.events) {
    if (!event.sphere) {
      Put(recording.others[event.index], event.span);
      if (failure_) return true;
      continue;
    }
    if (!CountPut(1, event.span)) return true;
    NoteBehind(event.behind, event.span);
    scene::Sphere placed = recording.scene.spheres[event.index];
    scene::MaterialId& id = materials[placed.material];
    if (id == kUnmapped) id = Intern(recording.scene.materials[placed.material]);
    placed.material = id;
    scene_.spheres.push_back(placed);
  }
  steps_ += recording.steps;
  ++parallel_loops_;
  second_thread_iterations_ += recording.completed - middle;
  RunIterations(loop, values, recording.completed, values.count);
  return true;
}

}  // namespace lancer::lang
