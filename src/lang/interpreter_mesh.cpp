// The mesh block's file: read once per file and shading (tinyobjloader, lang/obj_file), then
// instanced however many times it is put.
#include <filesystem>
#include <system_error>

#include "lang/interpreter.h"
#include "lang/obj_file.h"
#include "lang/paths.h"

namespace lancer::lang {

bool Interpreter::EvaluateMesh(const ObjectExpr& block, Object& object) {
  auto& mesh = std::get<MeshObject>(object.shape);
  for (const Property& property : block.properties) {
    if (property.name != kSymFile) continue;
    const std::optional<std::uint32_t> id = LoadMesh(*property.values[0], mesh.instance.smooth);
    if (!id) return false;
    const shapes::Mesh& loaded = *scene_.meshes[*id];
    mesh.instance.mesh = *id;
    mesh.bounds = loaded.bounds;
    mesh.closed = loaded.closed;
    return true;
  }
  Abandon();  // the checker reported the missing 'file'
  return false;
}

std::optional<std::uint32_t> Interpreter::LoadMesh(const Expr& file, bool smooth) {
  const Value name = Evaluate(file);
  if (failure_) return std::nullopt;
  const std::string written(interner_.Name(name.text));
  const std::string path = ResolveFromScene(scene_file_, written);
  const char* shading = smooth ? "\n1" : "\n0";
  // A put in a loop names the same path each time: found without touching the file system.
  const std::string named = path + shading;
  if (const auto known = mesh_ids_.find(named); known != mesh_ids_.end()) return known->second;
  // The same file by another name (../models/a.obj, a link) is the same mesh.
  std::error_code error;
  std::string key = std::filesystem::weakly_canonical(path, error).string();
  if (error) key = path;
  key += shading;
  if (const auto known = mesh_ids_.find(key); known != mesh_ids_.end()) {
    mesh_ids_.emplace(named, known->second);
    return known->second;
  }
  ObjResult result = ReadObjMesh(path, smooth);
  if (!result.mesh) {
    const bool empty = result.failure == ObjFailure::kEmpty;
    Fail(empty ? DiagnosticKind::MeshEmpty : DiagnosticKind::MeshFile, file.span,
         (empty ? "mesh '" + written + "' has no triangle: "
                : "cannot read mesh '" + written + "': ") +
             result.error);
    return std::nullopt;
  }
  if (result.degenerate > 0 || result.short_faces > 0) {
    std::string what;
    if (result.degenerate > 0)
      what = std::to_string(result.degenerate) + " of its " + std::to_string(result.triangles) +
             (result.degenerate == 1 ? " triangles has no area" : " triangles have no area");
    if (result.short_faces > 0)
      what += std::string(what.empty() ? "" : ", ") + std::to_string(result.short_faces) +
              (result.short_faces == 1 ? " face has" : " faces have") +
              " fewer than three vertices";
    warnings_.push_back({DiagnosticKind::MeshDegenerate,
                         Severity::Warning,
                         file.span,
                         "mesh '" + written + "': " + what + "; they are left out",
                         {}});
  }
  const auto id = static_cast<std::uint32_t>(scene_.meshes.size());
  scene_.meshes.push_back(std::make_shared<const shapes::Mesh>(std::move(*result.mesh)));
  mesh_ids_.emplace(std::move(key), id);
  mesh_ids_.emplace(named, id);
  return id;
}

}  // namespace lancer::lang
