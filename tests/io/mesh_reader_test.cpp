#include <catch2/catch.hpp>

#include "seqsim/core/error.hpp"
#include "seqsim/io/mesh_reader.hpp"

using namespace seqsim;

TEST_CASE("OBJ reader reads a triangle") {
  const LoadedMesh m = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "t.obj");
  CHECK(m.mesh.V.rows() == 3);
  CHECK(m.mesh.F.rows() == 1);
}
