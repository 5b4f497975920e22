// Cotangent Laplacian and mixed mass (Meyer et al. 2002): closed-form spectra (sphere, rectangle),
// robustness to degenerate and non-manifold input, invariances.

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/eigen_solver.hpp"
#include "seqsim/geometry/laplacian.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "descriptor_checks.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

constexpr double pi = 3.14159265358979323846;

/// The a x b rectangle in the plane z = 0, nx x ny squares each split in two (alternating diagonals).
TriangleSoup rectangle(double a, double b, int nx, int ny) {
  TriangleSoup mesh;
  mesh.V.resize((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) mesh.V.row(j * (nx + 1) + i) << a * i / nx, b * j / ny, 0.0;
  mesh.F.resize(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v = j * (nx + 1) + i, right = v + 1, up = v + nx + 1, diagonal = up + 1;
      if ((i + j) % 2 == 0) {
        mesh.F.row(f++) << v, right, diagonal;
        mesh.F.row(f++) << v, diagonal, up;
      } else {
        mesh.F.row(f++) << v, right, up;
        mesh.F.row(f++) << right, diagonal, up;
      }
    }
  return mesh;
}

Eigen::VectorXd smallest_values(const TriangleSoup& mesh, int k) {
  EigenSolveOptions options;
  options.eigenpairs = k;
  return operator_eigenbasis(cotan_laplacian(mesh), Eigen::VectorXd(), options).values;
}

/// Largest relative error of the first 16 sphere eigenvalues against l(l+1), multiplicity 2l+1.
double sphere_band_error(const Eigen::VectorXd& values) {
  double worst = std::abs(values[0]);
  int index = 1;
  for (int l = 1; l <= 3; ++l)
    for (int m = 0; m < 2 * l + 1; ++m, ++index) {
      const double exact = l * (l + 1.0);
      worst = std::max(worst, std::abs(values[index] - exact) / exact);
    }
  return worst;
}

}  // namespace

TEST_CASE("LBO of the unit sphere: l(l+1) with multiplicity 2l+1, error shrinking with refinement") {
  double previous = 1.0;
  for (int subdivisions : {2, 3, 4}) {
    INFO("icosphere " << subdivisions);
    const Eigen::VectorXd values = smallest_values(icosphere(subdivisions), 16);
    const double error = sphere_band_error(values);
    CHECK(std::abs(values[0]) < 1e-8);
    CHECK(error < previous / 2.5);  // second-order convergence: about 4x per subdivision
    previous = error;
  }
  CHECK(previous < 5e-3);
}

TEST_CASE("LBO of a rectangle: the Neumann spectrum pi^2 (m^2/a^2 + n^2/b^2)") {
  const double a = 2.0, b = 1.0;
  const TriangleSoup mesh = rectangle(a, b, 60, 30);
  const CotanLaplacian op = cotan_laplacian(mesh);
  CHECK(op.report.boundary_edges == 2 * (60 + 30));
  CHECK(op.report.components == 1);
  const Eigen::VectorXd values = smallest_values(mesh, 8);
  std::vector<double> exact;
  for (int m = 0; m < 6; ++m)
    for (int n = 0; n < 4; ++n) exact.push_back(pi * pi * (m * m / (a * a) + n * n / (b * b)));
  std::sort(exact.begin(), exact.end());
  CHECK(std::abs(values[0]) < 1e-8);
  for (int i = 1; i < 8; ++i) {
    INFO("eigenvalue " << i);
    CHECK(values[i] == Approx(exact[static_cast<std::size_t>(i)]).epsilon(3e-3));
  }
}

TEST_CASE("the mass sums to the area and W is symmetric with zero row sums, over the test shapes") {
  for (const auto& shape : test::test_shapes()) {
    INFO(shape.name);
    const CotanLaplacian op = cotan_laplacian(shape.mesh);
    CHECK(op.mass.sum() == Approx(face_areas(shape.mesh).sum()).epsilon(1e-12));
    CHECK((op.mass.array() > 0.0).all());
    const Eigen::MatrixXd W(op.W);
    CHECK((W - W.transpose()).cwiseAbs().maxCoeff() < 1e-12 * W.cwiseAbs().maxCoeff());
    CHECK((W * Eigen::VectorXd::Ones(W.rows())).cwiseAbs().maxCoeff() < 1e-9 * W.cwiseAbs().maxCoeff());
    CHECK(op.report.components == 1);
    CHECK(op.report.boundary_edges == 0);
    CHECK(op.report.nonmanifold_edges == 0);
  }
}

TEST_CASE("W and the mass are invariant under rigid motion and follow a vertex relabelling") {
  const TriangleSoup mesh = torus(1.0, 0.35, 40, 20);
  const CotanLaplacian op = cotan_laplacian(mesh);
  const CotanLaplacian moved = cotan_laplacian(transformed(mesh, test::some_rotation(), Eigen::Vector3d(3, -1, 2)));
  CHECK((Eigen::MatrixXd(op.W) - Eigen::MatrixXd(moved.W)).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((op.mass - moved.mass).cwiseAbs().maxCoeff() < 1e-12);
  const TriangleSoup relabelled = test::relabelled(mesh);
  const CotanLaplacian other = cotan_laplacian(relabelled);
  // relabelled() sends vertex i to (7919 i + 13) mod n.
  const Eigen::Index n = mesh.V.rows();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index pi_i = (i * 7919 + 13) % n;
    worst = std::max(worst, std::abs(op.mass[i] - other.mass[pi_i]));
    worst = std::max(worst, std::abs(op.W.coeff(i, i) - other.W.coeff(pi_i, pi_i)));
  }
  CHECK(worst < 1e-12);
}

TEST_CASE("degenerate, unreferenced, non-manifold and disconnected input: finite PSD operator with counts") {
  // Two components: a closed octahedron-like icosphere and a separate strip with a needle, a
  // zero-area sliver, a collapsed face, a non-manifold fin and an unreferenced vertex.
  TriangleSoup mesh = icosphere(1, 1.0);
  const auto base = static_cast<int>(mesh.V.rows());
  Vertices extra(8, 3);
  extra << 5, 0, 0,  //
      6, 0, 0,       //
      5, 1, 0,       //
      6, 1, 0,       //
      5.5, 1e-9, 0,  // makes a needle with 0 and 1
      5.5, 0, 0,     // on the edge 0-1: a zero-area sliver
      5.5, 0.5, 1,   // a fin on the diagonal edge 1-2 (third face on it)
      100, 100, 100;  // unreferenced
  Vertices V(base + 8, 3);
  V << mesh.V, extra;
  Faces F(mesh.F.rows() + 6, 3);
  F.topRows(mesh.F.rows()) = mesh.F;
  F.bottomRows(6) << base + 0, base + 1, base + 2,  //
      base + 1, base + 3, base + 2,                 //
      base + 1, base + 0, base + 4,                 // needle below the edge 0-1
      base + 0, base + 5, base + 1,                 // zero area
      base + 1, base + 2, base + 6,                 // fin: the edge 1-2 now has three faces
      base + 3, base + 3, base + 2;                 // collapsed
  mesh.V = V;
  mesh.F = F;
  const CotanLaplacian op = cotan_laplacian(mesh);
  CHECK(op.report.collapsed_faces == 1);
  CHECK(op.report.regularized_faces >= 2);  // the needle and the sliver
  // The edge 0-1 carries the strip, the needle and the sliver; the edge 1-2 the strip and the fin.
  CHECK(op.report.nonmanifold_edges == 2);
  CHECK(op.report.zero_mass_vertices == 1);  // the sliver's middle vertex
  CHECK(op.report.unreferenced_vertices == 1);
  CHECK(op.report.components == 2);
  CHECK(op.report.boundary_edges > 0);
  CHECK(op.active[base + 7] == 0);
  CHECK(op.mass[base + 7] == 0.0);
  const Eigen::MatrixXd W(op.W);
  REQUIRE(W.allFinite());
  REQUIRE(op.mass.allFinite());
  CHECK(op.W.coeff(base + 4, base + 0) > -2e4);  // bounded by max_cotangent / 2 per face
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(W);
  CHECK(eig.eigenvalues().minCoeff() > -1e-9 * eig.eigenvalues().maxCoeff());
  // Two components: two zero eigenvalues, then a clear gap; the eigenbasis is zero on the
  // unreferenced vertex.
  EigenSolveOptions options;
  options.eigenpairs = 6;
  const OperatorEigenbasis basis = operator_eigenbasis(op, Eigen::VectorXd(), options);
  CHECK(basis.zero_modes == 2);
  CHECK(std::abs(basis.values[0]) < 1e-8);
  CHECK(std::abs(basis.values[1]) < 1e-8);
  CHECK(basis.values[2] > 1e-3);
  CHECK(basis.vectors.row(base + 7).isZero());
}

TEST_CASE("a needle folded onto its own corner, dangling by the third, is detached, not a spurious component") {
  // A sphere and one sliver glued to it at vertex 0 only, whose other two corners nearly
  // coincide (as smoothing can leave a fin of a 3D-video frame): its weight to the sphere is
  // 1e-14 of its own, so W - sigma B would be singular to rounding.
  const TriangleSoup sphere = icosphere(3, 1.0);
  const auto n = static_cast<int>(sphere.V.rows());
  TriangleSoup mesh;
  mesh.V.resize(n + 2, 3);
  mesh.V.topRows(n) = sphere.V;
  const Eigen::RowVector3d tip = sphere.V.row(0) * 1.5;
  mesh.V.row(n) = tip;
  mesh.V.row(n + 1) = tip + Eigen::RowVector3d(0.0, 0.0, 1e-14);
  mesh.F.resize(sphere.F.rows() + 1, 3);
  mesh.F.topRows(sphere.F.rows()) = sphere.F;
  mesh.F.row(sphere.F.rows()) << 0, n, n + 1;
  const CotanLaplacian op = cotan_laplacian(mesh);
  CHECK(op.report.detached_vertices == 2);
  CHECK(op.report.unreferenced_vertices == 0);
  CHECK(op.report.components == 1);
  CHECK(op.active[n] == 0);
  CHECK(op.active[n + 1] == 0);
  CHECK(op.mass[n] == 0.0);
  // The sphere's own operator, to the needle's share of vertex 0's mass.
  const CotanLaplacian alone = cotan_laplacian(sphere);
  CHECK(Eigen::MatrixXd(op.W).topLeftCorner(n, n).isApprox(Eigen::MatrixXd(alone.W)));
  CHECK((op.mass.head(n) - alone.mass).cwiseAbs().maxCoeff() < 1e-12);
  EigenSolveOptions options;
  options.eigenpairs = 10;
  const OperatorEigenbasis basis = operator_eigenbasis(op, Eigen::VectorXd(), options);
  const OperatorEigenbasis expected = operator_eigenbasis(alone, Eigen::VectorXd(), options);
  CHECK(basis.zero_modes == 1);
  CHECK((basis.values - expected.values).cwiseAbs().maxCoeff() < 1e-8);
  CHECK(basis.vectors.row(n).isZero());
  // A sphere alone loses nothing.
  CHECK(alone.report.detached_vertices == 0);
}

TEST_CASE("the operator rejects what it cannot handle with a clear error") {
  TriangleSoup mesh = icosphere(1);
  mesh.F(3, 1) = static_cast<int>(mesh.V.rows());
  CHECK_THROWS_WITH(cotan_laplacian(mesh), Catch::Matchers::Contains("face 3 refers to vertex"));
  TriangleSoup flat;
  flat.V.resize(3, 3);
  flat.V << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  flat.F.resize(1, 3);
  flat.F << 0, 1, 2;
  CHECK_THROWS_WITH(cotan_laplacian(flat), Catch::Matchers::Contains("no face has positive area"));
  TriangleSoup nan = icosphere(1);
  nan.V(2, 1) = std::nan("");
  CHECK_THROWS_AS(cotan_laplacian(nan), NumericalError);
}
