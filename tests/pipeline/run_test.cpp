#include <catch2/catch.hpp>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/output/run_outputs.hpp"
#include "seqsim/pipeline/run.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

RunConfig small_config(const std::vector<std::string>& paths) {
  RunConfig config;
  config.frame_paths = paths;
  for (const std::string name : {"d2", "d1", "surface-shell"}) {
    std::shared_ptr<Descriptor> d = make_descriptor(name);
    d->set_parameter("samples", "20000");
    config.descriptors.push_back(d);
  }
  return config;
}

}  // namespace

TEST_CASE("N frames give symmetric N x N matrices with a zero diagonal and N x D features") {
  const auto paths = test::write_breathing_sequence(test::fresh_directory("run-matrix"), 9);
  const RunResult result = run_sequence(small_config(paths));
  REQUIRE(result.distances.size() == 3);
  for (std::size_t d = 0; d < 3; ++d) {
    INFO(result.descriptor_names[d]);
    const auto& m = result.distances[d];
    REQUIRE(m.rows() == 9);
    REQUIRE(m.cols() == 9);
    CHECK(m == m.transpose());
    CHECK(m.diagonal().cwiseAbs().maxCoeff() == 0.0f);
    CHECK(m.maxCoeff() > 0.0f);
    CHECK(result.features[d].rows() == 9);
  }
  CHECK(result.features[0].cols() == 64);
  CHECK(result.features[2].cols() == 10);
  CHECK(result.failed_frames == 0);
  for (std::size_t k = 0; k < 9; ++k) {
    CHECK(result.frames[k].index == k);
    CHECK(result.frames[k].matrix_row == static_cast<long>(k));
    CHECK(result.frames[k].vertices == 642);
  }
}

TEST_CASE("results are identical bit for bit for 1 and 2 threads and across runs") {
  const auto paths = test::write_breathing_sequence(test::fresh_directory("run-threads"), 7);
  RunConfig one = small_config(paths);
  one.threads = 1;
  RunConfig two = small_config(paths);
  two.threads = 2;
  two.max_frames_in_flight = 3;
  const RunResult a = run_sequence(one), b = run_sequence(two), c = run_sequence(two);
  for (std::size_t d = 0; d < a.distances.size(); ++d) {
    CHECK(a.distances[d] == b.distances[d]);
    CHECK(b.distances[d] == c.distances[d]);
    CHECK(a.features[d] == b.features[d]);
  }
  RunConfig reseeded = small_config(paths);
  reseeded.seed = 99;
  CHECK(run_sequence(reseeded).features[0] != a.features[0]);
}

TEST_CASE("a frame repeated in the input gets the same vector and distance 0 to its copy") {
  // Every frame draws from the run's one seed: where a mesh stands in the input does not change
  // its samples, DF's cones or CF's cells.
  const auto paths = test::write_breathing_sequence(test::fresh_directory("run-repeated"), 4);
  RunConfig config = small_config({paths[0], paths[1], paths[2], paths[0], paths[3]});
  for (const std::string name : {"df", "cf", "template-sphere-shepard"}) config.descriptors.push_back(make_descriptor(name));
  const RunResult result = run_sequence(config);
  REQUIRE(result.failed_frames == 0);
  for (std::size_t d = 0; d < result.distances.size(); ++d) {
    INFO(result.descriptor_names[d]);
    CHECK(result.features[d].row(0) == result.features[d].row(3));
    CHECK(result.distances[d](0, 3) == 0.0f);
    CHECK(result.distances[d](0, 1) > 0.0f);
  }
}

TEST_CASE("a failed frame stops the run under on_error fail and is skipped under skip") {
  const std::string dir = test::fresh_directory("run-errors");
  auto paths = test::write_breathing_sequence(dir, 6);
  test::write_text(paths[3], "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n");  // a truncated face
  RunConfig fail = small_config(paths);
  const RunResult stopped = run_sequence(fail);
  CHECK(stopped.stopped_on_error);
  REQUIRE(stopped.frames.size() == 4);
  CHECK(stopped.frames[3].status == FrameStatus::Failed);
  CHECK(stopped.frames[3].message.find(paths[3] + ":4: face with 2 corners") != std::string::npos);
  CHECK(stopped.distances[0].rows() == 3);

  RunConfig skip = small_config(paths);
  skip.on_error = OnError::Skip;
  const RunResult skipped = run_sequence(skip);
  CHECK_FALSE(skipped.stopped_on_error);
  REQUIRE(skipped.frames.size() == 6);
  CHECK(skipped.failed_frames == 1);
  CHECK(skipped.frames[3].matrix_row == -1);
  CHECK(skipped.frames[4].matrix_row == 3);
  CHECK(skipped.distances[0].rows() == 5);
  // The frames that remain get the same descriptors as in a run without the bad frame.
  CHECK(skipped.features[0].row(2) == stopped.features[0].row(2));
}

TEST_CASE("paths streamed one per line are read as they arrive") {
  const auto paths = test::write_breathing_sequence(test::fresh_directory("run-stream"), 4);
  std::stringstream lines;
  lines << paths[2] << "\r\n\n" << paths[0] << "\n" << paths[1];
  RunConfig config = small_config({});
  config.path_stream = &lines;
  const RunResult result = run_sequence(config);
  REQUIRE(result.frames.size() == 3);
  CHECK(result.frames[0].path == paths[2]);
  CHECK(result.frames[2].path == paths[1]);
}

TEST_CASE("a stop request ends the run cleanly with what finished") {
  const auto paths = test::write_breathing_sequence(test::fresh_directory("run-stop"), 5);
  std::atomic<bool> stop{true};
  RunConfig config = small_config(paths);
  config.stop_requested = &stop;
  const RunResult result = run_sequence(config);
  CHECK(result.interrupted);
  CHECK(result.frames.empty());
  CHECK(result.distances[0].rows() == 0);
}

namespace {

/// Describes every frame by its area, except frames with more than \p limit faces, which it
/// cannot describe (as IWKS cannot describe a frame whose curvature scale does not exist).
struct PickyParameters {
  int limit = 0;
};
void describe(ParameterList& list, PickyParameters& p) {
  list.integer("limit", p.limit, Range::at_least(0), "most faces described");
}

class PickyDescriptor : public DescriptorWithParameters<PickyParameters> {
 public:
  explicit PickyDescriptor(int limit) : DescriptorWithParameters(PickyParameters{limit}, Metric::L1) {}
  std::string_view name() const override { return "picky"; }
  std::string_view summary() const override { return "area, for small frames only"; }
  std::string_view citation() const override { return "a test"; }
  Metric default_metric() const override { return Metric::L1; }
  Invariance invariance() const override { return {}; }
  Eigen::VectorXd compute(const FrameContext& frame) const override {
    if (frame.mesh().F.rows() > params_.limit) throw NumericalError("picky: too many faces");
    return Eigen::VectorXd::Constant(2, frame.total_area());
  }
};

/// small_config over \p count breathing frames in a fresh directory \p name, frame
/// \p small_frame a tetrahedron (4 faces), and the picky descriptor second: it describes that
/// frame alone.
RunConfig config_with_one_small_frame(const std::string& name, int count, int small_frame) {
  auto paths = test::write_breathing_sequence(test::fresh_directory(name), count);
  test::write_text(paths[static_cast<std::size_t>(small_frame)],
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  RunConfig config = small_config(paths);
  config.descriptors.insert(config.descriptors.begin() + 1, std::make_shared<PickyDescriptor>(4));
  return config;
}

}  // namespace

TEST_CASE("a descriptor that cannot describe a frame leaves NaN in that row and column, the others go on") {
  RunConfig config = config_with_one_small_frame("run-descriptor-failure", 5, 2);
  const RunResult result = run_sequence(config);  // on_error = fail: a descriptor's failure is not the frame's
  CHECK_FALSE(result.stopped_on_error);
  CHECK(result.failed_frames == 0);
  REQUIRE(result.frames.size() == 5);
  REQUIRE(result.descriptor_names[1] == "picky");
  CHECK(result.descriptor_failed_frames == std::vector<std::size_t>{0, 4, 0, 0});
  for (std::size_t k = 0; k < 5; ++k) {
    INFO("frame " << k);
    CHECK(result.frames[k].status == FrameStatus::Ok);
    CHECK(result.frames[k].matrix_row == static_cast<long>(k));
    CHECK(result.frames[k].descriptor_failures.size() == (k == 2 ? 0u : 1u));
  }
  const auto& failure = result.frames[0].descriptor_failures.front();
  CHECK(failure.descriptor == 1);
  CHECK(failure.message == "picky: too many faces");
  // Only the tetrahedron (frame 2) is described: its distance to itself is 0, all else NaN.
  const MatrixXfRowMajor& picky = result.distances[1];
  for (Eigen::Index i = 0; i < 5; ++i)
    for (Eigen::Index j = 0; j < 5; ++j) {
      INFO(i << ", " << j);
      if (i == 2 && j == 2) CHECK(picky(i, j) == 0.0f);
      else CHECK(std::isnan(picky(i, j)));
    }
  CHECK(result.features[1].rows() == 5);
  CHECK(result.features[1].cols() == 2);
  CHECK(std::isnan(result.features[1](0, 0)));
  CHECK(result.features[1](2, 0) == Approx(result.frames[2].area));
  // The other descriptors see every frame.
  for (std::size_t d : {0u, 2u, 3u}) {
    CHECK(result.distances[d].allFinite());
    CHECK(result.distances[d](2, 3) > 0.0f);
  }
}

TEST_CASE("feature rows streamed while the run goes make the same tables, NaN rows included") {
  RunConfig config = config_with_one_small_frame("run-feature-rows", 5, 2);
  const RunResult held = run_sequence(config);
  CHECK(held.feature_dimensions == std::vector<Eigen::Index>{64, 2, 64, 10});

  const std::string out = test::fresh_directory("run-feature-rows-out");
  FeatureTableFiles tables(out, held.descriptor_names);
  std::vector<std::pair<std::size_t, Eigen::Index>> calls;  // (descriptor, vector size)
  config.feature_rows = [&](std::size_t d, const Eigen::VectorXd& vector) {
    calls.emplace_back(d, vector.size());
    tables.add_row(d, vector);
  };
  const RunResult streamed = run_sequence(config);
  CHECK(streamed.features.empty());
  CHECK(streamed.feature_dimensions == held.feature_dimensions);
  REQUIRE(calls.size() == 5 * 4);
  for (std::size_t k = 0; k < calls.size(); ++k) {
    CHECK(calls[k].first == k % 4);  // row by row, descriptors in order
    CHECK(calls[k].second == (calls[k].first == 1 && k / 4 != 2 ? 0 : held.feature_dimensions[k % 4]));
  }
  CHECK_FALSE(std::filesystem::exists(out + "/picky.features.npy"));  // not before commit
  tables.commit();
  for (std::size_t d = 0; d < 4; ++d) {
    INFO(held.descriptor_names[d]);
    const MatrixXfRowMajor file = read_npy(out + "/" + held.descriptor_names[d] + ".features.npy");
    REQUIRE(file.rows() == 5);
    REQUIRE(file.cols() == held.features[d].cols());
    // NaN where the descriptor failed (rows 0, 1 before the first vector, 3, 4 after), equal elsewhere.
    CHECK((file.array().isNaN() == held.features[d].array().isNaN()).all());
    CHECK((file.array().isNaN() || file.array() == held.features[d].array()).all());
  }
  // The vectors are float32 values, so the table holds exactly what the distances were computed from.
  for (Eigen::Index i = 0; i < 5; ++i)
    for (Eigen::Index j = 0; j < i; ++j) {
      const Eigen::VectorXd a = held.features[0].row(i).transpose().cast<double>();
      const Eigen::VectorXd b = held.features[0].row(j).transpose().cast<double>();
      CHECK(static_cast<float>(config.descriptors[0]->distance(a, b)) == held.distances[0](i, j));
    }
}

TEST_CASE("a dense run that reads earlier vectors back past its budget has the same matrices") {
  RunConfig config = config_with_one_small_frame("run-dense-read-back", 12, 5);
  const RunResult held = run_sequence(config);  // every vector in memory
  CHECK(held.rows_read_back == std::vector<std::size_t>(4, 0));

  // The vectors as the tables would hold them, read back from here (float32, as written).
  std::vector<std::vector<std::vector<float>>> written(config.descriptors.size());
  std::atomic<std::size_t> reads{0};
  config.feature_rows = [&](std::size_t d, const Eigen::VectorXd& vector) {
    const Eigen::VectorXf values = vector.cast<float>();
    written[d].emplace_back(values.data(), values.data() + values.size());
  };
  config.read_feature_row = [&](std::size_t d, std::size_t row, float* values) {
    ++reads;
    std::copy(written[d].at(row).begin(), written[d].at(row).end(), values);
  };
  // Budgets from "8 rows held, measured in blocks of 2" (a block's vectors may take an eighth
  // of the budget) down to "nothing held, one row a block".
  for (const double rows_held : {8.0, 3.0, 0.0}) {
    INFO("rows held " << rows_held);
    for (auto& rows : written) rows.clear();
    reads = 0;
    double frame_bytes = 0.0;
    for (const Eigen::Index dimension : held.feature_dimensions) frame_bytes += dimension * sizeof(double);
    config.dense_vector_memory_bytes = rows_held * frame_bytes + 1.0;
    const RunResult read_back = run_sequence(config);
    REQUIRE(read_back.distances.size() == held.distances.size());
    for (std::size_t d = 0; d < held.distances.size(); ++d) {
      INFO(held.descriptor_names[d]);
      const MatrixXfRowMajor &a = read_back.distances[d], &b = held.distances[d];
      REQUIRE(a.rows() == 12);
      CHECK(((a.array().isNaN() && b.array().isNaN()) || a.array() == b.array()).all());
    }
    CHECK(reads > 0);
    // Every descriptor holds the same first rows; the picky descriptor describes frame 5 alone.
    for (std::size_t d : {0u, 2u, 3u}) CHECK(read_back.rows_read_back[d] == 12 - static_cast<std::size_t>(rows_held));
    CHECK(read_back.rows_read_back[1] == (rows_held > 5.0 ? 0u : 1u));
  }
}

namespace {

/// Counts its preparations and fails them, as a descriptor whose run-level product cannot be
/// made; describes every frame.
class PreparingDescriptor : public PickyDescriptor {
 public:
  PreparingDescriptor() : PickyDescriptor(1 << 30) {}
  std::string_view name() const override { return "preparing"; }
  void prepare_run(const FrameContext& first) const override {
    ++preparations;
    prepared_area = first.total_area();
    throw NumericalError("preparing: cannot prepare");
  }
  mutable std::atomic<int> preparations{0};
  mutable double prepared_area = 0.0;
};

}  // namespace

TEST_CASE("the run prepares every descriptor once from its first frame that reads, and a failed preparation is ignored") {
  const std::string dir = test::fresh_directory("run-prepare");
  auto paths = test::write_breathing_sequence(dir, 4);
  test::write_text(paths[0], "not a mesh\n");  // the run's first frame is the second file
  RunConfig config = small_config(paths);
  config.on_error = OnError::Skip;
  const auto preparing = std::make_shared<PreparingDescriptor>();
  config.descriptors.push_back(preparing);
  const RunResult result = run_sequence(config);
  CHECK(preparing->preparations == 1);
  CHECK(preparing->prepared_area == Approx(result.frames[1].area));
  CHECK(result.failed_frames == 1);
  CHECK(result.descriptor_failed_frames.back() == 0);  // its frames are described all the same
  CHECK(result.preparation_seconds >= 0.0);
}
