#!/usr/bin/env python3
"""Writes the OBJ models of the gallery's mesh scene into examples/models/ (run from the top
folder: python3 scripts/gallery_models.py). The files are committed; this is how they were made.

  vase.obj  a lathe: a profile r(y) turned about the y axis, 64 segments x 40 rings of quads,
            closed at the bottom by one 64-sided face (the reader triangulates it), open at the
            top; no normals in the file (`smooth` computes them)
  gem.obj   an octahedron cut into 4 triangles a face and pushed onto an ellipsoid: 32 flat
            facets, with 'vn' normals a viewer would not use unless `smooth` is given
"""
import math
import os

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "models")


def vase(path, segments=64, rings=40):
    def radius(t):  # t in [0, 1] from the foot to the lip
        return 0.32 + 0.28 * math.sin(math.pi * (0.15 + 1.1 * t)) ** 2 * (1 - 0.35 * t) + 0.06 * t ** 6
    lines = ["# a vase: a lathe of %d x %d quads, made by scripts/gallery_models.py" % (segments, rings)]
    for i in range(rings + 1):
        t = i / rings
        y = 1.6 * t
        r = radius(t)
        for j in range(segments):
            a = 2 * math.pi * j / segments
            lines.append("v %.6f %.6f %.6f" % (r * math.cos(a), y, r * math.sin(a)))
    at = lambda i, j: i * segments + j % segments + 1
    lines.append("g wall")
    for i in range(rings):
        for j in range(segments):
            lines.append("f %d %d %d %d" % (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)))
    lines.append("g foot")
    lines.append("f " + " ".join(str(at(0, j)) for j in range(segments)))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def gem(path):
    corners = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    faces = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    vertices, index, triangles = [], {}, []

    def vertex(p):
        key = tuple(round(c, 9) for c in p)
        if key not in index:
            n = math.sqrt(sum(c * c for c in p))
            vertices.append((p[0] / n * 0.5, p[1] / n * 0.8, p[2] / n * 0.5))
            index[key] = len(vertices)
        return index[key]

    mid = lambda a, b: tuple((x + y) / 2 for x, y in zip(a, b))
    for a, b, c in faces:
        pa, pb, pc = corners[a], corners[b], corners[c]
        ab, bc, ca = mid(pa, pb), mid(pb, pc), mid(pc, pa)
        for t in ((pa, ab, ca), (ab, pb, bc), (ca, bc, pc), (ab, bc, ca)):
            triangles.append(tuple(vertex(p) for p in t))
    lines = ["# a gem: 32 facets, made by scripts/gallery_models.py"]
    lines += ["v %.6f %.6f %.6f" % v for v in vertices]
    lines += ["vn %.6f %.6f %.6f" % (v[0] / 0.25, v[1] / 0.64, v[2] / 0.25) for v in vertices]
    lines += ["f %d//%d %d//%d %d//%d" % (a, a, b, b, c, c) for a, b, c in triangles]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    os.makedirs(HERE, exist_ok=True)
    vase(os.path.join(HERE, "vase.obj"))
    gem(os.path.join(HERE, "gem.obj"))
