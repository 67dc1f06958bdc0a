#include "lang/obj_file.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>
#include <vector>

namespace lancer::lang {
namespace {

ObjResult Failure(ObjFailure failure, std::string error) {
  ObjResult result;
  result.failure = failure;
  result.error = std::move(error);
  return result;
}

// tinyobjloader's error, reworded in Lancer's style with its line number first:
// "Failed parse `f' line(e.g. zero value for face index. line 7.)" -> "line 7: …".
std::string Reworded(std::string_view error) {
  while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.remove_suffix(1);
  const std::size_t at = error.rfind("line ");
  std::string line;
  if (at != std::string_view::npos) {
    for (std::size_t i = at + 5; i < error.size() && std::isdigit(error[i]) != 0; ++i)
      line += error[i];
  }
  std::string what;
  for (const char statement : {'f', 'l', 'p'}) {
    if (error.find(std::string("`") + statement + "' line") != std::string_view::npos)
      what = std::string("an index of this '") + statement +
             "' statement is 0 or not a number (OBJ indices count from 1, or back from -1)";
  }
  if (what.empty()) what = std::string(error);
  return line.empty() ? what : "line " + line + ": " + what;
}

// Copies the corners of every triangle (all shapes of the file) into the mesh, checking each
// index; on a bad one returns false with *error set.
bool CopyIndices(const tinyobj::attrib_t& attrib, const std::vector<tinyobj::shape_t>& shapes,
                 shapes::Mesh* mesh, bool* all_normals, std::string* error) {
  const auto vertices = static_cast<long long>(attrib.vertices.size() / 3);
  const auto normals = static_cast<long long>(attrib.normals.size() / 3);
  std::size_t corners = 0;
  for (const tinyobj::shape_t& shape : shapes) corners += shape.mesh.indices.size();
  mesh->indices.reserve(corners);
  mesh->normal_refs.reserve(corners);
  *all_normals = true;
  for (const tinyobj::shape_t& shape : shapes) {
    for (const tinyobj::index_t& index : shape.mesh.indices) {
      if (index.vertex_index < 0 || index.vertex_index >= vertices) {
        *error = index.vertex_index < 0
                     ? "a face counts back past the first vertex (a negative index too large)"
                     : "a face refers to vertex " + std::to_string(index.vertex_index + 1LL) +
                           ", but the file defines " + std::to_string(vertices) + " vertices";
        return false;
      }
      if (index.normal_index >= normals) {
        *error = "a face refers to normal " + std::to_string(index.normal_index + 1LL) +
                 ", but the file defines " + std::to_string(normals) + " normals";
        return false;
      }
      *all_normals = *all_normals && index.normal_index >= 0;
      mesh->indices.push_back(static_cast<std::uint32_t>(index.vertex_index));
      mesh->normal_refs.push_back(static_cast<std::uint32_t>(std::max(index.normal_index, 0)));
    }
  }
  return true;
}

// Leaves out the triangles with no area; returns how many.
std::size_t DropDegenerate(shapes::Mesh* mesh) {
  std::size_t kept = 0;
  const std::size_t count = mesh->TriangleCount();
  for (std::size_t i = 0; i < count; ++i) {
    if (shapes::IsDegenerate(*mesh, i)) continue;
    for (int k = 0; k < 3; ++k) {
      mesh->indices[3 * kept + k] = mesh->indices[3 * i + k];
      mesh->normal_refs[3 * kept + k] = mesh->normal_refs[3 * i + k];
    }
    ++kept;
  }
  mesh->indices.resize(3 * kept);
  mesh->normal_refs.resize(3 * kept);
  return count - kept;
}

// The file's normals, made unit length (a zero one stays zero: the shading normal falls back
// to the flat one there).
std::vector<float> UnitNormals(std::vector<float> normals) {
  for (std::size_t n = 0; n + 2 < normals.size(); n += 3) {
    const double length =
        std::sqrt(double{normals[n]} * normals[n] + double{normals[n + 1]} * normals[n + 1] +
                  double{normals[n + 2]} * normals[n + 2]);
    if (!(length > 0) || !std::isfinite(length)) {
      normals[n] = normals[n + 1] = normals[n + 2] = 0;
      continue;
    }
    for (int k = 0; k < 3; ++k) normals[n + k] = static_cast<float>(normals[n + k] / length);
  }
  return normals;
}

// How many faces of fewer than three vertices tinyobjloader skipped (it warns once for each).
std::size_t ShortFaces(std::string_view warnings) {
  std::size_t count = 0;
  for (std::size_t at = warnings.find("Degenerated face"); at != std::string_view::npos;
       at = warnings.find("Degenerated face", at + 1))
    ++count;
  return count;
}

}  // namespace

ObjResult ReadObjMesh(const std::string& path, bool smooth) {
  std::error_code code;
  if (std::filesystem::is_directory(path, code)) return Failure(ObjFailure::kFile, "is a folder");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) return Failure(ObjFailure::kFile, std::strerror(errno));
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warnings, error;
  // No material reader: 'mtllib' and 'usemtl' are ignored (one texture for the whole mesh).
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warnings, &error, &stream, nullptr,
                        /*triangulate=*/true, /*default_vcols_fallback=*/false))
    return Failure(ObjFailure::kBroken, Reworded(error));
  if (stream.bad()) return Failure(ObjFailure::kFile, std::strerror(errno));
  for (std::size_t i = 0; i < attrib.vertices.size(); ++i) {
    if (!std::isfinite(attrib.vertices[i]))
      return Failure(ObjFailure::kBroken, "vertex " + std::to_string(i / 3 + 1) +
                                              " has a coordinate that is not a finite float");
  }
  ObjResult result;
  shapes::Mesh mesh;
  bool all_normals = false;
  if (!CopyIndices(attrib, shapes, &mesh, &all_normals, &error))
    return Failure(ObjFailure::kBroken, error);
  mesh.positions = std::move(attrib.vertices);
  result.triangles = mesh.TriangleCount();
  result.degenerate = DropDegenerate(&mesh);
  result.short_faces = ShortFaces(warnings);
  if (mesh.TriangleCount() == 0) {
    result.failure = ObjFailure::kEmpty;
    if (result.triangles > 0) {
      result.error =
          "every one of its " + std::to_string(result.triangles) + " triangles has no area";
    } else {
      result.error = result.short_faces > 0 ? "its faces all have fewer than three vertices"
                                            : "the file has no faces";
    }
    return result;
  }
  if (!smooth) {
    mesh.normal_refs.clear();
    mesh.normal_refs.shrink_to_fit();
  } else if (all_normals) {
    mesh.normals = UnitNormals(std::move(attrib.normals));
  } else {
    ComputeVertexNormals(mesh);
  }
  Finish(mesh);
  result.mesh = std::move(mesh);
  return result;
}

}  // namespace lancer::lang
