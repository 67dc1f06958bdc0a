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
#include <limits>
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

// What tinyobjloader's callbacks gather (it calls them line by line, in the file's order).
struct Reader {
  std::istream* stream = nullptr;
  std::vector<float> positions, normals;
  std::vector<std::uint32_t> indices, normal_refs;
  bool all_normals = true;      // every corner has a normal
  std::size_t short_faces = 0;  // faces of fewer than three vertices
  std::string error;            // the first problem, and where its line ends in the file
  std::streamoff error_at = -1;
  // The largest index past the vertices (normals) read so far, and where its line ends: an
  // error unless the file defines that many by its end.
  long long forward_vertex = 0, forward_normal = 0;
  std::streamoff forward_vertex_at = -1, forward_normal_at = -1;
  std::vector<std::uint32_t> corners, corner_normals, triangles;  // scratch of one face

  void Fail(std::string message) {
    error = std::move(message);
    error_at = stream->tellg();
  }
};

// The 1-based line that ends at byte `end` of the file (the last line when end is unknown).
std::size_t LineAt(const std::string& path, std::streamoff end) {
  std::ifstream file(path, std::ios::binary);
  std::size_t newlines = 0;
  char last = '\n';
  std::vector<char> buffer(1 << 16);
  std::streamoff left = end < 0 ? std::numeric_limits<std::streamoff>::max() : end;
  while (left > 0 && file) {
    file.read(buffer.data(), std::min<std::streamoff>(left, buffer.size()));
    const std::streamsize got = file.gcount();
    if (got <= 0) break;
    newlines += std::count(buffer.data(), buffer.data() + got, '\n');
    last = buffer[got - 1];
    left -= got;
  }
  // A line's end includes its newline: past the last one is the last line without one.
  return last == '\n' && newlines > 0 ? newlines : newlines + 1;
}

// An OBJ index (1-based, or negative counting back from the last one read) as 0-based;
// `count` read so far. A forward reference is remembered for the check at the end.
bool Resolve(Reader* r, int raw, long long count, long long* forward, std::streamoff* forward_at,
             const char* what, long long* index) {
  if (raw == 0) {
    r->Fail(std::string("a ") + what +
            " index of this face is 0 or not a number (OBJ indices count from 1, or back "
            "from -1)");
    return false;
  }
  *index = raw > 0 ? raw - 1LL : count + raw;
  if (*index < 0) {
    r->Fail(std::string("this face counts back past the first ") + what + " (index " +
            std::to_string(raw) + " with " + std::to_string(count) + " read so far)");
    return false;
  }
  if (*index >= count && *index + 1 > *forward) {
    *forward = *index + 1;
    *forward_at = r->stream->tellg();
  }
  return true;
}

void OnVertex(void* data, float x, float y, float z, float) {
  auto* r = static_cast<Reader*>(data);
  if (r->error.empty() && !(std::isfinite(x) && std::isfinite(y) && std::isfinite(z)))
    r->Fail("vertex " + std::to_string(r->positions.size() / 3 + 1) +
            " has a coordinate that is not a finite float");
  r->positions.insert(r->positions.end(), {x, y, z});
}

void OnNormal(void* data, float x, float y, float z) {
  static_cast<Reader*>(data)->normals.insert(static_cast<Reader*>(data)->normals.end(), {x, y, z});
}

// Cuts a face of n corners into n - 2 triangles of its corners (positions in 0..n-1, the
// face's winding kept) by ear clipping in the plane the face is most parallel to, so that a
// concave face is covered exactly. A face naming vertices not read yet is cut as a fan.
void Triangulate(const std::vector<float>& positions, const std::vector<std::uint32_t>& corners,
                 bool forward, std::vector<std::uint32_t>* triangles) {
  const std::size_t n = corners.size();
  triangles->clear();
  if (n == 3 || forward) {
    for (std::uint32_t k = 1; k + 1 < n; ++k) triangles->insert(triangles->end(), {0, k, k + 1});
    return;
  }
  const auto at = [&](std::size_t k, int axis) { return double{positions[3 * corners[k] + axis]}; };
  double normal[3] = {0, 0, 0};  // Newell's normal of the face
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t next = (k + 1) % n;
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      normal[axis] += (at(k, u) - at(next, u)) * (at(k, w) + at(next, w));
    }
  }
  const int drop = std::abs(normal[0]) > std::abs(normal[1])
                       ? (std::abs(normal[0]) > std::abs(normal[2]) ? 0 : 2)
                       : (std::abs(normal[1]) > std::abs(normal[2]) ? 1 : 2);
  const int u = (drop + 1) % 3, w = (drop + 2) % 3;
  const double sense = normal[drop] < 0 ? -1 : 1;
  // Twice the signed area of (a, b, c) in the plane, positive when turning as the face does.
  const auto turn = [&](std::size_t a, std::size_t b, std::size_t c) {
    return sense * ((at(b, u) - at(a, u)) * (at(c, w) - at(a, w)) -
                    (at(b, w) - at(a, w)) * (at(c, u) - at(a, u)));
  };
  std::vector<std::uint32_t> left(n);
  for (std::uint32_t k = 0; k < n; ++k) left[k] = k;
  std::size_t guard = 0;
  for (std::size_t i = 0; left.size() > 3 && guard < 2 * n * n; ++guard) {
    const std::size_t m = left.size();
    const std::uint32_t a = left[(i + m - 1) % m], b = left[i % m], c = left[(i + 1) % m];
    bool ear = turn(a, b, c) > 0;
    for (std::size_t k = 0; ear && k < m; ++k) {
      const std::uint32_t p = left[k];
      if (p != a && p != b && p != c)
        ear = !(turn(a, b, p) >= 0 && turn(b, c, p) >= 0 && turn(c, a, p) >= 0);
    }
    if (ear) {
      triangles->insert(triangles->end(), {a, b, c});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(i % m));
    } else {
      ++i;
    }
  }
  // What is left (a triangle, or a face no ear could be cut from): a fan.
  for (std::size_t k = 1; k + 1 < left.size(); ++k)
    triangles->insert(triangles->end(), {left[0], left[k], left[k + 1]});
}

void OnFace(void* data, tinyobj::index_t* face, int count) {
  auto* r = static_cast<Reader*>(data);
  if (!r->error.empty()) return;
  if (count < 3) {
    ++r->short_faces;
    return;
  }
  r->corners.clear();
  r->corner_normals.clear();
  bool forward = false;
  for (int k = 0; k < count; ++k) {
    long long vertex = 0, normal = 0;
    if (!Resolve(r, face[k].vertex_index, static_cast<long long>(r->positions.size() / 3),
                 &r->forward_vertex, &r->forward_vertex_at, "vertex", &vertex))
      return;
    forward = forward || vertex >= static_cast<long long>(r->positions.size() / 3);
    if (face[k].normal_index == 0) {
      r->all_normals = false;
    } else if (!Resolve(r, face[k].normal_index, static_cast<long long>(r->normals.size() / 3),
                        &r->forward_normal, &r->forward_normal_at, "normal", &normal)) {
      return;
    }
    r->corners.push_back(static_cast<std::uint32_t>(vertex));
    r->corner_normals.push_back(static_cast<std::uint32_t>(normal));
  }
  Triangulate(r->positions, r->corners, forward, &r->triangles);
  for (const std::uint32_t corner : r->triangles) {
    r->indices.push_back(r->corners[corner]);
    r->normal_refs.push_back(r->corner_normals[corner]);
  }
}

// The reader's first problem, with its line; or a forward reference past the file's end.
bool Check(const Reader& r, const std::string& path, std::string* error) {
  const auto with_line = [&](std::streamoff at, const std::string& message) {
    *error = "line " + std::to_string(LineAt(path, at)) + ": " + message;
    return false;
  };
  if (!r.error.empty()) return with_line(r.error_at, r.error);
  const auto vertices = static_cast<long long>(r.positions.size() / 3);
  const auto normals = static_cast<long long>(r.normals.size() / 3);
  if (r.forward_vertex > vertices)
    return with_line(r.forward_vertex_at,
                     "a face refers to vertex " + std::to_string(r.forward_vertex) +
                         ", but the file defines " + std::to_string(vertices) + " vertices");
  if (r.forward_normal > normals)
    return with_line(r.forward_normal_at,
                     "a face refers to normal " + std::to_string(r.forward_normal) +
                         ", but the file defines " + std::to_string(normals) + " normals");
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

// The mesh of what was read: degenerate triangles left out, normals for a smooth one.
ObjResult Assemble(Reader reader, bool smooth) {
  ObjResult result;
  shapes::Mesh mesh;
  mesh.positions = std::move(reader.positions);
  mesh.indices = std::move(reader.indices);
  mesh.normal_refs = std::move(reader.normal_refs);
  result.triangles = mesh.TriangleCount();
  result.degenerate = DropDegenerate(&mesh);
  result.short_faces = reader.short_faces;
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
  } else if (reader.all_normals) {
    mesh.normals = UnitNormals(std::move(reader.normals));
  } else {
    ComputeVertexNormals(mesh);
  }
  Finish(mesh);
  result.mesh = std::move(mesh);
  return result;
}

}  // namespace

ObjResult ReadObjMesh(const std::string& path, bool smooth) {
  std::error_code code;
  if (std::filesystem::is_directory(path, code)) return Failure(ObjFailure::kFile, "is a folder");
  // A device or a pipe (/dev/zero, a FIFO) could be read forever.
  if (std::filesystem::exists(path, code) && !std::filesystem::is_regular_file(path, code))
    return Failure(ObjFailure::kFile, "not a regular file");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) return Failure(ObjFailure::kFile, std::strerror(errno));
  Reader reader;
  reader.stream = &stream;
  tinyobj::callback_t callbacks;
  callbacks.vertex_cb = OnVertex;
  callbacks.normal_cb = OnNormal;
  callbacks.index_cb = OnFace;
  std::string warnings, error;
  // The callback interface: no per-face storage in the library (three times faster on a
  // million triangles than LoadObj), and the stream's position names the line of a problem.
  // No material reader: 'mtllib' and 'usemtl' are ignored (one texture for the whole mesh).
  const bool read =
      tinyobj::LoadObjWithCallback(stream, callbacks, &reader, nullptr, &warnings, &error);
  if (stream.bad()) return Failure(ObjFailure::kFile, std::strerror(errno));
  if (!read) return Failure(ObjFailure::kBroken, error);
  if (!Check(reader, path, &error)) return Failure(ObjFailure::kBroken, error);
  return Assemble(std::move(reader), smooth);
}

}  // namespace lancer::lang
