#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "geometry/bounds.h"
#include "geometry/vec3.h"

namespace lancer::shapes {

// A triangle mesh in its own coordinates, stored once however many times it is put: float
// vertex positions, three vertex indices per triangle, and (for smooth shading) one normal
// index per triangle corner.
struct Mesh {
  std::vector<float> positions;            // x, y, z per vertex
  std::vector<std::uint32_t> indices;      // 3 per triangle, into the vertices
  std::vector<float> normals;              // x, y, z per normal (unit length)
  std::vector<std::uint32_t> normal_refs;  // 3 per triangle, into normals; empty when none
  Bounds bounds;                           // of the vertices in use
  bool closed = false;  // every edge is shared by exactly two triangles: it bounds a solid

  std::size_t TriangleCount() const { return indices.size() / 3; }
  Vec3 Vertex(std::uint32_t v) const {
    return {positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]};
  }
  // The three corners of triangle i.
  void Corners(std::size_t i, Vec3* a, Vec3* b, Vec3* c) const {
    *a = Vertex(indices[3 * i]);
    *b = Vertex(indices[3 * i + 1]);
    *c = Vertex(indices[3 * i + 2]);
  }
  // The shading normal at barycentric (u, v) of triangle i (unit; the flat one without normals).
  Vec3 ShadingNormal(std::size_t i, double u, double v) const;
  // Bytes held by the arrays.
  std::size_t MemoryBytes() const;
};

// Fills in the bounds and the closed flag from the positions and indices.
void Finish(Mesh& mesh);
// Area-weighted vertex normals, for a smooth mesh whose file has none.
void ComputeVertexNormals(Mesh& mesh);
// Whether triangle i has (numerically) no area.
bool IsDegenerate(const Mesh& mesh, std::size_t i);

}  // namespace lancer::shapes
