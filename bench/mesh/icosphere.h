// A geodesic sphere for the mesh benchmarks: the icosahedron's 20 faces each cut into n^2
// triangles (20 n^2 in all; n = 224 gives 1,003,520), the vertices pushed onto the unit sphere.
// Closed: vertices on the icosahedron's edges are shared by the faces that meet there.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <vector>

namespace lancer::bench {

struct Icosphere {
  std::vector<float> positions;        // x, y, z per vertex
  std::vector<std::uint32_t> indices;  // 3 per triangle, counter-clockwise seen from outside
};

inline Icosphere MakeIcosphere(int n) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  const double corners[12][3] = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                                 {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                                 {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  Icosphere sphere;
  // A grid point is named by its weights on the corners, sorted by corner: the same key (and
  // the same coordinates, summed in that order) from every face it belongs to.
  std::unordered_map<std::uint64_t, std::uint32_t> ids;
  const auto vertex = [&](const int face[3], int i, int j) {
    std::array<std::pair<int, int>, 3> w = {{{face[0], n - i - j}, {face[1], i}, {face[2], j}}};
    if (w[0].first > w[1].first) std::swap(w[0], w[1]);
    if (w[1].first > w[2].first) std::swap(w[1], w[2]);
    if (w[0].first > w[1].first) std::swap(w[0], w[1]);
    std::uint64_t key = 0;
    for (const auto& [corner, weight] : w)
      if (weight != 0) key = key << 20 | static_cast<std::uint64_t>(corner) << 16 | weight;
    const auto [it, added] = ids.try_emplace(key, sphere.positions.size() / 3);
    if (added) {
      double xyz[3] = {0, 0, 0};
      for (const auto& [corner, weight] : w)
        for (int k = 0; k < 3; ++k) xyz[k] += corners[corner][k] * weight;
      const double length = std::sqrt(xyz[0] * xyz[0] + xyz[1] * xyz[1] + xyz[2] * xyz[2]);
      for (int k = 0; k < 3; ++k) sphere.positions.push_back(static_cast<float>(xyz[k] / length));
    }
    return it->second;
  };
  for (const auto& face : faces) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i + j < n; ++i) {
        const std::uint32_t a = vertex(face, i, j), b = vertex(face, i + 1, j),
                            c = vertex(face, i, j + 1);
        sphere.indices.insert(sphere.indices.end(), {a, b, c});
        if (i + j + 1 < n) {
          const std::uint32_t d = vertex(face, i + 1, j + 1);
          sphere.indices.insert(sphere.indices.end(), {b, d, c});
        }
      }
    }
  }
  return sphere;
}

// Writes the sphere as an OBJ file ('v' and 'f' lines, 1-based); false when it cannot.
inline bool WriteObj(const Icosphere& sphere, const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) return false;
  for (std::size_t v = 0; v < sphere.positions.size(); v += 3)
    std::fprintf(file, "v %.9g %.9g %.9g\n", sphere.positions[v], sphere.positions[v + 1],
                 sphere.positions[v + 2]);
  for (std::size_t t = 0; t < sphere.indices.size(); t += 3)
    std::fprintf(file, "f %u %u %u\n", sphere.indices[t] + 1, sphere.indices[t + 1] + 1,
                 sphere.indices[t + 2] + 1);
  return std::fclose(file) == 0;
}

}  // namespace lancer::bench
