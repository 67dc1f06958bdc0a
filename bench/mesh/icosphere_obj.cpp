// Writes a geodesic sphere (20 n^2 triangles, radius 1, centred on the origin) as an OBJ file,
// for the mesh benchmarks of scripts/bench.sh:
//
//   icosphere_obj N FILE.obj
#include <cstdio>
#include <cstdlib>

#include "mesh/icosphere.h"

int main(int argc, char** argv) {
  const int n = argc == 3 ? std::atoi(argv[1]) : 0;
  if (n < 1 || n > 2000) {
    std::fprintf(stderr, "usage: icosphere_obj N FILE.obj (N in 1..2000: 20 N^2 triangles)\n");
    return 2;
  }
  const lancer::bench::Icosphere sphere = lancer::bench::MakeIcosphere(n);
  if (!lancer::bench::WriteObj(sphere, argv[2])) {
    std::perror(argv[2]);
    return 1;
  }
  std::printf("%zu triangles, %zu vertices\n", sphere.indices.size() / 3,
              sphere.positions.size() / 3);
  return 0;
}
