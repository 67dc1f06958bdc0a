#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "shapes/mesh.h"

namespace lancer::lang {

// Why an OBJ file gave no mesh.
enum class ObjFailure {
  kNone,
  kFile,    // cannot be opened or read (missing, a folder, no permission)
  kBroken,  // an index is 0 or not a number, or out of range; a coordinate is not finite
  kEmpty,   // no triangle with an area
};

// What reading an OBJ file gave: the mesh, or the failure and its message.
struct ObjResult {
  std::optional<shapes::Mesh> mesh;
  ObjFailure failure = ObjFailure::kNone;
  std::string error;            // "line 7: …", "No such file or directory", …
  std::size_t triangles = 0;    // triangles the faces made (after triangulation)
  std::size_t degenerate = 0;   // of them, left out for having no area
  std::size_t short_faces = 0;  // faces of fewer than three vertices, left out
};

// Reads a Wavefront OBJ file into one mesh (every group and object of the file together;
// materials, texture coordinates, lines and points are ignored), parsed by tinyobjloader.
// Faces of more than three vertices are triangulated (ear clipping: concave ones too). With
// `smooth`, the file's vertex normals are used when every corner has one, else area-weighted vertex
// normals are computed; without, the mesh has no normals. Degenerate triangles are left out and
// counted.
ObjResult ReadObjMesh(const std::string& path, bool smooth);

}  // namespace lancer::lang
