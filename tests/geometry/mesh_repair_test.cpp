#include "seqsim/geometry/mesh_repair.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <utility>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/signed_volume.hpp"
#include "seqsim/geometry/triangle_soup.hpp"

using namespace seqsim;

namespace {

/// \p mesh without the faces for which \p drop is true.
template <class Predicate>
TriangleSoup without_faces(const TriangleSoup& mesh, Predicate drop) {
  TriangleSoup out;
  out.V = mesh.V;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    if (!drop(mesh, f)) kept.push_back(f);
  out.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) out.F.row(static_cast<Eigen::Index>(i)) = mesh.F.row(kept[i]);
  return out;
}

Eigen::Vector3d face_centre(const TriangleSoup& mesh, Eigen::Index f) {
  return (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))).transpose() / 3.0;
}

/// Every edge used once in each direction: closed and consistently oriented.
bool closed_and_oriented(const Faces& F) {
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) ++directed[{F(f, c), F(f, (c + 1) % 3)}];
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto back = directed.find({edge.second, edge.first});
    if (back == directed.end() || back->second != 1) return false;
  }
  return true;
}

double rms_radius_error(const TriangleSoup& mesh, double radius) {
  double sum = 0.0;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) sum += std::pow(mesh.V.row(v).norm() - radius, 2);
  return std::sqrt(sum / static_cast<double>(mesh.V.rows()));
}

}  // namespace

TEST_CASE("fill_holes closes a planar hole of a box with its own area and orientation", "[mesh_repair]") {
  const TriangleSoup cube = box(Eigen::Vector3d(1, 1, 1), 8);
  REQUIRE(count_boundary_edges(cube.F) == 0);
  // A square hole in the middle of the top side (the faces whose centres lie within it).
  TriangleSoup holed = without_faces(cube, [](const TriangleSoup& m, Eigen::Index f) {
    const Eigen::Vector3d c = face_centre(m, f);
    return c.y() > 0.499 && std::abs(c.x()) < 0.25 && std::abs(c.z()) < 0.25;
  });
  REQUIRE(count_boundary_edges(holed.F) == 16);
  const double removed = face_areas(cube).sum() - face_areas(holed).sum();
  REQUIRE(removed == Approx(0.25));

  TriangleSoup filled = holed;
  const MeshRepairReport report = fill_holes(filled, 100);
  CHECK(report.holes_filled == 1);
  CHECK(report.faces_added == 16);
  CHECK(report.holes_left_open == 0);
  CHECK(filled.V.rows() == holed.V.rows() + 1);
  CHECK(count_boundary_edges(filled.F) == 0);
  CHECK(closed_and_oriented(filled.F));
  // The fan lies in the plane of the hole: the area and the enclosed volume come back exactly.
  CHECK(face_areas(filled).sum() == Approx(face_areas(cube).sum()).epsilon(1e-12));
  CHECK(signed_volume(filled) == Approx(1.0).epsilon(1e-12));
  // The first vertices and faces are the frame's own, unchanged.
  CHECK(filled.V.topRows(holed.V.rows()) == holed.V);
  CHECK(filled.F.topRows(holed.F.rows()) == holed.F);
}

TEST_CASE("fill_holes leaves loops longer than the bound open", "[mesh_repair]") {
  const TriangleSoup cube = box(Eigen::Vector3d(1, 1, 1), 8);
  const TriangleSoup holed = without_faces(cube, [](const TriangleSoup& m, Eigen::Index f) {
    const Eigen::Vector3d c = face_centre(m, f);
    return (c.y() > 0.499 && std::abs(c.x()) < 0.25 && std::abs(c.z()) < 0.25) ||
           (c.y() < -0.499 && c.x() > 0.25 && c.x() < 0.375 && c.z() > 0.25 && c.z() < 0.375);
  });
  REQUIRE(count_boundary_edges(holed.F) == 16 + 4);
  TriangleSoup filled = holed;
  const MeshRepairReport report = fill_holes(filled, 15);
  CHECK(report.holes_filled == 1);       // the small square of 4 edges
  CHECK(report.holes_left_open == 1);    // the 16-edge one
  CHECK(count_boundary_edges(filled.F) == 16);
  TriangleSoup none = holed;
  CHECK(fill_holes(none, 3).holes_filled == 0);
  CHECK(none.F == holed.F);
}

TEST_CASE("fill_holes closes a three-edge hole with one triangle and no new vertex", "[mesh_repair]") {
  const TriangleSoup sphere = icosphere(2);
  TriangleSoup holed = without_faces(sphere, [](const TriangleSoup&, Eigen::Index f) { return f == 17; });
  const MeshRepairReport report = fill_holes(holed, 10);
  CHECK(report.holes_filled == 1);
  CHECK(report.faces_added == 1);
  CHECK(holed.V.rows() == sphere.V.rows());
  CHECK(closed_and_oriented(holed.F));
  CHECK(signed_volume(holed) == Approx(signed_volume(sphere)).epsilon(1e-12));
}

TEST_CASE("fill_holes leaves a chain of inconsistently oriented faces open", "[mesh_repair]") {
  // Two triangles sharing an edge, the second flipped: the boundary is two chains, not a loop.
  TriangleSoup strip;
  strip.V.resize(4, 3);
  strip.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  strip.F.resize(2, 3);
  strip.F << 0, 1, 2, 1, 2, 3;  // edge 1-2 runs 1 -> 2 in both faces
  const MeshRepairReport report = fill_holes(strip, 10);
  CHECK(report.holes_filled == 0);
  CHECK(report.holes_left_open >= 1);
  CHECK(strip.F.rows() == 2);
}

TEST_CASE("taubin_smooth removes vertex noise without shrinking the shape", "[mesh_repair]") {
  const TriangleSoup sphere = icosphere(4);  // 2,562 vertices, edges about 0.08
  TriangleSoup noisy = sphere;
  std::mt19937_64 random(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (Eigen::Index v = 0; v < noisy.V.rows(); ++v)
    for (int c = 0; c < 3; ++c) noisy.V(v, c) += noise(random);
  const double before = rms_radius_error(noisy, 1.0);
  TriangleSoup smoothed = noisy;
  taubin_smooth(smoothed, 10);
  const double after = rms_radius_error(smoothed, 1.0);
  CHECK(before > 0.009);
  CHECK(after < 0.5 * before);
  // Plain Laplacian smoothing (mu = 0) of the same strength shrinks the sphere; Taubin's does not.
  double mean_radius = 0.0;
  for (Eigen::Index v = 0; v < smoothed.V.rows(); ++v) mean_radius += smoothed.V.row(v).norm();
  mean_radius /= static_cast<double>(smoothed.V.rows());
  CHECK(std::abs(mean_radius - 1.0) < 0.003);
  TriangleSoup laplacian = noisy;
  taubin_smooth(laplacian, 10, 0.5, 0.0);
  double laplacian_radius = 0.0;
  for (Eigen::Index v = 0; v < laplacian.V.rows(); ++v) laplacian_radius += laplacian.V.row(v).norm();
  laplacian_radius /= static_cast<double>(laplacian.V.rows());
  CHECK(1.0 - laplacian_radius > 3.0 * std::abs(mean_radius - 1.0));
}

TEST_CASE("taubin_smooth does not depend on the vertex order and leaves loose vertices", "[mesh_repair]") {
  TriangleSoup mesh = icosphere(2);
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    for (int c = 0; c < 3; ++c) mesh.V(v, c) += jitter(random);
  // The same mesh with its vertices in reverse order and one vertex in no face appended.
  const Eigen::Index n = mesh.V.rows();
  TriangleSoup reversed;
  reversed.V.resize(n + 1, 3);
  for (Eigen::Index v = 0; v < n; ++v) reversed.V.row(n - 1 - v) = mesh.V.row(v);
  reversed.V.row(n) = Eigen::RowVector3d(5, 5, 5);
  reversed.F = mesh.F;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) reversed.F(f, c) = static_cast<int>(n - 1 - mesh.F(f, c));
  taubin_smooth(mesh, 5);
  taubin_smooth(reversed, 5);
  double worst = 0.0;
  for (Eigen::Index v = 0; v < n; ++v) worst = std::max(worst, (mesh.V.row(v) - reversed.V.row(n - 1 - v)).norm());
  CHECK(worst < 1e-14);
  CHECK(reversed.V.row(n) == Eigen::RowVector3d(5, 5, 5));
}

TEST_CASE("repair_mesh fills, then smooths the fans with the rest", "[mesh_repair]") {
  const TriangleSoup sphere = icosphere(4);
  const TriangleSoup holed = without_faces(sphere, [](const TriangleSoup& m, Eigen::Index f) {
    return face_centre(m, f).y() > 0.97;  // a cap around the pole
  });
  REQUIRE(count_boundary_edges(holed.F) > 3);
  TriangleSoup repaired = holed;
  const MeshRepairReport report = repair_mesh(repaired, MeshRepairOptions{1000, 5});
  CHECK(report.holes_filled == 1);
  CHECK(closed_and_oriented(repaired.F));
  // The fan's apex starts in the flat plane of the cut and smoothing lifts it towards the sphere.
  const Eigen::Index apex = holed.V.rows();
  TriangleSoup flat = holed;
  fill_holes(flat, 1000);
  CHECK(repaired.V(apex, 1) > flat.V(apex, 1));
  CHECK(MeshRepairOptions{}.any() == false);
  TriangleSoup untouched = holed;
  repair_mesh(untouched, MeshRepairOptions{});
  CHECK(untouched.V == holed.V);
  CHECK(untouched.F == holed.F);
}

TEST_CASE("fill_holes gives two holes that touch at a vertex a fan each, whatever the order", "[mesh_repair]") {
  const TriangleSoup cube = box(Eigen::Vector3d(1, 1, 1), 8);
  // Two cells of the top side, diagonal neighbours: square holes sharing one corner.
  const TriangleSoup holed = without_faces(cube, [](const TriangleSoup& m, Eigen::Index f) {
    const Eigen::Vector3d c = face_centre(m, f);
    if (c.y() < 0.499) return false;
    const bool a = c.x() > 0.0 && c.x() < 0.125 && c.z() > 0.0 && c.z() < 0.125;
    const bool b = c.x() > 0.125 && c.x() < 0.25 && c.z() > 0.125 && c.z() < 0.25;
    return a || b;
  });
  REQUIRE(count_boundary_edges(holed.F) == 8);
  // The walk's order follows the vertex and face numbering: try many.
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    INFO("seed " << seed);
    std::vector<int> order(static_cast<std::size_t>(holed.V.rows()));
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 random(seed);
    std::shuffle(order.begin(), order.end(), random);
    TriangleSoup mesh;
    mesh.V.resize(holed.V.rows(), 3);
    for (Eigen::Index v = 0; v < holed.V.rows(); ++v) mesh.V.row(order[static_cast<std::size_t>(v)]) = holed.V.row(v);
    std::vector<Eigen::Index> faces(static_cast<std::size_t>(holed.F.rows()));
    std::iota(faces.begin(), faces.end(), Eigen::Index{0});
    std::shuffle(faces.begin(), faces.end(), random);
    mesh.F.resize(holed.F.rows(), 3);
    for (Eigen::Index f = 0; f < holed.F.rows(); ++f)
      for (int c = 0; c < 3; ++c) mesh.F(f, c) = order[static_cast<std::size_t>(holed.F(faces[static_cast<std::size_t>(f)], c))];
    const MeshRepairReport report = fill_holes(mesh, 4);
    CHECK(report.holes_filled == 2);
    CHECK(report.faces_added == 8);
    CHECK(report.holes_left_open == 0);
    CHECK(closed_and_oriented(mesh.F));
    CHECK(signed_volume(mesh) == Approx(1.0).epsilon(1e-12));
  }
}
