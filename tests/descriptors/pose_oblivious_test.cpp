// Pose-oblivious signature (Gal, Shamir, Cohen-Or 2007): the DF / CF / CDF histograms and the
// per-frame shared DF and CF values. The shape diameter, centricity, geodesic graph and ray scene
// themselves are tested in tests/geometry.

#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <filesystem>

#include "body_test_shapes.hpp"
#include "descriptor_checks.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/cdf_histogram.hpp"
#include "seqsim/descriptors/cf_histogram.hpp"
#include "seqsim/descriptors/d2_shape_distribution.hpp"
#include "seqsim/descriptors/df_histogram.hpp"
#include "seqsim/descriptors/pose_oblivious_values.hpp"
#include "seqsim/geometry/centricity.hpp"
#include "seqsim/geometry/geodesic_graph.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/shape_diameter.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/io/obj_writer.hpp"
#include "seqsim/pipeline/run.hpp"
#include "seqsim/sequences/synthetic_sequence.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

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

TEST_CASE("CF fast mode estimates the exact histogram with a small error on a few-thousand-vertex body") {
  const TriangleSoup mesh = test::limb_body(0.12, 0.0, 80, 32);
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
    CHECK(sampled.sources >= fast.sources);  // one per connected piece of a cell
    CHECK(sampled.sources < 2 * fast.sources);
    const Eigen::VectorXd h = weighted_unit_histogram(sampled.normalized, weights, 64);
    const double l1 = metric_distance(Metric::L1, h, exact_histogram);
    const double worst = (sampled.normalized - exact.normalized).cwiseAbs().maxCoeff();
    WARN("CF fast (" << fast.sources << " sources) vs exact on " << mesh.V.rows() << " vertices, seed " << seed
                     << ": histogram L1 " << l1 << ", chi2 " << chi2(h, exact_histogram)
                     << ", largest per-vertex error " << worst);
    // Histogram L1 is sensitive: a 0.5% shift of smooth CF values moves a third of a bin.
    // Measured with 128 cells: L1 0.039-0.086, chi2 0.009-0.024, worst 0.14-0.28% (the former
    // 256 random sources: worst up to 0.6%).
    CHECK(l1 < 0.12);
    CHECK(chi2(h, exact_histogram) < 0.04);
    CHECK(worst < 0.006);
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
  const TriangleSoup shape = test::limb_body(0.12, 40.0);
  const Eigen::Matrix3d R = test::some_rotation();
  std::vector<Case> cases = {
      {"rigid + scale", shape, transformed(shape, R, Eigen::Vector3d(0.3, -2.0, 5.0), 2.5)},
      {"relabelled", shape, test::relabelled(shape)},
      {"re-tessellated body", shape, test::limb_body(0.12, 40.0, 84, 22)},
      {"re-tessellated torus", torus(1.0, 0.3, 96, 48), torus(1.0, 0.3, 60, 30)},
  };
  // Reference scale, per descriptor: the distance between two different bodies.
  const TriangleSoup other = test::limb_body(0.22, 40.0);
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
      if (descriptors[k] == &cf && c.name == "re-tessellated torus") continue;  // below
      CHECK(distance < 0.2 * different[k]);
    }
  }
  // CF on a torus lies in [0.78, 1], 14 of the 64 bins, and its vertices sit on rings of equal
  // value (48 rings of the minor circle against 30), so even the exact all-pairs CF histograms
  // of the two tessellations are chi2 0.19 apart. The estimate must add no more than that.
  const Case& torus_case = cases.back();
  CFHistogramParameters all_pairs;
  all_pairs.centricity.exact = true;
  const CFHistogram exact_cf(all_pairs);
  const FrameContext a = frame_of(torus_case.a), b = frame_of(torus_case.b);
  const double exact_distance = chi2(exact_cf.compute(a), exact_cf.compute(b));
  const double fast_distance = chi2(cf.compute(a), cf.compute(b));
  INFO("torus, cf: chi2 " << fast_distance << ", exact all-pairs " << exact_distance);
  CHECK(exact_distance > 0.1);
  CHECK(fast_distance < exact_distance + 0.02);
}

TEST_CASE("pose-obliviousness: one body in two poses is much closer in CDF than two different bodies") {
  const TriangleSoup straight = test::limb_body(0.12, 0.0), bent = test::limb_body(0.12, 90.0), other = test::limb_body(0.22, 0.0);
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

TEST_CASE("values are shared per frame and do not depend on the thread count") {
  const TriangleSoup mesh = test::limb_body(0.12, 30.0, 60, 16);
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
