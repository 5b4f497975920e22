#include <tbb/global_control.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "descriptor_checks.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/frame_volume.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/voxelization.hpp"
#include "seqsim/geometry/signed_volume.hpp"
#include "test_support.hpp"
#include "volume_test_shapes.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

double total_area(const TriangleSoup& mesh) { return face_areas(mesh).sum(); }

VolumeSamples voxelize(const TriangleSoup& mesh, double voxel_size, double hole_closing = 0.0, int subsamples = 1) {
  VoxelizationOptions options;
  options.voxel_size = voxel_size;
  options.hole_closing = hole_closing;
  options.subsamples = subsamples;
  return voxelize_interior(mesh, options);
}

/// Voxelizes at 64 voxels across the largest extent, as the descriptors do by default.
VolumeSamples voxelize64(const TriangleSoup& mesh, int subsamples) {
  return voxelize(mesh, bounding_box_extent(mesh).maxCoeff() / 64.0, 0.0, subsamples);
}

/// Tolerance on a voxelized volume from the voxel size: counting whole voxels can be off by up to
/// area x voxel x sqrt(3)/2 (every voxel the surface passes through misclassified); the
/// inside-fraction weights bring the error to second order, and we allow 3% of that bound (the
/// largest seen, 2.1%, is the thin box with 3 samples per voxel and axis: trilinear interpolation
/// of the distance rounds its edges).
double volume_tolerance(const TriangleSoup& mesh, double voxel_size) {
  return 0.03 * total_area(mesh) * voxel_size * std::sqrt(3.0) / 2.0;
}

/// A copy without the faces \p drop says to drop.
template <class Drop>
TriangleSoup without_faces(const TriangleSoup& mesh, Drop drop) {
  std::vector<int> kept;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    if (!drop(f)) kept.push_back(static_cast<int>(f));
  TriangleSoup out{mesh.V, Faces(static_cast<Eigen::Index>(kept.size()), 3)};
  for (std::size_t k = 0; k < kept.size(); ++k) out.F.row(static_cast<Eigen::Index>(k)) = mesh.F.row(kept[k]);
  return out;
}

/// A copy without the faces whose centroid lies within \p degrees of the +z pole of a sphere.
TriangleSoup without_polar_cap(const TriangleSoup& sphere, double degrees) {
  const double limit = std::cos(degrees * M_PI / 180.0);
  return without_faces(sphere, [&](Eigen::Index f) {
    const Eigen::Vector3d c =
        (sphere.V.row(sphere.F(f, 0)) + sphere.V.row(sphere.F(f, 1)) + sphere.V.row(sphere.F(f, 2))) / 3.0;
    return c.normalized().z() >= limit;
  });
}

/// Largest distance from a point of the hole left by dropping faces around \p vertex to the hole's
/// rim, bounded by the largest distance from \p vertex to a vertex of those faces.
double hole_reach(const TriangleSoup& mesh, int vertex) {
  double reach = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    if ((mesh.F.row(f).array() == vertex).any())
      for (int k = 0; k < 3; ++k) reach = std::max(reach, (mesh.V.row(mesh.F(f, k)) - mesh.V.row(vertex)).norm());
  return reach;
}

/// Distance from p to the segment [a, b] (a point when a = b).
double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d e = b - a;
  const double squared = e.squaredNorm();
  const double t = squared > 0.0 ? std::clamp((p - a).dot(e) / squared, 0.0, 1.0) : 0.0;
  return (p - a - t * e).norm();
}

/// Distance from p to the triangle abc by the regions of its closest point (Ericson, Real-Time
/// Collision Detection, 5.1.5); a triangle of zero area is the union of its edges.
double triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c) {
  if (!((b - a).cross(c - a).norm() > 0.0))
    return std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a, bp = p - b, cp = p - c;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap), d3 = ab.dot(bp), d4 = ac.dot(bp), d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denominator = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denominator) + ac * (vc * denominator))).norm();
}

}  // namespace

TEST_CASE("narrow-band distances are the exact distances to the nearest triangle") {
  // A sphere, and a soup of random triangles with degenerate ones among them (a repeated corner,
  // three collinear corners, a point), and a tiny triangle, on grids whose rows are not a
  // multiple of the vector width.
  Rng rng(derive_seed(5, 0, 1));
  TriangleSoup soup;
  soup.V.resize(60, 3);
  for (Eigen::Index i = 0; i < soup.V.rows(); ++i)
    soup.V.row(i) = Eigen::RowVector3d(rng.uniform() * 2.0 - 1.0, rng.uniform() * 1.4 - 0.7, rng.uniform() - 0.5);
  soup.V.row(57) = 0.5 * (soup.V.row(55) + soup.V.row(56));  // collinear with 55 and 56
  soup.F.resize(23, 3);
  for (Eigen::Index f = 0; f < 20; ++f) soup.F.row(f) = Eigen::RowVector3i(3 * f, 3 * f + 1, 3 * f + 2);
  soup.F.row(20) = Eigen::RowVector3i(0, 0, 1);
  soup.F.row(21) = Eigen::RowVector3i(55, 56, 57);
  soup.F.row(22) = Eigen::RowVector3i(58, 58, 58);
  // A triangle of edges 1e-18 that is not flat, alone, next to the grid's first voxel (so that
  // its edges survive in grid coordinates): products of its edges underflow float.
  TriangleSoup tiny;
  tiny.V.resize(3, 3);
  tiny.V.row(0) = Eigen::RowVector3d(0.001, 0.0005, 0.0002);
  tiny.V.row(1) = tiny.V.row(0) + Eigen::RowVector3d(1e-18, 0.0, 0.0);
  tiny.V.row(2) = tiny.V.row(0) + Eigen::RowVector3d(0.0, 1e-18, 0.0);
  tiny.F = Faces(1, 3);
  tiny.F << 0, 1, 2;
  struct Case {
    std::string name;
    TriangleSoup mesh;
    VoxelGrid grid;
  };
  const std::vector<Case> cases = {
      {"sphere", icosphere(3, 1.0), VoxelGrid{0.07, Eigen::Vector3i(-17, -18, -19), Eigen::Vector3i(37, 35, 33)}},
      // The grid ends inside the sphere: vectors run past the end of rows next to the surface.
      {"sphere cut by the grid", icosphere(3, 1.0),
       VoxelGrid{0.07, Eigen::Vector3i(-17, -18, -19), Eigen::Vector3i(22, 35, 33)}},
      {"triangle soup", soup, VoxelGrid{0.05, Eigen::Vector3i(-23, -16, -12), Eigen::Vector3i(47, 31, 25)}},
      {"tiny triangle", tiny, VoxelGrid{0.05, Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(19, 17, 13)}}};
  for (const Case& c : cases)
    for (const float band : {1.0f, 3.0f}) {
      INFO(c.name << ", band " << band);
      const std::vector<float> distance = unsigned_distance_band(c.mesh, c.grid, band);
      const Eigen::Vector3i n = c.grid.size;
      REQUIRE(distance.size() == static_cast<std::size_t>(n.x() * n.y() * n.z()));
      double worst = 0.0;
      int in_band = 0;
      for (int k = 0; k < n.z(); ++k)
        for (int j = 0; j < n.y(); ++j)
          for (int i = 0; i < n.x(); ++i) {
            const Eigen::Vector3d p = c.grid.voxel_size * (c.grid.origin + Eigen::Vector3i(i, j, k)).cast<double>();
            double exact = std::numeric_limits<double>::infinity();
            for (Eigen::Index f = 0; f < c.mesh.F.rows(); ++f)
              exact = std::min(exact, triangle_distance(p, c.mesh.V.row(c.mesh.F(f, 0)), c.mesh.V.row(c.mesh.F(f, 1)),
                                                        c.mesh.V.row(c.mesh.F(f, 2))));
            exact /= c.grid.voxel_size;
            if (exact < band) ++in_band;
            const double got = distance[static_cast<std::size_t>((k * n.y() + j) * n.x() + i)];
            worst = std::max(worst, std::abs(got - std::min(exact, static_cast<double>(band))));
          }
      INFO(in_band << " voxels within the band");
      CHECK(in_band > (c.name == "tiny triangle" ? 2 : 500));
      CHECK(worst < 1e-4);
    }
}

TEST_CASE("voxelized volumes of a sphere, a cube and a torus match their exact volumes") {
  struct Case {
    std::string name;
    TriangleSoup mesh;
    double closed_form;  // of the smooth shape; the polyhedron differs by its tessellation
  };
  const std::vector<Case> cases = {{"sphere", icosphere(5, 1.0), 4.0 / 3.0 * M_PI},
                                   {"cube", box(Eigen::Vector3d(1.0, 1.0, 1.0), 4), 1.0},
                                   {"rotated cube",
                                    transformed(box(Eigen::Vector3d(1.0, 1.0, 1.0), 4), test::some_rotation(0.7),
                                                Eigen::Vector3d(0.013, 0.2, -0.05)),
                                    1.0},
                                   {"torus", torus(1.0, 0.3, 192, 96), 2.0 * M_PI * M_PI * 1.0 * 0.3 * 0.3},
                                   {"box 2 x 0.6 x 0.3", box(Eigen::Vector3d(2.0, 0.6, 0.3), 4), 2.0 * 0.6 * 0.3}};
  for (const Case& c : cases)
    for (int subsamples : {1, 3}) {
      INFO(c.name << ", " << subsamples << " samples per voxel and axis");
      const double exact = signed_volume(c.mesh);
      CHECK(exact == Approx(c.closed_form).epsilon(2e-3));  // tessellation error of the test meshes
      const VolumeSamples v = voxelize64(c.mesh, subsamples);
      const double tolerance = volume_tolerance(c.mesh, v.voxel_size);
      INFO("voxel volume " << v.volume() << ", exact " << exact << ", tolerance " << tolerance);
      CHECK(std::abs(v.volume() - exact) < tolerance);
      CHECK(v.inside_voxels > 0);
      CHECK((v.weights.array() > 0.0).all());
      CHECK((v.weights.array() <= 1.0).all());
      // The centroid of the solid: the origin for these symmetric shapes (shifted for the rotated cube).
      const Eigen::Vector3d expected_centroid =
          c.name == "rotated cube" ? Eigen::Vector3d(0.013, 0.2, -0.05) : Eigen::Vector3d::Zero();
      CHECK((v.centroid() - expected_centroid).norm() < 0.05 * v.voxel_size);
    }
}

TEST_CASE("voxelization gives the interior of inconsistently oriented and overlapping components") {
  const TriangleSoup sphere = icosphere(5, 1.0);
  const VolumeSamples reference = voxelize(sphere, 2.0 / 64);

  SECTION("every other face flipped") {
    TriangleSoup flipped = sphere;
    for (Eigen::Index f = 0; f < flipped.F.rows(); f += 2) std::swap(flipped.F(f, 1), flipped.F(f, 2));
    const VolumeSamples v = voxelize(flipped, 2.0 / 64);
    CHECK(v.volume() == Approx(reference.volume()).epsilon(1e-6));
  }
  SECTION("whole mesh inward-facing") {
    TriangleSoup inward = sphere;
    inward.F.col(1).swap(inward.F.col(2));
    CHECK(voxelize(inward, 2.0 / 64).volume() == Approx(reference.volume()).epsilon(1e-6));
  }
  SECTION("two overlapping spheres: the union, not the sum") {
    // Union of two unit balls with centres 1 apart: 2 V - lens, lens = pi (4R + d)(2R - d)^2 / 12.
    const double d = 1.0;
    const double lens = M_PI * (4.0 + d) * (2.0 - d) * (2.0 - d) / 12.0;
    const double ball = 4.0 / 3.0 * M_PI;
    const double tessellation = signed_volume(sphere) / ball;  // the icosphere's volume deficit
    const TriangleSoup both = test::merged({sphere, test::translated(sphere, Eigen::Vector3d(d, 0.0, 0.0))});
    const double voxel = 3.0 / 64;
    const VolumeSamples v = voxelize(both, voxel);
    const double expected = (2.0 * ball - lens) * tessellation;
    INFO("voxel volume " << v.volume() << ", union " << expected);
    CHECK(std::abs(v.volume() - expected) < volume_tolerance(both, voxel) + 1e-3 * expected);
    CHECK(v.volume() < 2.0 * signed_volume(sphere) - 0.9 * lens);
  }
}

TEST_CASE("holes up to the hole-closing width are sealed, an open surface is a failed frame") {
  const TriangleSoup sphere = icosphere(5, 1.0);
  const double voxel = 2.0 / 64;
  const double exact = signed_volume(sphere);

  // One face removed: every point of the hole is within the face's circumradius (about 0.6 voxel
  // here) of the rim, less than the 0.87-voxel wall: sealed without any hole closing.
  const Eigen::Vector3d a = sphere.V.row(sphere.F(0, 0)), b = sphere.V.row(sphere.F(0, 1)),
                        c = sphere.V.row(sphere.F(0, 2));
  const double circumradius = (a - b).norm() * (b - c).norm() * (c - a).norm() / (2.0 * (b - a).cross(c - a).norm());
  REQUIRE(circumradius < 0.8 * voxel);
  const VolumeSamples one_face = voxelize(without_faces(sphere, [](Eigen::Index f) { return f == 0; }), voxel);
  CHECK(std::abs(one_face.volume() - exact) < volume_tolerance(sphere, voxel));

  // All faces around a vertex removed, at a finer voxel: a hole whose rim is 1.2 to 1.85 voxels
  // from its centre. The 0.87-voxel wall lets the outside in; a hole closing of 1 voxel (wall
  // 1.87) seals it.
  const double fine = 2.0 / 96;
  const int vertex = sphere.F(0, 0);
  const double reach = hole_reach(sphere, vertex) / fine;
  INFO("hole reach " << reach << " voxels");
  REQUIRE(reach > 1.0);
  REQUIRE(reach < 1.85);
  const TriangleSoup holed =
      without_faces(sphere, [&](Eigen::Index f) { return (sphere.F.row(f).array() == vertex).any(); });
  CHECK_THROWS_WITH(voxelize(holed, fine), Contains("no interior"));
  const VolumeSamples sealed = voxelize(holed, fine, 1.0);
  INFO("sealed volume " << sealed.volume() << ", exact " << exact);
  CHECK(std::abs(sealed.volume() - exact) < volume_tolerance(sphere, fine));
  // Hole closing leaves an intact surface's volume as it was.
  CHECK(std::abs(voxelize(sphere, voxel, 1.0).volume() - exact) < volume_tolerance(sphere, voxel));
  CHECK(std::abs(voxelize(sphere, voxel, 2.0).volume() - exact) < volume_tolerance(sphere, voxel));

  // A 30 degree cap (a hole 1.0 wide: 32 voxels, 16 at the coarser voxel) floods without hole
  // closing and with a closing of 4 voxels (sealing up to 2 x 4.87 = 9.7 voxels).
  CHECK_THROWS_WITH(voxelize(without_polar_cap(sphere, 30.0), voxel), Contains("no interior"));
  CHECK_THROWS_AS(voxelize(without_polar_cap(sphere, 30.0), 2 * voxel, 4.0), NumericalError);
  // A flooded sphere around a sealed small one: the small sphere is inside, but most of the
  // surface encloses nothing, so the frame still fails instead of passing as a tiny solid.
  const TriangleSoup pocket = test::merged({without_polar_cap(sphere, 30.0), icosphere(3, 0.3)});
  CHECK_THROWS_WITH(voxelize(pocket, voxel), Contains("no interior") && Contains("of the surface encloses"));
  CHECK(voxelize(icosphere(3, 0.3), voxel).enclosing_fraction > 0.95);
  CHECK(voxelize(sphere, voxel).enclosing_fraction > 0.95);
  // A single triangle encloses nothing.
  TriangleSoup triangle;
  triangle.V = Vertices(3, 3);
  triangle.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  triangle.F = Faces(1, 3);
  triangle.F << 0, 1, 2;
  CHECK_THROWS_AS(voxelize(triangle, 1.0 / 64), NumericalError);
  // A frame far larger than the voxel size was chosen for is refused, not voxelized at 10^4 across.
  CHECK_THROWS_WITH(voxelize(sphere, 2.0 / 10000), Contains("much larger"));
}

TEST_CASE("the frame voxelization is computed once and shared, and its failure is remembered") {
  const TriangleSoup sphere = icosphere(3, 1.0);
  const FrameContext frame(sphere, 3, 1, RunContext::from_first_frame(sphere));
  const VolumeSamplingParameters defaults;
  const VolumeSamples& a = frame_volume(frame, defaults);
  CHECK(&a == &frame_volume(frame, defaults));
  VolumeSamplingParameters coarser;
  coarser.voxels = 32;
  CHECK(&a != &frame_volume(frame, coarser));  // another resolution is another voxelization
  CHECK(a.voxel_size == Approx(2.0 / 64));

  const TriangleSoup open = without_polar_cap(sphere, 30.0);
  const FrameContext bad(open, 5, 1, RunContext::from_first_frame(sphere));
  CHECK_THROWS_WITH(frame_volume(bad, defaults), Contains("frame 5") && Contains("no interior"));
  CHECK_THROWS_AS(frame_volume(bad, defaults), NumericalError);
}

TEST_CASE("voxelization and the volume descriptors give the same bits on 1 and 2 threads") {
  const TriangleSoup shape = test::tripod_in_general_position();
  const auto run = [&](std::size_t threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    VolumeSamples v = voxelize(shape, bounding_box_extent(shape).maxCoeff() / 64.0, 1.0, 3);
    const FrameContext frame(shape, 0, 9, RunContext::from_first_frame(shape));
    std::vector<Eigen::VectorXd> vectors;
    for (const char* name : {"volume-spherical-rotation", "spherical-harmonics", "volume-shell"})
      vectors.push_back(make_descriptor(name)->compute(frame));
    return std::make_pair(v, vectors);
  };
  const auto [one, one_vectors] = run(1);
  const auto [two, two_vectors] = run(2);
  REQUIRE(one.points.rows() == two.points.rows());
  CHECK(one.points == two.points);
  CHECK(one.weights == two.weights);
  for (std::size_t d = 0; d < one_vectors.size(); ++d) CHECK(one_vectors[d] == two_vectors[d]);
}
