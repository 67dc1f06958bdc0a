#include "lang/interpreter.h"

#include <cstring>

#include "base/big_stack.h"
#include "base/huge_pages.h"
#include "lang/csg_values.h"
#include "lang/image_file.h"
#include "lang/operations.h"
#include "lang/paths.h"
#include "lang/properties.h"

namespace lancer::lang {
namespace {

// A checked block has each of its properties once; no kind has more than this.
constexpr std::size_t kMaxProperties = 32;

// Stack kept free below the deepest call, for the work of reporting the error.
constexpr std::size_t kStackReserve = 256 * 1024;

// How many calls on the way to a run-time error get a note of their own.
constexpr std::size_t kInnermostCallNotes = 3;

constexpr scene::MaterialId kNoMaterial = ~scene::MaterialId{0};

std::uint64_t Mix(std::uint64_t x) {
  // splitmix64's finaliser: every input bit moves every output bit.
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::uint64_t HashMaterial(const scene::Material& m) {
  const double fields[] = {m.kd,
                           m.ks,
                           m.phong,
                           m.reflect,
                           m.color.x,
                           m.color.y,
                           m.color.z,
                           m.transparency,
                           m.ior,
                           static_cast<double>(m.pattern.kind),
                           m.pattern.to_object.offset.x,
                           m.pattern.to_object.offset.y,
                           m.pattern.to_object.offset.z};
  // One multiply per field and one full mix at the end (a million materials are hashed as they
  // are put). Adding 0 makes -0 hash as 0, which it equals.
  std::uint64_t hash = 0;
  for (double field : fields) {
    const double positive_zero = field + 0.0;
    std::uint64_t bits;
    std::memcpy(&bits, &positive_zero, sizeof bits);
    hash = (hash ^ bits) * 0x9e3779b97f4a7c15ull;
  }
  return Mix(hash);
}

// Material equality for interning, cheap on the common case: without a pattern, the pattern's
// fields are all at their defaults (the transforms leave them alone), so they need no compare.
bool SameMaterial(const scene::Material& a, const scene::Material& b) {
  return a.kd == b.kd && a.ks == b.ks && a.phong == b.phong && a.reflect == b.reflect &&
         a.color == b.color && a.transparency == b.transparency && a.ior == b.ior &&
         a.fresnel == b.fresnel && a.pattern.kind == b.pattern.kind &&
         (a.pattern.kind == scene::PatternKind::kNone || a.pattern == b.pattern);
}

}  // namespace

Interpreter::Interpreter(const Interner& interner, const Limits& limits, scene::Scene& scene)
    : interner_(interner), limits_(limits), scene_(scene), view_(ViewPlaneOf(scene.camera)) {}

void Interpreter::Fail(DiagnosticKind kind, Span span, std::string message) {
  if (failure_) return;
  failure_ = Diagnostic{kind, Severity::Error, span, std::move(message), {}};
  Diagnostic& failure = *failure_;
  // Innermost calls first, then the outermost one, which the user wrote at the top level.
  const std::size_t depth = calls_.size();
  for (std::size_t i = 0; i < depth && i < kInnermostCallNotes; ++i) {
    const CallExpr& call = *calls_[depth - 1 - i];
    failure.notes.push_back(
        {call.span, "in this call to '" + std::string(interner_.Name(call.name)) + "'"});
  }
  if (depth > kInnermostCallNotes) {
    const CallExpr& outermost = *calls_.front();
    const std::size_t hidden = depth - kInnermostCallNotes - 1;
    std::string message = "in this call to '" + std::string(interner_.Name(outermost.name)) + "'";
    if (hidden > 0) {
      message += " (" + std::to_string(hidden) + (hidden == 1 ? " call" : " calls") +
                 " in between not shown)";
    }
    failure.notes.push_back({outermost.span, std::move(message)});
  }
}

bool Interpreter::Step(Span span) {
  if (++steps_ <= limits_.max_steps) return true;
  Fail(DiagnosticKind::TooManySteps, span,
       "the scene ran for more than " + std::to_string(limits_.max_steps) +
           " steps; is a recursion missing its base case? (raise the limit with --max-steps)");
  return false;
}

void Interpreter::Abandon() {
  if (failure_) return;
  failure_ = Diagnostic{};
  abandoned_ = true;
}

std::optional<Diagnostic> Interpreter::Run(const Stmt& statement) {
  Execute(statement);
  return EndStatement();
}

std::optional<Diagnostic> Interpreter::RunPut(const Object& object, Span statement, Span value) {
  if (Step(statement)) Put(object, value);
  return EndStatement();
}

std::optional<Diagnostic> Interpreter::EndStatement() {
  if (!failure_) return std::nullopt;
  if (abandoned_) {
    abandoned_ = false;
    failure_.reset();
    calls_.clear();
    stack_.clear();
    frame_base_ = 0;
    return std::nullopt;
  }
  // A failure unwinds by returning (no exception: unwinding a very deep stack is slow, and
  // sanitizers mis-handle it); every frame has been popped on the way.
  std::optional<Diagnostic> failure = std::move(failure_);
  failure_.reset();
  calls_.clear();
  stack_.clear();
  frame_base_ = 0;
  return failure;
}

void Interpreter::ExecuteBlock(List<Stmt*> statements) {
  for (const Stmt* statement : statements) {
    Execute(*statement);
    if (failure_ || returning_) return;
  }
}

void Interpreter::Execute(const Stmt& statement) {
  if (!Step(statement.span)) return;
  switch (statement.kind) {
    case StmtKind::kLet: {
      const auto& let = static_cast<const LetStmt&>(statement);
      Value value = Evaluate(*let.value);
      if (failure_) return;
      // A top-level value is a constant the checker has already computed and hands to every
      // use of the name: only locals need storing.
      if (let.slot.scope == Slot::Scope::kLocal)
        stack_[frame_base_ + let.slot.index] = std::move(value);
      return;
    }
    case StmtKind::kPut: {
      const auto& put = static_cast<const PutStmt&>(statement);
      if (put.value->kind == ExprKind::kObject && !put.value->constant) {
        return PutBlock(static_cast<const ObjectExpr&>(*put.value), put.value->span);
      }
      const Value value = Evaluate(*put.value);
      if (failure_) return;
      Put(*value.object, put.value->span);
      return;
    }
    case StmtKind::kCall:
      Call(*static_cast<const CallStmt&>(statement).call);
      return;
    case StmtKind::kIf: {
      const auto& branch = static_cast<const IfStmt&>(statement);
      // A bool, not the Value: nothing with a destructor may stay on this frame while the
      // branch runs, or every level of a recursion pays for it in stack.
      const bool condition = Evaluate(*branch.condition).boolean;
      if (failure_) return;
      ExecuteBlock(condition ? branch.then_branch : branch.else_branch);
      return;
    }
    case StmtKind::kAmbient:
    case StmtKind::kBackground:
      ExecuteAmbient(static_cast<const AmbientStmt&>(statement));
      return;
    case StmtKind::kCamera:
      EvaluateCamera(*static_cast<const CameraStmt&>(statement).block);
      return;
    case StmtKind::kFor:
      ExecuteFor(static_cast<const ForStmt&>(statement));
      return;
    case StmtKind::kReturn:
      return_value_ = Evaluate(*static_cast<const ReturnStmt&>(statement).value);
      returning_ = !failure_;
      return;
    case StmtKind::kInclude:
      return;  // LoadScene has read the file
  }
}

void Interpreter::ExecuteAmbient(const AmbientStmt& ambient) {
  double values[3];
  for (std::uint32_t i = 0; i < ambient.values.size; ++i) {
    values[i] = EvaluateNumber(*ambient.values[i]);
    if (failure_) return;
    auto error = ambient.kind == StmtKind::kBackground
                     ? CheckPropertyValue(ObjectKind::kCamera, kSymColor, interner_, values[i])
                     : CheckAmbientValue(values[i]);
    if (error) return Fail(error->kind, ambient.values[i]->span, error->message);
  }
  if (ambient.kind == StmtKind::kBackground) {
    scene_.background = Vec3{values[0], values[1], values[2]} / 255.0;
    return;
  }
  scene_.ambient = ambient.values.size == 3 ? Vec3{values[0], values[1], values[2]}
                                            : Vec3{values[0], values[0], values[0]};
}

void Interpreter::FailTooDeep(const CallExpr& call, bool out_of_stack) {
  if (out_of_stack) {
    return Fail(DiagnosticKind::RecursionTooDeep, call.span,
                "the recursion has used up the stack reserved for it after " +
                    std::to_string(calls_.size()) +
                    " calls in progress; is a recursion missing its base case?");
  }
  Fail(
      DiagnosticKind::RecursionTooDeep, call.span,
      "more than " + std::to_string(limits_.max_recursion_depth) +
          " calls in progress at once; is a recursion missing its base case? (raise the limit with "
          "--max-recursion)");
}

void Interpreter::Call(const CallExpr& call) {
  // A call into a definition that failed (reported where it is) ends this statement quietly.
  if (!call.procedure || call.procedure->faulty) return Abandon();
  const ProcDecl& procedure = *call.procedure;
  if (StackLeft() < kStackReserve) return FailTooDeep(call, /*out_of_stack=*/true);
  if (calls_.size() >= limits_.max_recursion_depth)
    return FailTooDeep(call, /*out_of_stack=*/false);
  const std::size_t base = stack_.size();
  // Arguments are evaluated in the caller's frame, then become the callee's first slots.
  stack_.resize(base + procedure.frame_size);
  for (std::uint32_t i = 0; i < call.arguments.size; ++i) {
    Value argument = Evaluate(*call.arguments[i]);
    if (failure_) {
      stack_.resize(base);
      return;
    }
    if (procedure.parameters[i].type == Type::kFloat && argument.type == Type::kInt) {
      argument = Value::Float(static_cast<double>(argument.integer));
    }
    stack_[base + i] = std::move(argument);
  }
  const std::size_t saved_base = frame_base_;
  frame_base_ = base;
  calls_.push_back(&call);
  ExecuteBlock(procedure.body);
  calls_.pop_back();
  frame_base_ = saved_base;
  stack_.resize(base);
}

scene::MaterialId Interpreter::Intern(const scene::Material& material) {
  std::vector<scene::Material>& materials = scene_.materials;
  // Neighbouring objects often share a texture.
  if (!materials.empty() && SameMaterial(materials.back(), material)) {
    return static_cast<scene::MaterialId>(materials.size() - 1);
  }
  // Or one of the last few (a scene's textures often come round in turn). Equal materials
  // have one id (equal ones hash alike), so this finds the id the table would.
  for (const scene::MaterialId id : recent_materials_) {
    if (id != kNoMaterial && SameMaterial(materials[id], material)) return id;
  }
  const scene::MaterialId id = InternInTable(material);
  recent_materials_[next_recent_++ % std::size(recent_materials_)] = id;
  return id;
}

scene::MaterialId Interpreter::InternInTable(const scene::Material& material) {
  std::vector<scene::Material>& materials = scene_.materials;
  if ((materials.size() + 1) * 2 > material_table_.size()) {
    // Grow to keep the table at most half full, and re-insert every id.
    material_table_.assign(std::max<std::size_t>(64, material_table_.size() * 2), kNoMaterial);
    const std::size_t mask = material_table_.size() - 1;
    for (scene::MaterialId id = 0; id < materials.size(); ++id) {
      std::size_t slot = HashMaterial(materials[id]) & mask;
      while (material_table_[slot] != kNoMaterial) slot = (slot + 1) & mask;
      material_table_[slot] = id;
    }
  }
  const std::size_t mask = material_table_.size() - 1;
  std::size_t slot = HashMaterial(material) & mask;
  while (material_table_[slot] != kNoMaterial) {
    if (SameMaterial(materials[material_table_[slot]], material)) return material_table_[slot];
    slot = (slot + 1) & mask;
  }
  const auto id = static_cast<scene::MaterialId>(materials.size());
  material_table_[slot] = id;
  materials.push_back(material);
  return id;
}

std::vector<Diagnostic> Interpreter::TakeWarnings() {
  if (camera_after_puts_) {
    std::erase_if(warnings_,
                  [](const Diagnostic& d) { return d.kind == DiagnosticKind::BehindCamera; });
  } else {
    for (const auto& [begin, site] : put_sites_) {
      if (site.all_behind) WarnBehind(site.span);
    }
  }
  put_sites_.clear();
  last_site_ = nullptr;
  return std::move(warnings_);
}

void Interpreter::WarnBehind(Span span) {
  const scene::Camera& camera = scene_.camera;
  const bool seed = camera.position == Vec3{0, 0, 0} && camera.look_at == Vec3{0, 0, 1};
  const auto point = [](const Vec3& v) {
    return FormatNumber(Value::Float(v.x)) + ", " + FormatNumber(Value::Float(v.y)) + ", " +
           FormatNumber(Value::Float(v.z));
  };
  const std::string looks =
      seed ? "looks along +z from the origin"
           : "looks from " + point(camera.position) + " toward " + point(camera.look_at);
  warnings_.push_back({DiagnosticKind::BehindCamera,
                       Severity::Warning,
                       span,
                       "what this 'put' places is entirely behind the camera, which " + looks +
                           ": it cannot be seen",
                       {}});
}

bool Interpreter::CountPut(std::uint64_t leaves, Span span) {
  objects_ += leaves;
  if (objects_ <= limits_.max_objects) return true;
  Fail(DiagnosticKind::TooManyObjects, span,
       "the scene puts more than " + std::to_string(limits_.max_objects) +
           " shapes and lights (raise the limit with --max-objects)");
  return false;
}

void Interpreter::NoteBehind(bool behind, Span span) {
  if (camera_after_puts_) return;
  if (calls_.empty()) {
    if (behind) WarnBehind(span);
  } else if (last_site_ && last_site_->span.begin == span.begin) {
    // A recursion usually puts from the same place again and again.
    last_site_->all_behind = last_site_->all_behind && behind;
  } else {
    auto [site, added] = put_sites_.try_emplace(span.begin, PutSite{span, behind});
    site->second.all_behind = site->second.all_behind && behind;
    last_site_ = &site->second;
  }
}

void Interpreter::Put(const Object& object, Span span) {
  if (recording_) return Record(object, span);
  if (!CountPut(LeafCount(object), span)) return;
  if (!camera_after_puts_ && !std::holds_alternative<scene::Light>(object.shape))
    NoteBehind(BehindCamera(object, view_), span);
  if (const auto* sphere = std::get_if<scene::Sphere>(&object.shape)) {
    // The common case, without PlaceObject's dispatch (as it places a sphere).
    scene::Sphere placed = *sphere;
    placed.material = Intern(object.material);
    scene_.spheres.push_back(placed);
    return;
  }
  PlaceObject(object, scene_, [this](const scene::Material& material) { return Intern(material); });
}

Value Interpreter::Evaluate(const Expr& expr) {
  if (expr.constant) return *expr.constant;
  switch (expr.kind) {
    case ExprKind::kName:
      // Only locals get here: every top-level value is known while checking, so a name bound
      // at the top level always carries its constant.
      return stack_[frame_base_ + static_cast<const NameExpr&>(expr).slot.index];
    case ExprKind::kUnary: {
      const auto& unary = static_cast<const UnaryExpr&>(expr);
      const Value operand = Evaluate(*unary.operand);
      if (failure_) return {};
      Value result;
      if (auto error = ApplyUnary(unary.op, operand, result))
        Fail(error->kind, expr.span, error->message);
      return result;
    }
    case ExprKind::kBinary: {
      const auto& binary = static_cast<const BinaryExpr&>(expr);
      // Arithmetic on numbers: without Values for the operands (interpreter_numbers.cpp).
      if (binary.op >= Operator::kAdd && binary.op <= Operator::kDivide) {
        if (expr.type == Type::kInt) return Value::Int(EvaluateInteger(expr));
        if (expr.type == Type::kFloat) return Value::Float(EvaluateNumber(expr));
      }
      const Value left = Evaluate(*binary.left);
      if (failure_) return {};
      // 'and' and 'or' evaluate their right operand only when it decides.
      if (binary.op == Operator::kAnd && !left.boolean) return Value::Bool(false);
      if (binary.op == Operator::kOr && left.boolean) return Value::Bool(true);
      const Value right = Evaluate(*binary.right);
      if (failure_) return {};
      Value result;
      if (auto error = ApplyBinary(binary.op, left, right, result))
        Fail(error->kind, expr.span, error->message);
      return result;
    }
    case ExprKind::kCall: {
      const auto& call = static_cast<const CallExpr&>(expr);
      if (call.procedure && !call.procedure->faulty) return CallFunction(call);
      // A user function whose definition failed (reported there): the statement ends quietly.
      if (call.procedure || !IsBuiltinFunction(call.name)) {
        Abandon();
        return {};
      }
      return EvaluateBuiltin(call);
    }
    case ExprKind::kObject:
      return EvaluateObject(static_cast<const ObjectExpr&>(expr));
    case ExprKind::kTransform:
      return EvaluateTransform(static_cast<const TransformExpr&>(expr));
    case ExprKind::kCsg:
      return EvaluateCsg(static_cast<const CsgExpr&>(expr));
    case ExprKind::kVector:
      return EvaluateVector(static_cast<const VectorExpr&>(expr));
    case ExprKind::kComponent: {
      const auto& component = static_cast<const ComponentExpr&>(expr);
      const Value target = Evaluate(*component.target);
      if (failure_) return {};
      return Value::Float(target.vector[component.index]);
    }
    default:
      break;
  }
  // Literals are always constant; kError never reaches a run (the checker reported it).
  Fail(DiagnosticKind::ExpectedExpression, expr.span, "internal error: unchecked expression");
  return {};
}

double Interpreter::LoadImage(const Expr& file) {
  const Value name = Evaluate(file);
  if (failure_) return 0;
  const std::string path = ResolveFromScene(scene_file_, interner_.Name(name.text));
  const auto [known, added] = image_ids_.try_emplace(path, scene_.images.size());
  if (!added) return static_cast<double>(known->second);
  std::string error;
  std::optional<scene::TextureImage> image = ReadTextureImage(path, &error);
  if (!image) {
    image_ids_.erase(known);
    Fail(DiagnosticKind::ImageFile, file.span,
         "cannot read image '" + std::string(interner_.Name(name.text)) + "': " + error);
    return 0;
  }
  scene_.images.push_back(std::move(*image));
  return static_cast<double>(known->second);
}

std::uint32_t Interpreter::EvaluateProperties(const ObjectExpr& object, PropertyValues* values) {
  std::uint32_t count = 0;
  for (const Property& property : object.properties) {
    PropertyValues& out = values[count++];
    out.name = property.name;
    out.count = static_cast<std::uint8_t>(property.values.size);
    if (property.values.size == 1 && property.values[0]->type == Type::kVector) {
      out.count = 3;
      if (!EvaluateVectorInto(*property.values[0], out.values)) return 0;
      for (int k = 0; k < 3; ++k) {
        if (auto error =
                CheckPropertyValue(object.object, property.name, interner_, out.values[k])) {
          Fail(error->kind, property.values[0]->span, error->message);
          return 0;
        }
      }
      continue;
    }
    if (property.name == kSymImage) {
      out.values[0] = LoadImage(*property.values[0]);
      if (failure_) return 0;
      continue;
    }
    if (property.name == kSymFile) continue;  // a mesh's: read by EvaluateMesh
    for (std::uint32_t k = 0; k < property.values.size; ++k) {
      const Expr& value = *property.values[k];
      if (value.constant) {  // the checker has range-checked it
        out.values[k] = value.constant->AsNumber();
        continue;
      }
      out.values[k] = EvaluateNumber(value);
      if (failure_) return 0;
      if (auto error = CheckPropertyValue(object.object, property.name, interner_, out.values[k])) {
        Fail(error->kind, property.values[k]->span, error->message);
        return 0;
      }
    }
  }
  return count;
}

bool Interpreter::EvaluateBlock(const ObjectExpr& object, PropertyValues* values,
                                std::uint32_t& count) {
  count = EvaluateProperties(object, values);
  if (failure_) return false;
  if (auto error = CheckCombination(object.object, {values, count})) {
    Fail(error->error.kind, PropertySpan(object, error->property), error->error.message);
    return false;
  }
  return true;
}

Value Interpreter::EvaluateObject(const ObjectExpr& object) {
  PropertyValues values[kMaxProperties];
  std::uint32_t count = 0;
  if (!EvaluateBlock(object, values, count)) return {};
  Object built = BuildObject(object.object, {values, count});
  if (object.object == ObjectKind::kMesh && !EvaluateMesh(object, built)) return {};
  return Value::Obj(std::make_shared<const Object>(std::move(built)));
}

void Interpreter::PutBlock(const ObjectExpr& object, Span span) {
  PropertyValues values[kMaxProperties];
  std::uint32_t count = 0;
  if (!EvaluateBlock(object, values, count)) return;
  Object built = BuildObject(object.object, {values, count});
  if (object.object == ObjectKind::kMesh && !EvaluateMesh(object, built)) return;
  Put(built, span);
}

void Interpreter::EvaluateCamera(const ObjectExpr& object) {
  PropertyValues values[kMaxProperties];
  const std::uint32_t count = EvaluateProperties(object, values);
  if (failure_) return;
  if (auto error = CheckCombination(ObjectKind::kCamera, {values, count})) {
    return Fail(error->error.kind, PropertySpan(object, error->property), error->error.message);
  }
  scene_.camera = BuildCamera({values, count});
  view_ = ViewPlaneOf(scene_.camera);
  camera_after_puts_ = camera_after_puts_ || objects_ > 0;
}

Value Interpreter::EvaluateTransform(const TransformExpr& transform) {
  const Value target = Evaluate(*transform.target);
  if (failure_) return {};
  double by[3] = {0, 0, 0};
  std::size_t count = transform.by.size;
  if (transform.by.size == 1 && transform.by[0]->type == Type::kVector) {
    if (!EvaluateVectorInto(*transform.by[0], by)) return {};
    count = 3;
  }
  for (std::uint32_t k = 0; count == transform.by.size && k < transform.by.size; ++k) {
    by[k] = EvaluateNumber(*transform.by[k]);
    if (failure_) return {};
    if (transform.transform == TransformKind::kScale) {
      if (auto error = CheckScaleFactor(by[k])) {
        Fail(error->kind, transform.by[k]->span, error->message);
        return {};
      }
    }
  }
  Object result;
  if (auto error = ApplyTransform(transform.transform, *target.object, {by, count}, result)) {
    Fail(error->kind, transform.keyword_span, error->message);
    return {};
  }
  return Value::Obj(std::make_shared<const Object>(std::move(result)));
}

Value Interpreter::EvaluateCsg(const CsgExpr& csg) {
  std::vector<std::shared_ptr<const Object>> operands;
  operands.reserve(csg.operands.size);
  for (const Expr* operand : csg.operands) {
    Value value = Evaluate(*operand);
    if (failure_) return {};
    if (auto error = CheckCsgOperand(csg.operation, *value.object)) {
      Fail(error->kind, operand->span, error->message);
      return {};
    }
    operands.push_back(std::move(value.object));
  }
  Object result;
  if (auto error = MakeCsg(csg.operation, std::move(operands), limits_.max_objects, result)) {
    Fail(error->kind, csg.keyword_span, error->message);
    return {};
  }
  return Value::Obj(std::make_shared<const Object>(std::move(result)));
}

}  // namespace lancer::lang
