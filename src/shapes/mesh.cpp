#include "shapes/mesh.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace lancer::shapes {

Vec3 Mesh::ShadingNormal(std::size_t i, double u, double v) const {
  if (normal_refs.empty()) {
    Vec3 a, b, c;
    Corners(i, &a, &b, &c);
    return Normalize(Cross(b - a, c - a));
  }
  const auto normal = [&](int corner) {
    const std::uint32_t n = normal_refs[3 * i + corner];
    return Vec3{normals[3 * n], normals[3 * n + 1], normals[3 * n + 2]};
  };
  const Vec3 sum = normal(0) * (1 - u - v) + normal(1) * u + normal(2) * v;
  const double length = Length(sum);
  if (length > 0) return sum / length;
  Vec3 a, b, c;
  Corners(i, &a, &b, &c);
  return Normalize(Cross(b - a, c - a));
}

std::size_t Mesh::MemoryBytes() const {
  return positions.capacity() * sizeof(float) + indices.capacity() * sizeof(std::uint32_t) +
         normals.capacity() * sizeof(float) + normal_refs.capacity() * sizeof(std::uint32_t);
}

void Finish(Mesh& mesh) {
  mesh.bounds = {};
  for (std::uint32_t v : mesh.indices) mesh.bounds.Grow(mesh.Vertex(v));
  // Closed when each undirected edge is used by exactly two triangles. The edges are bucketed
  // by their smaller vertex (a counting sort: linear, where a hash map of a million triangles'
  // edges took a fifth of a second); each bucket is short.
  const std::size_t vertices = mesh.positions.size() / 3;
  std::vector<std::uint32_t> start(vertices + 1, 0);
  const auto edge = [&](std::size_t i, int k) {
    const std::uint32_t a = mesh.indices[3 * i + k], b = mesh.indices[3 * i + (k + 1) % 3];
    return std::pair{std::min(a, b), std::max(a, b)};
  };
  const std::size_t triangles = mesh.TriangleCount();
  for (std::size_t i = 0; i < triangles; ++i)
    for (int k = 0; k < 3; ++k) ++start[edge(i, k).first + 1];
  for (std::size_t v = 0; v < vertices; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1), other(3 * triangles);
  for (std::size_t i = 0; i < triangles; ++i) {
    for (int k = 0; k < 3; ++k) {
      const auto [a, b] = edge(i, k);
      other[fill[a]++] = b;
    }
  }
  mesh.closed = triangles > 0;
  for (std::size_t v = 0; v < vertices && mesh.closed; ++v) {
    const auto first = other.begin() + start[v], last = other.begin() + start[v + 1];
    std::sort(first, last);
    for (auto run = first; run != last && mesh.closed; run += 2)
      mesh.closed = run + 1 != last && run[1] == run[0] && (run + 2 == last || run[2] != run[0]);
  }
}

void ComputeVertexNormals(Mesh& mesh) {
  std::vector<double> sums(mesh.positions.size(), 0.0);
  for (std::size_t i = 0; i < mesh.TriangleCount(); ++i) {
    Vec3 a, b, c;
    mesh.Corners(i, &a, &b, &c);
    // Unnormalised: its length is twice the area, so larger faces weigh more.
    const Vec3 n = Cross(b - a, c - a);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.indices[3 * i + k];
      sums[3 * v] += n.x;
      sums[3 * v + 1] += n.y;
      sums[3 * v + 2] += n.z;
    }
  }
  mesh.normals.resize(sums.size());
  for (std::size_t v = 0; v < sums.size() / 3; ++v) {
    const Vec3 n{sums[3 * v], sums[3 * v + 1], sums[3 * v + 2]};
    const double length = Length(n);
    const Vec3 unit = length > 0 ? n / length : Vec3{0, 0, 0};
    mesh.normals[3 * v] = static_cast<float>(unit.x);
    mesh.normals[3 * v + 1] = static_cast<float>(unit.y);
    mesh.normals[3 * v + 2] = static_cast<float>(unit.z);
  }
  mesh.normal_refs = mesh.indices;
}

bool IsDegenerate(const Mesh& mesh, std::size_t i) {
  Vec3 a, b, c;
  mesh.Corners(i, &a, &b, &c);
  const Vec3 n = Cross(b - a, c - a);
  const double scale = std::max({Dot(b - a, b - a), Dot(c - a, c - a), Dot(c - b, c - b)});
  // Area below 1e-12 of the longest edge squared: a sliver no ray can be trusted to hit.
  return !(Length(n) > 1e-12 * scale);
}

}  // namespace lancer::shapes
