#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>

#include "descriptor_checks.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/descriptors/shape_histogram_descriptor.hpp"
#include "seqsim/descriptors/spherical_histogram_rotation.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"
#include "volume_test_shapes.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

/// The descriptor of \p mesh in a run whose first frame was \p first (so that L and the voxel
/// size are those of \p first, as for every later frame of a run).
Eigen::VectorXd in_run(const Descriptor& descriptor, const TriangleSoup& mesh, const TriangleSoup& first,
                       Axis up_axis = Axis::Y) {
  const FrameContext frame(mesh, 0, 7, RunContext::from_first_frame(first, up_axis));
  return descriptor.compute(frame);
}

/// A descriptor with parameters set; "samples" is skipped for volume-sampled ones.
std::unique_ptr<Descriptor> with(const std::string& name,
                                 std::initializer_list<std::pair<const char*, const char*>> params) {
  auto descriptor = make_descriptor(name);
  for (const auto& [key, value] : params)
    if (std::string(key) != "samples" || name.rfind("surface", 0) == 0) descriptor->set_parameter(key, value);
  return descriptor;
}

/// Plain L2 between the leading coarse histograms, without any search.
double unsearched(const Eigen::VectorXd& a, const Eigen::VectorXd& b, Eigen::Index histogram_size) {
  return (a.head(histogram_size) - b.head(histogram_size)).norm();
}

const std::vector<std::string> spherical_names = {"surface-spherical-pca", "surface-spherical-rotation",
                                                  "volume-spherical-pca", "volume-spherical-rotation"};

}  // namespace

TEST_CASE("volume shell histogram of a ball matches the closed-form shell volumes") {
  // Ball of radius R: L = 2R, outer radius 0.6 L = 1.2 R, shells of 0.12 R; the volume fraction
  // between r1 and r2 is (r2^3 - r1^3) / R^3.
  ShapeHistogramParameters coarse;  // a ball fills its box: 32 voxels x 2^3 samples suffice here
  coarse.volume.voxels = 32;
  coarse.volume.subsamples = 2;
  const ShapeHistogram shell(HistogramSampling::volume, HistogramPartition::shells, coarse);
  const Eigen::VectorXd h = test::describe_frame(shell, icosphere(4, 1.0));
  REQUIRE(h.size() == 10);
  CHECK(h.sum() == Approx(1.0));
  for (int k = 0; k < 10; ++k) {
    const double r1 = std::min(1.0, 0.12 * k), r2 = std::min(1.0, 0.12 * (k + 1));
    INFO("shell " << k);
    CHECK(h[k] == Approx(r2 * r2 * r2 - r1 * r1 * r1).margin(4e-3));
  }
}

TEST_CASE("spherical histogram of a sphere's surface puts the area of each polar band in closed form") {
  // Up y: the area fraction between polar angles t1 and t2 is (cos t1 - cos t2) / 2, all of it in
  // the shell of R (shell 8 of 10 over 1.2 R), spread evenly over the azimuth.
  const auto descriptor = with("surface-spherical-rotation", {{"samples", "400000"}});
  const Eigen::VectorXd v = test::describe_frame(*descriptor, icosphere(5, 1.0));
  const int Nb = 20, M = 40;
  const Eigen::VectorXd h = v.head(10 * Nb * M);
  CHECK(h.sum() == Approx(1.0));
  CHECK(h.segment(8 * Nb * M, Nb * M).sum() > 0.999);
  for (int p = 0; p < Nb; ++p) {
    INFO("polar bin " << p);
    const double band = h.segment(8 * Nb * M + p * M, M).sum();
    CHECK(band == Approx((std::cos(p * M_PI / Nb) - std::cos((p + 1) * M_PI / Nb)) / 2).margin(2e-3));
  }
  // Azimuth quadrants hold a quarter each.
  for (int q = 0; q < 4; ++q) {
    double quarter = 0.0;
    for (int p = 0; p < Nb; ++p) quarter += h.segment(8 * Nb * M + p * M + q * 10, 10).sum();
    CHECK(quarter == Approx(0.25).margin(3e-3));
  }
}

TEST_CASE("rotation search gives ~0 between a frame and the frame rotated about the up axis by any angle") {
  // Tolerance: the search is in steps of 1 degree, so a rotation by an arbitrary angle is undone up
  // to a residual of at most 0.5 degree; volume samples are also re-sampled on the voxel grid. The
  // bound is 1.5 x (the unsearched distance that a rotation by 0.5 degree itself causes + the
  // distance to a copy moved by a fraction of a voxel), and at most 15% of the unsearched distance
  // at the test angle.
  const TriangleSoup shape = test::tripod_in_general_position();
  for (const std::string name : {"surface-spherical-rotation", "volume-spherical-rotation"}) {
    for (Axis up_axis : {Axis::Y, Axis::Z, Axis::X}) {
      const int up = axis_index(up_axis);
      INFO(name << ", up axis " << up);
      const auto descriptor = with(name, {{"samples", "200000"}});
      const Eigen::Index size = 10 * 20 * 40;
      const Eigen::VectorXd base = in_run(*descriptor, shape, shape, up_axis);
      CHECK(descriptor->distance(base, base) < 1e-7);
      const double half_step = unsearched(
          base,
          in_run(*descriptor, transformed(shape, test::rotation_about(up, 0.5), Eigen::Vector3d::Zero()), shape, up_axis),
          size);
      const double resampling = descriptor->distance(
          base, in_run(*descriptor, test::translated(shape, Eigen::Vector3d(0.0123, -0.0371, 0.0219)), shape, up_axis));
      for (double angle : {37.3, 123.71, 251.55, -8.6}) {
        INFO("angle " << angle);
        const TriangleSoup rotated =
            transformed(shape, test::rotation_about(up, angle), Eigen::Vector3d(0.3, -0.2, 0.1));
        const Eigen::VectorXd other = in_run(*descriptor, rotated, shape, up_axis);
        const double searched = descriptor->distance(base, other);
        const double plain = unsearched(base, other, size);
        INFO("searched " << searched << ", unsearched " << plain << ", half-step " << half_step << ", resampling "
                         << resampling);
        CHECK(searched <= 1.5 * (half_step + resampling));
        CHECK(searched <= 0.15 * plain);
        CHECK(descriptor->distance(other, base) == Approx(searched).margin(1e-12));  // symmetric
      }
    }
  }
}

TEST_CASE("the optional tilt search also undoes a small tilt of the up axis") {
  const TriangleSoup shape = test::tripod_in_general_position();
  const TriangleSoup tilted =
      transformed(shape, test::rotation_about(1, 40.4) * test::rotation_about(0, 5.0), Eigen::Vector3d::Zero());
  const auto upright = with("surface-spherical-rotation", {{"samples", "200000"}});
  const auto tilting =
      with("surface-spherical-rotation", {{"samples", "200000"}, {"tilt_max", "10"}, {"tilt_step", "5"}});
  const double without = upright->distance(in_run(*upright, shape, shape), in_run(*upright, tilted, shape));
  const Eigen::VectorXd a = in_run(*tilting, shape, shape), b = in_run(*tilting, tilted, shape);
  CHECK(a.size() > in_run(*upright, shape, shape).size());  // 13 tilts' query spectra
  const double with_tilts = tilting->distance(a, b);
  INFO("without tilts " << without << ", with " << with_tilts);
  CHECK(with_tilts < 0.35 * without);
  // Brute force over the same tilts and shifts agrees.
  tilting->set_parameter("brute_force", "1");
  CHECK(tilting->distance(a, b) == Approx(with_tilts).epsilon(1e-9).margin(1e-9));
}

TEST_CASE("rotation-searched distance is the same by FFT and by trying every shift, for any metric") {
  const TriangleSoup shape = test::tripod_in_general_position();
  const auto fft = with("volume-spherical-rotation", {});
  const auto brute = with("volume-spherical-rotation", {{"brute_force", "1"}});
  const Eigen::VectorXd a = in_run(*fft, shape, shape);
  const Eigen::VectorXd b = in_run(
      *fft, transformed(test::tripod_in_general_position(1.3), test::rotation_about(1, 70.0), Eigen::Vector3d::Zero()),
      shape);
  const double d = fft->distance(a, b);
  CHECK(d > 0.01);
  CHECK(brute->distance(a, b) == Approx(d).epsilon(1e-9));
  // L1 is searched by the loop: never more than L1 at no rotation, and ~0 for a pure rotation.
  fft->set_metric(Metric::L1);
  CHECK(fft->distance(a, b) <= metric_distance(Metric::L1, a.head(8000), b.head(8000)) + 1e-12);
  CHECK(fft->distance(a, a) < 1e-12);
}

TEST_CASE("PCA-aligned spherical histograms are unchanged by arbitrary rotations") {
  const TriangleSoup shape = test::tripod_in_general_position();
  const TriangleSoup different = test::tripod_in_general_position(1.2);
  for (const std::string name : {"surface-spherical-pca", "volume-spherical-pca"}) {
    INFO(name);
    const auto descriptor = with(name, {{"samples", "200000"}});
    const Eigen::VectorXd base = in_run(*descriptor, shape, shape);
    REQUIRE(base.size() == 8000);
    CHECK(base.sum() == Approx(1.0));
    const double apart = descriptor->distance(base, in_run(*descriptor, different, shape));
    for (double angle : {0.7, 1.9, 2.8}) {
      const TriangleSoup rotated = transformed(shape, test::some_rotation(angle), Eigen::Vector3d(1, 2, 3));
      const double d = descriptor->distance(base, in_run(*descriptor, rotated, shape));
      INFO("angle " << angle << ": rotated " << d << ", different shape " << apart);
      CHECK(d < (name == "surface-spherical-pca" ? 1e-6 : 0.1 * apart));
    }
  }
}

TEST_CASE("every shape histogram is unchanged by translation") {
  const TriangleSoup shape = test::tripod_in_general_position();
  const TriangleSoup different = test::tripod_in_general_position(1.2);
  for (const std::string name : {"volume-shell", "surface-spherical-pca", "surface-spherical-rotation",
                                 "volume-spherical-pca", "volume-spherical-rotation"}) {
    INFO(name);
    auto descriptor = make_descriptor(name);
    if (name.rfind("surface", 0) == 0) descriptor->set_parameter("samples", "200000");
    const Eigen::VectorXd base = in_run(*descriptor, shape, shape);
    const double apart = descriptor->distance(base, in_run(*descriptor, different, shape));
    const double moved = descriptor->distance(
        base, in_run(*descriptor, test::translated(shape, Eigen::Vector3d(0.31, -2.17, 5.013)), shape));
    INFO("translated " << moved << ", different shape " << apart);
    // Surface samples move with the surface; voxels are re-sampled on the grid.
    CHECK(moved < (name.rfind("surface", 0) == 0 ? 1e-6 : 0.1 * apart));
  }
}

TEST_CASE("volume descriptors report a frame without interior as a numerical failure") {
  TriangleSoup open = icosphere(3, 1.0);
  open.F.conservativeResize(open.F.rows() / 2, 3);  // half the faces: a wide hole
  for (const std::string name :
       {"volume-shell", "volume-spherical-pca", "volume-spherical-rotation", "spherical-harmonics"}) {
    INFO(name);
    CHECK_THROWS_AS(test::describe_frame(*make_descriptor(name), open), NumericalError);
    CHECK_THROWS_WITH(test::describe_frame(*make_descriptor(name), open), Contains("no interior"));
  }
}

TEST_CASE("spherical histogram parameters are checked") {
  auto rotation = make_descriptor("volume-spherical-rotation");
  CHECK_THROWS_AS(rotation->set_parameter("step", "2"), OptionError);  // 9 degrees is not a whole number of 2
  rotation->set_parameter("step", "3");
  CHECK_THROWS_AS(rotation->set_parameter("polar_bins", "7"), OptionError);  // 25.7 degrees
  CHECK_THROWS_AS(rotation->set_parameter("tilt_max", "95"), OptionError);
  CHECK_THROWS_WITH(rotation->set_parameter("brute_force", "2"), Contains("true|false"));
  // A parameter another variant has is not this one's: shells have no polar bins, volumes no samples.
  CHECK_THROWS_WITH(make_descriptor("surface-shell")->set_parameter("polar_bins", "10"), Contains("no parameter"));
  CHECK_THROWS_WITH(make_descriptor("volume-shell")->set_parameter("samples", "10"), Contains("no parameter"));
  CHECK_THROWS_WITH(make_descriptor("surface-spherical-pca")->set_parameter("step", "3"), Contains("no parameter"));
  // The rule between fields names the descriptor and the field set.
  CHECK_THROWS_WITH(rotation->set_parameter("polar_bins", "7"),
                    Contains("parameter volume-spherical-rotation.polar_bins=7: step must divide"));
  CHECK_THROWS_AS(rotation->set_parameter("voxels", "2"), OptionError);
  for (const std::string& name : spherical_names)
    CHECK_THROWS_AS(make_descriptor(name)->set_parameter("shells", "0"), OptionError);
  // A vector of another layout is refused, not misread.
  const auto a = make_descriptor("volume-spherical-rotation");
  const Eigen::VectorXd v = test::describe_frame(*a, icosphere(3, 1.0));
  CHECK_THROWS_AS(rotation->distance(v, v), NumericalError);
}

TEST_CASE("the spherical binner refuses an outer radius that is not a positive number") {
  for (const double radius : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    CHECK_THROWS_AS(SphericalBinner(SphericalGrid{10, 20, 40, radius}), NumericalError);
  // Points at infinity or not a number still get a bin inside the histogram.
  const SphericalGrid grid{10, 20, 40, 1.0};
  const SphericalBinner binner(grid);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(inf, inf, inf), Eigen::Vector3d(-inf, 0, 1), Eigen::Vector3d(nan, 0, 0)}) {
    const Eigen::Index bin = binner.bin(p);
    CHECK(bin >= 0);
    CHECK(bin < grid.size());
  }
}

TEST_CASE("the spherical binner finds the bins of the acos and atan2 definition") {
  Rng rng(derive_seed(11, 0, 3));
  // 180 polar bins: several edges share a cell of the binner's table near the poles.
  for (const SphericalGrid grid : {SphericalGrid{10, 20, 40, 1.0}, SphericalGrid{10, 20, 360, 1.0},
                                   SphericalGrid{3, 1, 2, 1.0}, SphericalGrid{4, 7, 3, 2.0},
                                   SphericalGrid{2, 180, 360, 1.0}}) {
    const SphericalBinner binner(grid);
    const SphericalAxes identity = SphericalAxes::Identity();
    int mismatches = 0;
    for (int i = 0; i < 200'000; ++i) {
      Eigen::Vector3d p(2.0 * rng.uniform() - 1.0, 2.0 * rng.uniform() - 1.0, 2.0 * rng.uniform() - 1.0);
      if (i % 10 == 0) p[i % 3 == 0 ? 0 : 1] = 0.0;  // on the coordinate planes too
      if (binner.bin(p) != grid.bin(p, identity)) ++mismatches;
    }
    INFO(grid.azimuth_bins << " azimuth bins");
    CHECK(mismatches == 0);
    // Eight points at a time, each lane its own point: random ones mixed with the special ones
    // (centre, poles, axes, -0), so that a lane's selects never leak into another lane.
    const std::vector<Eigen::Vector3d> special = {
        Eigen::Vector3d(0, 0, 0),  Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0, 0, -0.5), Eigen::Vector3d(-0.0, -0.0, 0.2),
        Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(-0.5, 0, 0), Eigen::Vector3d(0, -0.5, 0), Eigen::Vector3d(-0.0, 0.3, 0)};
    constexpr int lanes = SphericalBinner::lanes;
    int lane_mismatches = 0;
    for (int group = 0; group < 20'000; ++group) {
      std::vector<Eigen::Vector3d> p(lanes);
      double x[lanes], y[lanes], z[lanes];
      Eigen::Index out[lanes];
      for (int l = 0; l < lanes; ++l) {
        p[l] = rng.uniform() < 0.2 ? special[static_cast<std::size_t>(rng.uniform() * special.size()) % special.size()]
                                   : Eigen::Vector3d(2.0 * rng.uniform() - 1.0, 2.0 * rng.uniform() - 1.0,
                                                     2.0 * rng.uniform() - 1.0);
        x[l] = p[l][0], y[l] = p[l][1], z[l] = p[l][2];
      }
      binner.bin_lanes(x, y, z, out);
      for (int l = 0; l < lanes; ++l)
        if (out[l] != grid.bin(p[l], identity)) ++lane_mismatches;
    }
    CHECK(lane_mismatches == 0);
    // The special points: the centre, the poles, the positive and negative axes.
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0, 0, -0.5),
                                    Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(-0.5, 0, 0), Eigen::Vector3d(0, 0.5, 0),
                                    Eigen::Vector3d(0, -0.5, 0), Eigen::Vector3d(0.3, -0.0, 0.1)})
      CHECK(binner.bin(p) == grid.bin(p, identity));
  }
}

TEST_CASE("rotation-searched distances of many pairs at once are each pair's distance bit for bit") {
  const TriangleSoup shape = test::tripod_in_general_position();
  // With tilts (each a query of its own) and without, and a metric that tries every shift.
  for (const char* tilt : {"0", "10"}) {
    const auto descriptor =
        with("surface-spherical-rotation", {{"samples", "20000"}, {"tilt_max", tilt}, {"tilt_step", "5"}});
    std::vector<Eigen::VectorXd> vectors;
    for (int k = 0; k < 5; ++k)
      vectors.push_back(in_run(*descriptor,
                               transformed(test::tripod_in_general_position(1.0 + 0.1 * k),
                                           test::rotation_about(1, 17.0 * k), Eigen::Vector3d::Zero()),
                               shape));
    for (const char* metric : {"l2", "l1"}) {
      if (std::string(metric) == "l1" && std::string(tilt) != "0") continue;  // every shift of 13 tilts: slow
      INFO("tilt_max " << tilt << ", metric " << metric);
      descriptor->set_metric(parse_metric(metric));
      const std::vector<ConstVectorRef> a = {vectors[0], vectors[1], vectors[2]}, b = {vectors[3], vectors[4]};
      std::vector<double> out(a.size() * b.size());
      descriptor->distances(a, b, out.data());
      for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j) CHECK(out[i * b.size() + j] == descriptor->distance(a[i], b[j]));
      CHECK(out[0] > 0.0);
    }
  }
  const auto descriptor = with("surface-spherical-rotation", {{"samples", "2000"}});
  const Eigen::VectorXd short_vector = Eigen::VectorXd::Zero(10), good = in_run(*descriptor, shape, shape);
  std::vector<double> out(1);
  CHECK_THROWS_AS(descriptor->distances({ConstVectorRef(good)}, {ConstVectorRef(short_vector)}, out.data()), NumericalError);
}
