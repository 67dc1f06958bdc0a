// Tests of the OBJ reader on good and broken files written by the tests themselves.
#include "lang/obj_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace lancer::lang {
namespace {

// Writes `text` to a fresh file in the test's temporary folder; its path.
std::string WriteObj(const std::string& name, const std::string& text) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("lancer_obj_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string path = (folder / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

double Area(const shapes::Mesh& mesh, std::size_t i) {
  Vec3 a, b, c;
  mesh.Corners(i, &a, &b, &c);
  return Length(Cross(b - a, c - a)) / 2;
}

double TotalArea(const shapes::Mesh& mesh) {
  double sum = 0;
  for (std::size_t i = 0; i < mesh.TriangleCount(); ++i) sum += Area(mesh, i);
  return sum;
}

const char* const kTetrahedron =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

TEST(ObjFile, ReadsTrianglesAsWritten) {
  const ObjResult result =
      ReadObjMesh(WriteObj("t.obj", "v 0 0 0\nv 2 0 0\nv 0 3 0\nf 1 2 3\n"), false);
  ASSERT_TRUE(result.mesh) << result.error;
  const shapes::Mesh& mesh = *result.mesh;
  ASSERT_EQ(mesh.TriangleCount(), 1u);
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(mesh.Vertex(1), (Vec3{2, 0, 0}));
  EXPECT_EQ(mesh.Vertex(2), (Vec3{0, 3, 0}));
  EXPECT_TRUE(mesh.normal_refs.empty());  // flat: no normals kept
  EXPECT_EQ(mesh.bounds.lo, (Vec3{0, 0, 0}));
  EXPECT_EQ(mesh.bounds.hi, (Vec3{2, 3, 0}));
  EXPECT_FALSE(mesh.closed);
  EXPECT_EQ(result.degenerate, 0u);
}

TEST(ObjFile, QuadsBecomeTwoTrianglesCoveringThem) {
  const ObjResult result =
      ReadObjMesh(WriteObj("q.obj", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n"), false);
  ASSERT_TRUE(result.mesh) << result.error;
  ASSERT_EQ(result.mesh->TriangleCount(), 2u);
  EXPECT_DOUBLE_EQ(TotalArea(*result.mesh), 2.0);
  // Both keep the quad's winding (normal +z).
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_EQ(result.mesh->ShadingNormal(i, 0.3, 0.3), (Vec3{0, 0, 1}));
}

TEST(ObjFile, ConvexAndConcaveNGonsAreTriangulated) {
  // A regular hexagon of circumradius 1: area 3 sqrt(3) / 2 in four triangles.
  std::string hexagon;
  for (int k = 0; k < 6; ++k)
    hexagon += "v " + std::to_string(std::cos(k * M_PI / 3)) + " " +
               std::to_string(std::sin(k * M_PI / 3)) + " 0\n";
  hexagon += "f 1 2 3 4 5 6\n";
  const ObjResult hex = ReadObjMesh(WriteObj("hex.obj", hexagon), false);
  ASSERT_TRUE(hex.mesh) << hex.error;
  EXPECT_EQ(hex.mesh->TriangleCount(), 4u);
  EXPECT_NEAR(TotalArea(*hex.mesh), 3 * std::sqrt(3.0) / 2, 1e-5);
  // An L of three unit squares (concave at (1,1)): area 3, no triangle outside the L.
  const ObjResult l_shape = ReadObjMesh(
      WriteObj("l.obj", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n"),
      false);
  ASSERT_TRUE(l_shape.mesh) << l_shape.error;
  EXPECT_EQ(l_shape.mesh->TriangleCount(), 4u);
  EXPECT_NEAR(TotalArea(*l_shape.mesh), 3.0, 1e-6);
}

TEST(ObjFile, NegativeIndicesCountBackFromTheLastVertex) {
  const ObjResult result = ReadObjMesh(
      WriteObj("n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf -4 -3 -1\n"), false);
  ASSERT_TRUE(result.mesh) << result.error;
  EXPECT_EQ(result.mesh->indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 1, 3}));
}

TEST(ObjFile, SmoothUsesTheFileNormalsMadeUnit) {
  const ObjResult result = ReadObjMesh(WriteObj("s.obj",
                                                "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                "vn 0 0 2\nvn 0 3 0\nvn 1 0 0\n"
                                                "f 1//1 2//2 3//3\n"),
                                       true);
  ASSERT_TRUE(result.mesh) << result.error;
  const shapes::Mesh& mesh = *result.mesh;
  // At each corner the normal is that corner's file normal, at unit length.
  EXPECT_EQ(mesh.ShadingNormal(0, 0, 0), (Vec3{0, 0, 1}));
  EXPECT_EQ(mesh.ShadingNormal(0, 1, 0), (Vec3{0, 1, 0}));
  EXPECT_EQ(mesh.ShadingNormal(0, 0, 1), (Vec3{1, 0, 0}));
  // Half way between the first two: (0, 1, 1) / sqrt 2.
  const Vec3 middle = mesh.ShadingNormal(0, 0.5, 0);
  EXPECT_NEAR(middle.y, std::sqrt(0.5), 1e-7);
  EXPECT_NEAR(middle.z, std::sqrt(0.5), 1e-7);
}

TEST(ObjFile, SmoothWithoutFileNormalsComputesThem) {
  // A regular octahedron: by symmetry the normal at each vertex points along the vertex.
  const ObjResult result = ReadObjMesh(WriteObj("octahedron.obj",
                                                "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
                                                "v 0 0 -1\nf 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\n"
                                                "f 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n"),
                                       true);
  ASSERT_TRUE(result.mesh) << result.error;
  const shapes::Mesh& mesh = *result.mesh;
  ASSERT_EQ(mesh.normals.size(), 18u);
  for (std::uint32_t v = 0; v < 6; ++v) {
    const Vec3 normal{mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]};
    EXPECT_NEAR(std::abs(Dot(normal, mesh.Vertex(v))), 1.0, 1e-6) << v;
  }
  EXPECT_TRUE(mesh.closed);
}

TEST(ObjFile, SmoothWithSomeCornersWithoutNormalsComputesAll) {
  const ObjResult result = ReadObjMesh(WriteObj("mixed.obj",
                                                "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 1 0 0\n"
                                                "f 1//1 2//1 3//1\nf 2 4 3\n"),
                                       true);
  ASSERT_TRUE(result.mesh) << result.error;
  // Computed from the faces (+z), not the file's +x.
  EXPECT_EQ(result.mesh->ShadingNormal(0, 0.2, 0.2), (Vec3{0, 0, 1}));
}

TEST(ObjFile, ClosedWhenEveryEdgeHasTwoTriangles) {
  const ObjResult closed = ReadObjMesh(WriteObj("tet.obj", kTetrahedron), false);
  ASSERT_TRUE(closed.mesh) << closed.error;
  EXPECT_TRUE(closed.mesh->closed);
  const ObjResult open = ReadObjMesh(
      WriteObj("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n"),
      false);
  ASSERT_TRUE(open.mesh) << open.error;
  EXPECT_FALSE(open.mesh->closed);
}

TEST(ObjFile, GroupsObjectsAndMissingMaterialsAreOneMesh) {
  const ObjResult result = ReadObjMesh(WriteObj("groups.obj",
                                                "mtllib nowhere.mtl\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 "
                                                "1 0\r\nv 0 0 1\r\no a\r\nusemtl red\r\nf 1 2 3\r\n"
                                                "g b\r\nusemtl blue\r\nf 1 2 4\r\nvt 0 0\r\n"
                                                "l 1 2\r\n"),
                                       false);
  ASSERT_TRUE(result.mesh) << result.error;
  EXPECT_EQ(result.mesh->indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 1, 3}));
}

TEST(ObjFile, MissingFileAndFolderAreFileFailures) {
  const ObjResult missing = ReadObjMesh("/nonexistent/lancer/teapot.obj", false);
  EXPECT_FALSE(missing.mesh);
  EXPECT_EQ(missing.failure, ObjFailure::kFile);
  EXPECT_EQ(missing.error, "No such file or directory");
  const ObjResult folder = ReadObjMesh(std::filesystem::temp_directory_path().string(), false);
  EXPECT_FALSE(folder.mesh);
  EXPECT_EQ(folder.failure, ObjFailure::kFile);
  EXPECT_EQ(folder.error, "is a folder");
  // An endless device is refused before it is read.
  const ObjResult device = ReadObjMesh("/dev/zero", false);
  EXPECT_EQ(device.failure, ObjFailure::kFile);
  EXPECT_EQ(device.error, "not a regular file");
}

TEST(ObjFile, ARejectedLineIsNamedByItsNumber) {
  const ObjResult zero = ReadObjMesh(
      WriteObj("zero.obj", "# a comment\nv 0 0 0\nv 1 0 0\n\nv 0 1 0\nf 1 0 2\n"), false);
  EXPECT_FALSE(zero.mesh);
  EXPECT_EQ(zero.failure, ObjFailure::kBroken);
  EXPECT_EQ(zero.error.rfind("line 6: ", 0), 0u) << zero.error;
  EXPECT_NE(zero.error.find("is 0 or not a number"), std::string::npos) << zero.error;
  const ObjResult word =
      ReadObjMesh(WriteObj("word.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 two 3\n"), false);
  EXPECT_EQ(word.failure, ObjFailure::kBroken);
  EXPECT_EQ(word.error.rfind("line 5: ", 0), 0u) << word.error;
}

TEST(ObjFile, TheLineOfAProblemIsCountedWhateverTheLineEndings) {
  // CRLF endings, a face in the middle naming a vertex never defined, a later good face.
  const ObjResult middle =
      ReadObjMesh(WriteObj("middle.obj",
                           "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\n\r\nf 1 2 3\r\nf 1 2 12\r\n"
                           "v 1 1 0\r\nf 1 2 4\r\n"),
                  false);
  EXPECT_EQ(middle.error, "line 6: a face refers to vertex 12, but the file defines 4 vertices");
  // A forward reference the file makes good later is accepted.
  const ObjResult later =
      ReadObjMesh(WriteObj("later.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n"), false);
  EXPECT_TRUE(later.mesh) << later.error;
  // The last line without a newline.
  const ObjResult last =
      ReadObjMesh(WriteObj("last.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0"), false);
  EXPECT_EQ(last.error.rfind("line 4: ", 0), 0u) << last.error;
}

TEST(ObjFile, IndicesPastTheVerticesAreBroken) {
  const ObjResult past =
      ReadObjMesh(WriteObj("past.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), false);
  EXPECT_FALSE(past.mesh);
  EXPECT_EQ(past.failure, ObjFailure::kBroken);
  EXPECT_EQ(past.error, "line 4: a face refers to vertex 9, but the file defines 3 vertices");
  const ObjResult back =
      ReadObjMesh(WriteObj("back.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -7\n"), false);
  EXPECT_EQ(back.failure, ObjFailure::kBroken);
  const ObjResult normal = ReadObjMesh(
      WriteObj("normal.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n"), true);
  EXPECT_EQ(normal.failure, ObjFailure::kBroken);
  EXPECT_EQ(normal.error, "line 5: a face refers to normal 2, but the file defines 1 normals");
  // A quad with an index past the end is not read out of bounds either.
  const ObjResult quad =
      ReadObjMesh(WriteObj("quad_past.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 40\n"), false);
  EXPECT_FALSE(quad.mesh);
  const ObjResult pentagon = ReadObjMesh(
      WriteObj("pentagon_past.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 40 41\n"), false);
  EXPECT_FALSE(pentagon.mesh);
}

TEST(ObjFile, NoFacesOrOnlyDegenerateOnesIsEmpty) {
  const ObjResult nothing = ReadObjMesh(WriteObj("nothing.obj", ""), false);
  EXPECT_EQ(nothing.failure, ObjFailure::kEmpty);
  EXPECT_EQ(nothing.error, "the file has no faces");
  const ObjResult points = ReadObjMesh(WriteObj("points.obj", "v 0 0 0\nv 1 0 0\n"), false);
  EXPECT_EQ(points.failure, ObjFailure::kEmpty);
  const ObjResult flat = ReadObjMesh(
      WriteObj("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n"), false);
  EXPECT_FALSE(flat.mesh);
  EXPECT_EQ(flat.failure, ObjFailure::kEmpty);
  EXPECT_EQ(flat.error, "every one of its 2 triangles has no area");
}

TEST(ObjFile, DegenerateTrianglesAreLeftOutAndCounted) {
  const ObjResult result = ReadObjMesh(
      WriteObj("some.obj",
               "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 3 3 1\nf 1 2\n"),
      false);
  ASSERT_TRUE(result.mesh) << result.error;
  EXPECT_EQ(result.mesh->TriangleCount(), 1u);
  EXPECT_EQ(result.mesh->indices, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(result.triangles, 3u);
  EXPECT_EQ(result.degenerate, 2u);
  EXPECT_EQ(result.short_faces, 1u);
}

TEST(ObjFile, CoordinatesOutOfFloatRangeAreBroken) {
  const ObjResult result =
      ReadObjMesh(WriteObj("huge.obj", "v 0 0 0\nv 1e60 0 0\nv 0 1 0\nf 1 2 3\n"), false);
  EXPECT_FALSE(result.mesh);
  EXPECT_EQ(result.failure, ObjFailure::kBroken);
  EXPECT_EQ(result.error, "line 2: vertex 2 has a coordinate that is not a finite float");
}

}  // namespace
}  // namespace lancer::lang
