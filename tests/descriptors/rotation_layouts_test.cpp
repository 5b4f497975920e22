// Two rotation-searched descriptors with different histogram layouts in one run: each worker
// thread then holds azimuth-search objects of both layouts side by side, across nested parallel
// work. Run under ASan or TSan this catches a search object freed while still in use.

#include <catch2/catch.hpp>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/pipeline/run.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

/// surface-spherical-rotation with the default layout (20 polar bins: 40 azimuth bins of 9
/// degrees) and volume-spherical-rotation with 10 polar bins (20 azimuth bins of 18 degrees);
/// sample and voxel counts small so the test is fast.
std::vector<std::shared_ptr<Descriptor>> rotation_descriptors() {
  std::shared_ptr<Descriptor> surface = make_descriptor("surface-spherical-rotation");
  surface->set_parameter("samples", "20000");
  std::shared_ptr<Descriptor> volume = make_descriptor("volume-spherical-rotation");
  volume->set_parameter("polar_bins", "10");
  volume->set_parameter("voxels", "24");
  volume->set_parameter("subsamples", "1");
  return {surface, volume};
}

RunConfig config_for(const std::vector<std::string>& paths, std::vector<std::shared_ptr<Descriptor>> descriptors) {
  RunConfig config;
  config.frame_paths = paths;
  config.descriptors = std::move(descriptors);
  config.threads = 2;
  return config;
}

}  // namespace

TEST_CASE("two rotation descriptors with different layouts in one run give what each gives alone") {
  const auto paths = test::write_breathing_sequence(test::fresh_directory("rotation-layouts"), 6);
  const auto descriptors = rotation_descriptors();
  const RunResult together = run_sequence(config_for(paths, descriptors));
  REQUIRE(together.distances.size() == 2);
  REQUIRE(together.failed_frames == 0);
  // The two layouts differ, so the feature vectors have different lengths.
  CHECK(together.features[0].cols() != together.features[1].cols());
  for (std::size_t d = 0; d < descriptors.size(); ++d) {
    INFO(together.descriptor_names[d]);
    const RunResult alone = run_sequence(config_for(paths, {descriptors[d]}));
    REQUIRE(alone.distances.size() == 1);
    REQUIRE(together.distances[d].rows() == 6);
    CHECK(together.features[d] == alone.features[0]);
    CHECK(together.distances[d] == alone.distances[0]);
    CHECK(together.distances[d].maxCoeff() > 0.0f);
  }
}

TEST_CASE("the neighbour proxy of a rotation-searched histogram ignores whole-bin turns and bounds their distance") {
  std::shared_ptr<Descriptor> volume = make_descriptor("volume-spherical-rotation");
  volume->set_parameter("shells", "3");
  volume->set_parameter("polar_bins", "4");  // 12 rings of 8 azimuth bins
  const int rings = 12, bins = 8;
  Rng rng(17);
  const auto random_histogram = [&] {
    Eigen::VectorXd h(rings * bins);
    for (Eigen::Index i = 0; i < h.size(); ++i) h(i) = rng.uniform();
    return h;
  };
  // Every ring turned by the same whole number of bins: the shape turned about the up axis.
  const auto turned = [&](const Eigen::VectorXd& h, int by) {
    Eigen::VectorXd t(h.size());
    for (int r = 0; r < rings; ++r)
      for (int m = 0; m < bins; ++m) t(r * bins + (m + by) % bins) = h(r * bins + m);
    return t;
  };
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd a = random_histogram(), b = random_histogram();
    const Eigen::VectorXd pa = volume->neighbor_proxy(a);
    REQUIRE(pa.size() == rings * (bins / 2 + 1));
    for (int by = 1; by < bins; ++by) CHECK((volume->neighbor_proxy(turned(a, by)) - pa).norm() <= 1e-12 * pa.norm());
    // The proxies' distance is at most the histograms' distance at every whole-bin turn.
    double best = std::numeric_limits<double>::infinity();
    for (int by = 0; by < bins; ++by) best = std::min(best, (turned(a, by) - b).norm());
    CHECK((pa - volume->neighbor_proxy(b)).norm() <= best * (1 + 1e-12));
  }
  // Other descriptors: the vector itself.
  const Eigen::VectorXd v = random_histogram();
  CHECK(make_descriptor("d2")->neighbor_proxy(v) == v);
}
