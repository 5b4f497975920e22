#include <catch2/catch.hpp>
#include <filesystem>

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/obj_writer.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

const char* square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

/// The message of the InputError that parsing \p text raises, or "" when it parses.
std::string obj_error(const std::string& text) {
  try {
    parse_obj(text, "frame.obj");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST_CASE("OBJ reader reads the face corner forms i, i/t, i//n and i/t/n") {
  for (const char* face : {"f 1 2 3\n", "f 1/1 2/2 3/3\n", "f 1//1 2//2 3//3\n", "f 1/1/1 2/2/2 3/3/3\n"}) {
    const LoadedMesh m = parse_obj(std::string(square) + "vt 0 0\nvn 0 0 1\n" + face, "frame.obj");
    REQUIRE(m.mesh.F.rows() == 1);
    CHECK(m.mesh.F.row(0) == Eigen::RowVector3i(0, 1, 2));
    CHECK(m.mesh.V.rows() == 3);  // the square's fourth corner is in no face
    CHECK(m.stats.unreferenced_vertices_dropped == 1);
    CHECK(m.mesh.V(2, 0) == 1.0);
    CHECK(m.mesh.V(2, 1) == 1.0);
  }
}

TEST_CASE("OBJ reader resolves negative indices relative to the vertices read so far") {
  const LoadedMesh m = parse_obj(std::string(square) + "f -4 -3 -2\nv 5 5 5\nf -5 -3 -1\n", "frame.obj");
  REQUIRE(m.mesh.F.rows() == 2);
  CHECK(m.mesh.F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.mesh.F.row(1) == Eigen::RowVector3i(0, 2, 3));  // vertex 4 (1-based) is in no face: renumbered
}

TEST_CASE("vertices no face references are removed, judged by the faces as written") {
  // A stray point far away would otherwise set the run's extent and voxel size.
  const std::string text = std::string(square) + "v 1e6 1e6 1e6\nv 2 0 0\nf 1 2 3\nf 1 3 4\nf 1 2 6\n";
  const LoadedMesh m = parse_obj(text, "frame.obj");
  CHECK(m.stats.unreferenced_vertices_dropped == 1);
  REQUIRE(m.mesh.V.rows() == 5);
  CHECK(m.mesh.V.cwiseAbs().maxCoeff() == 2.0);
  // Face 1 2 6 is collinear (dropped as degenerate) but its vertex 6 stays: frames of one
  // capture keep the same vertices even where one of them has a degenerate face.
  CHECK(m.stats.degenerate_faces_dropped == 1);
  CHECK(m.mesh.F.rows() == 2);
  CHECK(m.mesh.V.row(4) == Eigen::RowVector3d(2, 0, 0));
}

TEST_CASE("OBJ reader fan-triangulates polygons") {
  const LoadedMesh m = parse_obj(std::string(square) + "v 0.5 1.5 0\nf 1 2 3 5 4\n", "frame.obj");
  REQUIRE(m.mesh.F.rows() == 3);
  CHECK(m.mesh.F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.mesh.F.row(1) == Eigen::RowVector3i(0, 2, 4));
  CHECK(m.mesh.F.row(2) == Eigen::RowVector3i(0, 4, 3));
  CHECK(m.stats.polygons_triangulated == 1);
}

TEST_CASE("OBJ reader accepts comments, blank lines, CRLF and the statements it ignores") {
  const std::string text =
      "# a comment\r\n\r\nmtllib x.mtl\r\no body\r\ng group\r\ns 1\r\nusemtl skin\r\n"
      "v 0 0 0 # trailing comment\r\nv 1 0 0\r\nv 0 1 0\r\nv 0 0 1 1.0\r\nvt 0 0\r\nvn 0 0 1\r\n"
      "l 1 2\r\np 1\r\n   \t\r\nf 1 2 3\r\nf 1 3 4\r\n";
  const LoadedMesh m = parse_obj(text, "frame.obj");
  CHECK(m.mesh.V.rows() == 4);
  CHECK(m.mesh.F.rows() == 2);
  CHECK(m.mesh.V(3, 2) == 1.0);
}

TEST_CASE("OBJ reader reads exponents, signs and vertex colours") {
  const LoadedMesh m =
      parse_obj("v +1.5e-1 -2E2 3.\nv 1 0 0 0.5 0.5 0.5\nv 0 1 0\nf 1 2 3\n", "frame.obj");
  CHECK(m.mesh.V(0, 0) == Approx(0.15));
  CHECK(m.mesh.V(0, 1) == Approx(-200.0));
  CHECK(m.mesh.V(0, 2) == Approx(3.0));
}

TEST_CASE("OBJ reader drops and counts degenerate and duplicate faces") {
  const std::string text = std::string(square) + "v 2 0 0\n" +
                           "f 1 2 3\n"   // kept
                           "f 1 1 2\n"   // repeated corner
                           "f 1 2 5\n"   // collinear: zero area
                           "f 2 3 1\n"   // duplicate of the first (rotated)
                           "f 3 2 1\n"   // duplicate of the first (flipped)
                           "f 1 3 4\n";  // kept
  const LoadedMesh m = parse_obj(text, "frame.obj");
  CHECK(m.mesh.F.rows() == 2);
  CHECK(m.stats.degenerate_faces_dropped == 2);
  CHECK(m.stats.duplicate_faces_dropped == 2);
  CHECK(m.mesh.F.row(1) == Eigen::RowVector3i(0, 2, 3));
}

TEST_CASE("OBJ reader errors name the file, the line and the problem") {
  const std::string v = square;
  CHECK_THAT(obj_error(v), Contains("frame.obj") && Contains("no faces"));
  CHECK_THAT(obj_error(v + "f 1 2 9\n"), Contains("frame.obj:5:") && Contains("face index 9 out of range"));
  CHECK_THAT(obj_error(v + "f 0 1 2\n"), Contains("frame.obj:5:") && Contains("face index 0"));
  CHECK_THAT(obj_error(v + "f 1 -7 2\n"), Contains("frame.obj:5:") && Contains("relative face index -7"));
  CHECK_THAT(obj_error(v + "f 1 2\n"), Contains("frame.obj:5:") && Contains("face with 2 corners"));
  CHECK_THAT(obj_error(v + "f 1 2 3\nf 1"), Contains("frame.obj:6:") && Contains("face with 1 corner,"));
  CHECK_THAT(obj_error(v + "f 1 2 x\n"), Contains("frame.obj:5:") && Contains("malformed face index 'x'"));
  CHECK_THAT(obj_error("v 0 0\n"), Contains("frame.obj:1:") && Contains("fewer than 3 coordinates"));
  CHECK_THAT(obj_error("v 0 0 0\nv 1 0.5.5 0\n"), Contains("frame.obj:2:") && Contains("malformed number '0.5.5'"));
  CHECK_THAT(obj_error("v 0 0 nan\n"), Contains("frame.obj:1:") && Contains("non-finite"));
  CHECK_THAT(obj_error("v 0 inf 0\n"), Contains("frame.obj:1:") && Contains("non-finite"));
  CHECK_THAT(obj_error(v + "f 1 2 3\nbogus 1 2\n"), Contains("frame.obj:6:") && Contains("unknown statement 'bogus'"));
  static const char binary[] = "v 0 0 0\n\0\x01\x02 binary";
  CHECK_THAT(obj_error(std::string(binary, sizeof binary - 1)), Contains("binary content"));
  CHECK_THAT(obj_error("ply\nformat ascii 1.0\n"), Contains("PLY file"));
  CHECK_THAT(obj_error("OFF\n3 1 0\n"), Contains("OFF file"));
  CHECK_THAT(obj_error("solid cube\nfacet normal 0 0 1\n"), Contains("STL"));
  CHECK_THAT(obj_error(v + "f 1 1 1\n"), Contains("every face is degenerate"));
}

TEST_CASE("read_mesh reports a missing file by name") {
  try {
    read_mesh("/nonexistent/frame_0001.obj");
    FAIL("no error");
  } catch (const InputError& error) {
    CHECK_THAT(error.what(), Contains("/nonexistent/frame_0001.obj") && Contains("cannot open"));
  }
}

TEST_CASE("OFF reader reads vertices and polygons, and reports errors with lines") {
  const LoadedMesh m = parse_off("OFF\n# comment\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 2 0\n3 0 1 2\n4 0 2 4 3\n", "a.off");
  CHECK(m.mesh.V.rows() == 5);
  CHECK(m.mesh.F.rows() == 3);
  CHECK(m.stats.polygons_triangulated == 1);
  CHECK_THROWS_WITH(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "a.off"),
                    Contains("a.off:6:") && Contains("face index 7 out of range"));
  CHECK_THROWS_WITH(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n", "a.off"),
                    Contains("a.off:2:") && Contains("promises 3 vertices") && Contains("truncated"));
  CHECK_THROWS_WITH(parse_off("OFF\n", "a.off"), Contains("unexpected end of file"));
  CHECK_THROWS_WITH(parse_off("v 0 0 0\n", "a.off"), Contains("missing OFF header"));
}

TEST_CASE("OBJ written by seqsim reads back identically, and PLY and OFF files read through read_mesh") {
  const std::string dir = test::fresh_directory("mesh-io");
  const TriangleSoup sphere = icosphere(2, 0.75);
  write_obj(dir + "/sphere.obj", sphere);
  const LoadedMesh back = read_mesh(dir + "/sphere.obj");
  CHECK(back.mesh.F == sphere.F);
  CHECK((back.mesh.V - sphere.V).cwiseAbs().maxCoeff() < 1e-8);

  std::string ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
  test::write_text(dir + "/quad.ply", ply);
  const LoadedMesh from_ply = read_mesh(dir + "/quad.ply");
  CHECK(from_ply.mesh.V.rows() == 4);
  CHECK(from_ply.mesh.F.rows() == 2);

  test::write_text(dir + "/quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  CHECK(read_mesh(dir + "/quad.off").mesh.F.rows() == 2);
  test::write_text(dir + "/fake.ply", "v 0 0 0\n");
  CHECK_THROWS_WITH(read_mesh(dir + "/fake.ply"), Contains("fake.ply") && Contains("not a PLY file"));
}
