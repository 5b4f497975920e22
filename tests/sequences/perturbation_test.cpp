#include "seqsim/sequences/perturbation.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/signed_volume.hpp"

using namespace seqsim;

namespace {

/// Largest | |v| - 1 | over the vertices: how far they are from the unit sphere.
double sphere_deviation(const TriangleSoup& mesh) {
  return (mesh.V.rowwise().norm().array() - 1.0).abs().maxCoeff();
}

bool same_mesh(const TriangleSoup& a, const TriangleSoup& b) {
  return a.V.rows() == b.V.rows() && a.F.rows() == b.F.rows() && a.V == b.V && a.F == b.F;
}

}  // namespace

TEST_CASE("remeshing gives each seed its own vertices and faces on the same surface") {
  const TriangleSoup sphere = icosphere(4);  // 2562 vertices
  PerturbationOptions options;
  options.remesh = true;
  const TriangleSoup a = perturbed(sphere, options, 2.0, 1), b = perturbed(sphere, options, 2.0, 2);
  for (const TriangleSoup* m : {&a, &b}) {
    CHECK(m->V.rows() >= static_cast<Eigen::Index>(0.94 * 2562));
    CHECK(m->V.rows() <= static_cast<Eigen::Index>(1.06 * 2562));
    CHECK(m->V.rows() != sphere.V.rows());
    CHECK(count_boundary_edges(m->F) == 0);  // still closed
    // Kept vertices are input vertices; new ones lie in the coarse faces, a chord's depth inside.
    CHECK(sphere_deviation(*m) < 0.05);
    CHECK(signed_volume(*m) == Approx(signed_volume(sphere)).epsilon(0.03));  // orientation kept
  }
  CHECK(a.V.rows() != b.V.rows());
  CHECK(same_mesh(perturbed(sphere, options, 2.0, 1), a));  // deterministic
}

TEST_CASE("holes remove about the asked fraction of the area and open the surface") {
  const TriangleSoup sphere = icosphere(4);
  PerturbationOptions options;
  options.holes = 0.05;  // ten holes of 0.5%
  const TriangleSoup holed = perturbed(sphere, options, 2.0, 3);
  const double before = face_areas(sphere).sum(), after = face_areas(holed).sum();
  const double removed = 1.0 - after / before;
  CHECK(removed >= 0.05);
  CHECK(removed < 0.055);  // each hole stops within one face of its area
  // Half of the surface, the most allowed: still a mesh.
  options.holes = 0.5;
  const TriangleSoup half = perturbed(sphere, options, 2.0, 4);
  CHECK(1.0 - face_areas(half).sum() / before == Approx(0.5).margin(0.03));
  CHECK(count_boundary_edges(holed.F) > 0);
  CHECK(holed.V.rows() < sphere.V.rows());  // vertices of removed faces are dropped
  for (Eigen::Index f = 0; f < holed.F.rows(); ++f) CHECK(holed.F.row(f).maxCoeff() < holed.V.rows());
}

TEST_CASE("noise moves vertices by the asked standard deviation, shuffling keeps the shape") {
  const TriangleSoup sphere = icosphere(5);  // 10242 vertices
  PerturbationOptions options;
  options.noise = 0.01;  // of an extent of 2: sigma = 0.02
  const TriangleSoup noisy = perturbed(sphere, options, 2.0, 4);
  REQUIRE(noisy.V.rows() == sphere.V.rows());
  const Eigen::ArrayXd d = (noisy.V - sphere.V).reshaped().array();
  const double sigma = std::sqrt(d.square().mean());
  CHECK(sigma == Approx(0.02).epsilon(0.03));
  CHECK(std::abs(d.mean()) < 0.001);
  CHECK(noisy.F == sphere.F);

  options = {};
  options.shuffle = true;
  const TriangleSoup mixed = perturbed(sphere, options, 2.0, 5);
  REQUIRE(mixed.V.rows() == sphere.V.rows());
  CHECK_FALSE(mixed.V == sphere.V);
  CHECK_FALSE(mixed.F == sphere.F);
  CHECK(face_areas(mixed).sum() == Approx(face_areas(sphere).sum()));
  CHECK(signed_volume(mixed) == Approx(signed_volume(sphere)));  // every face keeps its orientation
  std::vector<double> xs, ys;
  for (Eigen::Index v = 0; v < sphere.V.rows(); ++v) xs.push_back(sphere.V(v, 0)), ys.push_back(mixed.V(v, 0));
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  CHECK(xs == ys);  // the same vertices, another order
}

TEST_CASE("perturbation options out of range are refused") {
  const TriangleSoup sphere = icosphere(1);
  PerturbationOptions options;
  options.holes = 0.6;
  CHECK_THROWS_AS(perturbed(sphere, options, 2.0, 1), OptionError);
  options = {};
  options.noise = -0.1;
  CHECK_THROWS_AS(perturbed(sphere, options, 2.0, 1), OptionError);
  options.noise = 0.01;
  CHECK_THROWS_AS(perturbed(sphere, options, 0.0, 1), OptionError);
  CHECK(same_mesh(perturbed(sphere, PerturbationOptions{}, 2.0, 1), sphere));  // nothing asked, nothing done
}
