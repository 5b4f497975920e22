// Pose-oblivious signature (Gal, Shamir, Cohen-Or 2007): DF with Embree, CF on the geodesic
// graph, DF / CF / CDF histograms.

#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <functional>

#include "descriptor_checks.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/cdf_histogram.hpp"
#include "seqsim/descriptors/cf_histogram.hpp"
#include "seqsim/descriptors/d2_shape_distribution.hpp"
#include "seqsim/descriptors/df_histogram.hpp"
#include "seqsim/descriptors/pose_oblivious_values.hpp"
#include "seqsim/geometry/centricity.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/ray_scene.hpp"
#include "seqsim/geometry/shape_diameter.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/io/obj_writer.hpp"
#include "seqsim/pipeline/run.hpp"
#include "seqsim/sequences/synthetic_sequence.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

constexpr double pi = 3.14159265358979323846;

/// Flips every face when the signed volume is negative, so builders need not care.
void orient_outward(TriangleSoup& mesh) {
  double volume = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    volume += Eigen::Vector3d(mesh.V.row(mesh.F(f, 0)))
                  .dot(Eigen::Vector3d(mesh.V.row(mesh.F(f, 1))).cross(Eigen::Vector3d(mesh.V.row(mesh.F(f, 2)))));
  if (volume < 0.0) mesh.F.col(1).swap(mesh.F.col(2));
}

/// A closed tube of radius radius(s) around a curve in the xz-plane, s in [0, 1] by arc length,
/// with flat caps: \p rings + 1 rings of \p segments vertices and two cap centres.
TriangleSoup tube(const std::function<Eigen::Vector3d(double)>& curve, const std::function<double(double)>& radius,
                  int rings, int segments) {
  TriangleSoup mesh;
  mesh.V.resize((rings + 1) * segments + 2, 3);
  const Eigen::Vector3d binormal(0.0, 1.0, 0.0);
  for (int i = 0; i <= rings; ++i) {
    const double s = static_cast<double>(i) / rings;
    const double h = 1e-4;
    const Eigen::Vector3d tangent = (curve(std::min(1.0, s + h)) - curve(std::max(0.0, s - h))).normalized();
    const Eigen::Vector3d normal = binormal.cross(tangent);
    for (int j = 0; j < segments; ++j) {
      const double a = 2.0 * pi * j / segments;
      mesh.V.row(i * segments + j) = (curve(s) + radius(s) * (std::cos(a) * normal + std::sin(a) * binormal)).transpose();
    }
  }
  const int first = (rings + 1) * segments, last = first + 1;
  mesh.V.row(first) = curve(0.0).transpose();
  mesh.V.row(last) = curve(1.0).transpose();
  std::vector<Eigen::Vector3i> faces;
  auto at = [&](int i, int j) { return i * segments + (j % segments); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      faces.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      faces.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  for (int j = 0; j < segments; ++j) {
    faces.emplace_back(first, at(0, j + 1), at(0, j));
    faces.emplace_back(last, at(rings, j), at(rings, j + 1));
  }
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) mesh.F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  orient_outward(mesh);
  return mesh;
}

/// A "body": a thick trunk (s < 0.4) narrowing into a thin limb (s > 0.5) of radius \p limb,
/// length 3, lying along x; \p bend_degrees bends the limb at s = 0.7 around a circular "elbow"
/// of radius 0.4 (arc length preserved: the same body in another pose).
TriangleSoup body(double limb, double bend_degrees, int rings = 120, int segments = 32) {
  const double length = 3.0, elbow_at = 0.7 * length, elbow_radius = 0.4;
  const double bend = bend_degrees * pi / 180.0, elbow_length = elbow_radius * bend;
  auto curve = [=](double s) {
    const double x = s * length;
    if (x <= elbow_at || bend == 0.0) return Eigen::Vector3d(x, 0.0, 0.0);
    const double along = std::min(x - elbow_at, elbow_length), angle = along / elbow_radius;
    Eigen::Vector3d p(elbow_at + elbow_radius * std::sin(angle), 0.0, elbow_radius * (1.0 - std::cos(angle)));
    if (x - elbow_at > elbow_length) p += (x - elbow_at - elbow_length) * Eigen::Vector3d(std::cos(bend), 0.0, std::sin(bend));
    return p;
  };
  auto radius = [=](double s) {
    const double trunk = 0.35;
    if (s <= 0.4) return trunk;
    if (s >= 0.5) return limb;
    const double t = (s - 0.4) / 0.1;
    return trunk + (limb - trunk) * 0.5 * (1.0 - std::cos(pi * t));
  };
  return tube(curve, radius, rings, segments);
}

TriangleSoup two_spheres(double r1, double r2, double gap) {
  const TriangleSoup a = icosphere(4, r1);
  TriangleSoup b = icosphere(4, r2);
  b.V.col(0).array() += r1 + r2 + gap;
  TriangleSoup both;
  both.V.resize(a.V.rows() + b.V.rows(), 3);
  both.V << a.V, b.V;
  both.F.resize(a.F.rows() + b.F.rows(), 3);
  both.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return both;
}

FrameContext frame_of(const TriangleSoup& mesh, std::uint64_t seed = 7) {
  return FrameContext(mesh, 0, seed, RunContext::from_first_frame(mesh));
}

double chi2(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return metric_distance(Metric::ChiSquare, a, b); }

}  // namespace

TEST_CASE("the cone samples its cap uniformly and the outlier rule keeps the middle 60 percent") {
  const ShapeDiameterOptions options;
  const auto directions = cone_directions(options, 0.3);
  REQUIRE(directions.size() == 50);
  double mean_cos = 0.0;
  for (const auto& d : directions) {
    CHECK(d.norm() == Approx(1.0));
    CHECK(d.z() >= std::cos(pi / 3.0) - 1e-12);  // within 60 degrees of the axis
    mean_cos += d.z() / 50.0;
  }
  CHECK(mean_cos == Approx(0.75));  // uniform over the cap: cos theta uniform in [1/2, 1]
  std::vector<double> lengths;
  for (int k = 50; k >= 1; --k) lengths.push_back(k);
  CHECK(trimmed_mean(lengths, 0.1, 0.3) == Approx(20.5));  // 6..35 kept
  std::vector<double> one{3.0};
  CHECK(trimmed_mean(one, 0.1, 0.3) == 3.0);
}

TEST_CASE("DF of a sphere is the cone-averaged chord 2R cos(theta) under the sampling and outlier rule") {
  const double R = 1.5;
  const TriangleSoup sphere = icosphere(4, R);
  const RayScene scene(sphere);
  for (double angle : {120.0, 60.0}) {
    ShapeDiameterOptions options;
    options.cone_angle = angle;
    // Chords of a sphere are 2R cos(theta): the same trimmed mean over the pattern's polar angles.
    std::vector<double> chords;
    for (const auto& d : cone_directions(options)) chords.push_back(2.0 * R * d.z());
    const double expected = trimmed_mean(chords, options.trim_low, options.trim_high);
    // Continuous closed form: cos theta uniform on [c, 1] keeps quantiles 0.1..0.7, mean at 0.4.
    const double c = std::cos(angle * pi / 360.0);
    CHECK(expected == Approx(2.0 * R * (c + 0.4 * (1.0 - c))).epsilon(1e-3));
    const ShapeDiameterValues df = shape_diameter(sphere, scene, options, 3);
    INFO("cone " << angle << " expected " << expected);
    CHECK(df.counts.missed == 0);
    CHECK(df.counts.rejected == 0);
    CHECK(df.raw.minCoeff() == Approx(expected).epsilon(0.01));
    CHECK(df.raw.maxCoeff() == Approx(expected).epsilon(0.01));
    CHECK(df.normalized.minCoeff() > 0.99);
  }
  CHECK(2.0 * R * (0.5 + 0.4 * 0.5) == Approx(1.4 * R));  // the default cone: DF = 1.4 R
}

TEST_CASE("DF of a long cylinder away from the caps is the trimmed mean of its chords, about 0.91 of the diameter") {
  const double r = 0.5, height = 12.0;
  const TriangleSoup tube_mesh = cylinder(r, height, 64, 96);
  const ShapeDiameterOptions options;
  // An infinite cylinder's chord at polar angle theta and azimuth phi (from the circumference):
  // 2 r cos(theta) / (cos^2 theta + sin^2 theta cos^2 phi); averaged over the cone's azimuth.
  double reference = 0.0;
  const int turns = 360;
  for (int k = 0; k < turns; ++k) {
    std::vector<double> chords;
    for (const auto& d : cone_directions(options, 2.0 * pi * k / turns)) {
      const double cos_t = d.z(), sin_t = std::sqrt(1.0 - d.z() * d.z());
      const double cos_p = sin_t > 0.0 ? d.x() / sin_t : 1.0;
      chords.push_back(2.0 * r * cos_t / (cos_t * cos_t + sin_t * sin_t * cos_p * cos_p));
    }
    reference += trimmed_mean(chords, options.trim_low, options.trim_high) / turns;
  }
  CHECK(reference == Approx(0.912 * 2.0 * r).epsilon(0.01));
  const ShapeDiameterValues df = shape_diameter(tube_mesh, RayScene(tube_mesh), options, 5);
  double mean = 0.0;
  int count = 0;
  for (Eigen::Index i = 0; i < tube_mesh.V.rows(); ++i) {
    if (std::abs(tube_mesh.V(i, 2)) > height / 2 - 4 * r || std::abs(tube_mesh.V.row(i).head<2>().norm() - r) > 1e-9)
      continue;
    CHECK(df.smoothed[i] == Approx(reference).epsilon(0.03));
    mean += df.smoothed[i];
    ++count;
  }
  REQUIRE(count > 1000);
  CHECK(mean / count == Approx(reference).epsilon(0.01));
}

TEST_CASE("two separate spheres of radii 1 and 2 give a DF histogram with two modes in the right bins") {
  const TriangleSoup mesh = two_spheres(1.0, 2.0, 0.5);
  const Eigen::VectorXd h = test::describe_frame(DFHistogram(), mesh);
  REQUIRE(h.size() == 64);
  CHECK(h.sum() == Approx(1.0));
  // DF 1.4 and 2.8, normalised 0.5 (bin 32, or 31 by faceting) and 1 (last bin); area 1 : 4.
  CHECK(h[31] + h[32] == Approx(0.2).margin(0.01));
  CHECK(h[63] == Approx(0.8).margin(0.01));
  CHECK(h.sum() - h[31] - h[32] - h[63] < 0.01);
}

TEST_CASE("CF on a sphere is constant at pi R / 2 and short-cut edges bring graph distances closer to geodesics") {
  const double R = 1.0;
  const TriangleSoup sphere = icosphere(3, R);
  CentricityOptions exact;
  exact.exact = 1;
  const CentricityValues with = centricity(sphere, exact, 1);
  exact.shortcut_edges = 0;
  const CentricityValues without = centricity(sphere, exact, 1);
  const double geodesic_mean = pi * R / 2.0;  // mean of R * angle over the sphere
  const double error_with = with.mean_distance.mean() / geodesic_mean - 1.0;
  const double error_without = without.mean_distance.mean() / geodesic_mean - 1.0;
  INFO("relative error with short-cuts " << error_with << ", without " << error_without);
  CHECK(error_with > -0.01);  // graph paths never cut through the volume
  CHECK(error_with < 0.05);
  CHECK(error_with < 0.6 * error_without);
  CHECK(with.normalized.minCoeff() > 0.98);
  CHECK(with.exact);
  CHECK(with.components == 1);
  CHECK(with.linking_edges == 0);
}

TEST_CASE("CF fast mode estimates the exact histogram with a small error on a few-thousand-vertex body") {
  const TriangleSoup mesh = body(0.12, 0.0, 80, 32);
  REQUIRE(mesh.V.rows() > 2500);
  const GeodesicGraph graph(mesh);
  CentricityOptions exact_options;
  exact_options.exact = 1;
  const CentricityValues exact = centricity(graph, exact_options, 1);
  const FrameContext frame = frame_of(mesh);
  const Eigen::VectorXd& weights = frame_vertex_weights(frame);
  const Eigen::VectorXd exact_histogram = weighted_unit_histogram(exact.normalized, weights, 64);
  CentricityOptions fast;  // defaults
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const CentricityValues sampled = centricity(graph, fast, seed);
    CHECK_FALSE(sampled.exact);
    CHECK(sampled.sources == fast.sources);
    const Eigen::VectorXd h = weighted_unit_histogram(sampled.normalized, weights, 64);
    const double l1 = metric_distance(Metric::L1, h, exact_histogram);
    const double worst = (sampled.normalized - exact.normalized).cwiseAbs().maxCoeff();
    WARN("CF fast (" << fast.sources << " sources) vs exact on " << mesh.V.rows() << " vertices, seed " << seed
                     << ": histogram L1 " << l1 << ", chi2 " << chi2(h, exact_histogram)
                     << ", largest per-vertex error " << worst);
    CHECK(l1 < 0.2);  // histogram L1 is sensitive: a 0.5% shift of smooth CF values moves a third of a bin
    CHECK(chi2(h, exact_histogram) < 0.04);
    CHECK(worst < 0.015);
  }
}

TEST_CASE("DF, CF and CDF are invariant to rigid motion, uniform scale, relabelling and re-tessellation") {
  const DFHistogram df;
  const CFHistogram cf;
  const CDFHistogram cdf;
  struct Case {
    std::string name;
    TriangleSoup a, b;
  };
  const TriangleSoup shape = body(0.12, 40.0);
  const Eigen::Matrix3d R = test::some_rotation();
  std::vector<Case> cases = {
      {"rigid + scale", shape, transformed(shape, R, Eigen::Vector3d(0.3, -2.0, 5.0), 2.5)},
      {"relabelled", shape, test::relabelled(shape)},
      {"re-tessellated body", shape, body(0.12, 40.0, 84, 22)},
      {"re-tessellated torus", torus(1.0, 0.3, 96, 48), torus(1.0, 0.3, 60, 30)},
  };
  // Reference scale, per descriptor: the distance between two different bodies.
  const TriangleSoup other = body(0.22, 40.0);
  const FrameContext shape_frame = frame_of(shape), other_frame = frame_of(other);
  const std::vector<const Descriptor*> descriptors = {&df, &cf, &cdf};
  std::vector<double> different;
  for (const Descriptor* d : descriptors) different.push_back(chi2(d->compute(shape_frame), d->compute(other_frame)));
  for (const Case& c : cases) {
    const FrameContext a = frame_of(c.a), b = frame_of(c.b);  // one DF and CF per mesh for all three
    for (std::size_t k = 0; k < descriptors.size(); ++k) {
      const Eigen::VectorXd x = descriptors[k]->compute(a), y = descriptors[k]->compute(b);
      const double distance = chi2(x, y);
      INFO(c.name << ", " << descriptors[k]->name() << ": chi2 " << distance << ", two bodies " << different[k]);
      CHECK(x.allFinite());
      CHECK(distance < 0.2 * different[k]);
    }
  }
}

TEST_CASE("pose-obliviousness: one body in two poses is much closer in CDF than two different bodies") {
  const TriangleSoup straight = body(0.12, 0.0), bent = body(0.12, 90.0), other = body(0.22, 0.0);
  const CDFHistogram cdf;
  const D2ShapeDistribution d2;
  const Eigen::VectorXd s = test::describe_frame(cdf, straight), b = test::describe_frame(cdf, bent),
                        o = test::describe_frame(cdf, other);
  const double poses = chi2(s, b), bodies = chi2(s, o);
  // The pose-sensitive D2 on the same shapes, to show the contrast.
  const Eigen::VectorXd ds = test::describe_frame(d2, straight), db = test::describe_frame(d2, bent),
                        dother = test::describe_frame(d2, other);
  const double d2_poses = metric_distance(Metric::L2, ds, db), d2_bodies = metric_distance(Metric::L2, ds, dother);
  WARN("CDF chi2: two poses " << poses << ", two bodies " << bodies << " (ratio " << poses / bodies
                              << "); D2 L2: two poses " << d2_poses << ", two bodies " << d2_bodies << " (ratio "
                              << d2_poses / d2_bodies << ")");
  CHECK(poses < 0.2 * bodies);
  CHECK(poses / bodies < 0.5 * (d2_poses / d2_bodies));
}

TEST_CASE("pose-obliviousness on generated humanoids: poses of one body are closer in CDF than two bodies") {
  SyntheticSequenceParameters p;
  p.motion = "dance";
  p.frames = 40;
  p.target_vertices = 4000;
  const SyntheticSequence dancer(p);
  p.body = "stocky";
  const SyntheticSequence stocky(p);
  const CDFHistogram cdf;
  const D2ShapeDistribution d2;
  // Frames 0 and 5 of the dance (a kick and an arm swing apart: D2 moves more than between the
  // two bodies); the stocky body in frame 0.
  const TriangleSoup a = dancer.frame(0), b = dancer.frame(5), c = stocky.frame(0);
  const FrameContext fa = frame_of(a), fb = frame_of(b), fc = frame_of(c);
  const double poses = chi2(cdf.compute(fa), cdf.compute(fb)), bodies = chi2(cdf.compute(fa), cdf.compute(fc));
  const double d2_poses = metric_distance(Metric::L2, d2.compute(fa), d2.compute(fb));
  const double d2_bodies = metric_distance(Metric::L2, d2.compute(fa), d2.compute(fc));
  WARN("humanoid (" << a.V.rows() << " vertices), CDF chi2: two poses " << poses << ", two bodies " << bodies
                    << " (ratio " << poses / bodies << "); D2 L2: two poses " << d2_poses << ", two bodies "
                    << d2_bodies << " (ratio " << d2_poses / d2_bodies << ")");
  CHECK(poses < 0.4 * bodies);
  CHECK(poses / bodies < 0.5 * (d2_poses / d2_bodies));
}

TEST_CASE("a mesh with a hole and a mesh with two components give finite values and count the missed rays") {
  SECTION("hole") {
    TriangleSoup sphere = icosphere(4, 1.0);
    // Remove the faces of a polar cap: an open sphere.
    std::vector<Eigen::Index> keep;
    for (Eigen::Index f = 0; f < sphere.F.rows(); ++f) {
      const Eigen::Vector3d centre =
          (sphere.V.row(sphere.F(f, 0)) + sphere.V.row(sphere.F(f, 1)) + sphere.V.row(sphere.F(f, 2))).transpose() / 3.0;
      if (centre.z() < 0.8) keep.push_back(f);
    }
    TriangleSoup open = sphere;
    open.F.resize(static_cast<Eigen::Index>(keep.size()), 3);
    for (std::size_t k = 0; k < keep.size(); ++k) open.F.row(static_cast<Eigen::Index>(k)) = sphere.F.row(keep[k]);
    const FrameContext frame = frame_of(open);
    const ShapeDiameterValues& values = frame_shape_diameter(frame, ShapeDiameterOptions{});
    WARN("open sphere: " << values.counts.cast << " rays, " << values.counts.missed << " missed, "
                         << values.counts.rejected << " rejected, " << values.counts.points_without_value
                         << " vertices without a hit");
    CHECK(values.counts.missed > 0);
    CHECK(values.normalized.allFinite());
    CHECK(values.normalized.maxCoeff() == Approx(1.0));
    CHECK(frame_centricity(frame, CentricityOptions{}).normalized.allFinite());
    CHECK(DFHistogram().compute(frame).allFinite());
    CHECK(CFHistogram().compute(frame).allFinite());
    CHECK(CDFHistogram().compute(frame).allFinite());
  }
  SECTION("two components") {
    const TriangleSoup mesh = two_spheres(1.0, 0.5, 1.0);
    const FrameContext frame = frame_of(mesh);
    const CentricityValues& cf = frame_centricity(frame, CentricityOptions{});
    CHECK(cf.components == 2);
    CHECK(cf.linking_edges == 1);
    CHECK(cf.normalized.allFinite());
    CHECK(frame_shape_diameter(frame, ShapeDiameterOptions{}).normalized.allFinite());
    CHECK(CDFHistogram().compute(frame).allFinite());
    // Many components: every one is linked (a minimum spanning tree has components - 1 edges).
    TriangleSoup many;
    const TriangleSoup unit = icosphere(1, 0.2);
    many.V.resize(unit.V.rows() * 30, 3);
    many.F.resize(unit.F.rows() * 30, 3);
    for (int k = 0; k < 30; ++k) {
      many.V.middleRows(k * unit.V.rows(), unit.V.rows()) = unit.V.rowwise() + Eigen::RowVector3d(k % 6, k / 6, 0.1 * k);
      many.F.middleRows(k * unit.F.rows(), unit.F.rows()) = unit.F.array() + static_cast<int>(k * unit.V.rows());
    }
    const GeodesicGraph graph(many);
    CHECK(graph.components() == 30);
    CHECK(graph.linking_edge_count() == 29);
    CHECK(centricity(graph, CentricityOptions{}, 1).normalized.allFinite());
  }
  SECTION("no enclosed volume") {
    TriangleSoup square;
    square.V.resize(4, 3);
    square.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
    square.F.resize(2, 3);
    square.F << 0, 1, 2, 0, 2, 3;
    CHECK_THROWS_AS(test::describe_frame(DFHistogram(), square), NumericalError);
  }
}

TEST_CASE("values are shared per frame, do not depend on the thread count, and a refitted scene casts like a new one") {
  const TriangleSoup mesh = body(0.12, 30.0, 60, 16);
  const CDFHistogram cdf;
  const DFHistogram df;
  Eigen::VectorXd one, two;
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    one = test::describe_frame(cdf, mesh);
  }
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    two = test::describe_frame(cdf, mesh);
  }
  CHECK(one == two);
  const FrameContext frame = frame_of(mesh);
  const ShapeDiameterValues& first = frame_shape_diameter(frame, df.params().diameter);
  CHECK(&first == &frame_shape_diameter(frame, cdf.params().diameter));  // df and cdf share the DF
  ShapeDiameterOptions other;
  other.rays = 20;
  CHECK(&first != &frame_shape_diameter(frame, other));
  CHECK(&frame_ray_scene(frame) == &frame_ray_scene(frame));
  CHECK(&frame_ray_scene(frame, true) != &frame_ray_scene(frame, false));

  // Refit: the scene of one pose updated to another pose hits what a fresh scene hits.
  const TriangleSoup pose = body(0.12, 80.0, 60, 16);
  RayScenePool pool(true, 2);
  { const auto scene = pool.acquire(mesh); }
  const auto refitted = pool.acquire(pose);
  CHECK(pool.builds() == 1);
  CHECK(pool.refits() == 1);
  const RayScene fresh(pose, false);
  const ShapeDiameterValues a = shape_diameter(pose, *refitted, {}, 11), b = shape_diameter(pose, fresh, {}, 11);
  CHECK((a.raw - b.raw).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(a.counts.missed == b.counts.missed);
}

TEST_CASE("a run of df, cf and cdf gives the same matrices bit for bit on 1 and 2 threads") {
  const auto paths = test::write_breathing_sequence(test::fresh_directory("pose-threads"), 5);
  auto config = [&](int threads) {
    RunConfig c;
    c.frame_paths = paths;
    c.threads = threads;
    c.descriptors = {std::make_shared<DFHistogram>(), std::make_shared<CFHistogram>(), std::make_shared<CDFHistogram>()};
    return c;
  };
  const RunResult one = run_sequence(config(1)), two = run_sequence(config(2));
  REQUIRE(one.failed_frames == 0);
  REQUIRE(one.distances.size() == 3);
  for (std::size_t d = 0; d < 3; ++d) {
    INFO(one.descriptor_names[d]);
    CHECK(one.features[d] == two.features[d]);
    CHECK(one.distances[d] == two.distances[d]);
    CHECK(one.distances[d].maxCoeff() > 0.0f);  // the breathing ellipsoid changes shape
  }
}

TEST_CASE("per-vertex DF and CF are written as N x 1 arrays, and --per-vertex does it from the command line") {
  const TriangleSoup mesh = icosphere(3, 1.0);
  const std::string dir = test::fresh_directory("per-vertex");
  const std::vector<std::shared_ptr<Descriptor>> none;
  const auto write = per_vertex_writer(dir + "/per_vertex", {"df", "cf"}, none);
  const FrameContext frame(mesh, 4, 9, RunContext::from_first_frame(mesh));
  write(frame);
  const MatrixXfRowMajor df = read_npy(dir + "/per_vertex/4_df.npy"), cf = read_npy(dir + "/per_vertex/4_cf.npy");
  REQUIRE(df.rows() == mesh.V.rows());
  REQUIRE(df.cols() == 1);
  CHECK(cf.rows() == mesh.V.rows());
  CHECK(df(5, 0) == static_cast<float>(frame_shape_diameter(frame, {}).normalized[5]));
  CHECK_THROWS_AS(per_vertex_writer(dir, {"dff"}, none), OptionError);

  const std::string frames = test::fresh_directory("per-vertex-frames");
  const auto paths = test::write_breathing_sequence(frames, 3);
  const std::string out = test::fresh_directory("per-vertex-out");
  std::string log;
  REQUIRE(test::run_cli(frames + " -o " + out + " -d cdf --per-vertex df,cf -q", &log) == 0);
  INFO(log);
  for (int k = 0; k < 3; ++k) {
    const MatrixXfRowMajor values = read_npy(out + "/per_vertex/" + std::to_string(k) + "_df.npy");
    CHECK(values.rows() == 642);
    CHECK(values.maxCoeff() == Approx(1.0f));
    CHECK(std::filesystem::exists(out + "/per_vertex/" + std::to_string(k) + "_cf.npy"));
  }
  CHECK(test::run_cli(frames + " -o " + out + " -d cdf --per-vertex area -q", &log) == 2);
}
