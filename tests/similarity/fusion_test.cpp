#include "seqsim/similarity/fusion.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/fused_descriptor.hpp"
#include "seqsim/descriptors/frame_context.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

FusionWeights two_components() {
  FusionWeights weights;
  weights.components.push_back({"d2", Metric::L2, {{"bins", "32"}}, 0.5, 0.25});
  weights.components.push_back({"spin-image", Metric::L1, {}, 4.0, 0.75});
  weights.training_runs = {"a", "b"};
  weights.training_mean_average_precision = 0.9;
  FusionRunScore score;
  score.run = "a", score.fused_average_precision = 0.91;
  score.best_single_descriptor = "d2", score.best_single_average_precision = 0.88;
  weights.training_scores.push_back(score);
  score.run = "b", score.fused_average_precision = 0.8;
  score.best_single_descriptor = "spin-image", score.best_single_average_precision = 0.7;
  score.weights = {{"d2", 1.0}};
  score.training_choice_descriptor = "d1", score.training_choice_average_precision = 0.6;
  weights.leave_one_run_out.push_back(score);
  return weights;
}

}  // namespace

TEST_CASE("the fused distance is the weighted sum of the scaled component distances") {
  const FusionWeights weights = two_components();
  CHECK(fused_distance(weights, {1.0, 8.0}) == Approx(0.25 * 1.0 / 0.5 + 0.75 * 8.0 / 4.0));
  CHECK(fused_distance(weights, {0.0, 0.0}) == 0.0);
}

TEST_CASE("a weights file round-trips through its JSON form") {
  const FusionWeights weights = two_components();
  const FusionWeights back = parse_fusion_weights(fusion_weights_json(weights), "test");
  REQUIRE(back.components.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(back.components[k].descriptor == weights.components[k].descriptor);
    CHECK(back.components[k].metric == weights.components[k].metric);
    CHECK(back.components[k].parameters == weights.components[k].parameters);
    CHECK(back.components[k].scale == weights.components[k].scale);
    CHECK(back.components[k].weight == weights.components[k].weight);
  }
  CHECK(back.training_runs == weights.training_runs);
  CHECK(back.training_mean_average_precision == weights.training_mean_average_precision);
  REQUIRE(back.leave_one_run_out.size() == 1);
  CHECK(back.leave_one_run_out[0].best_single_descriptor == "spin-image");
  CHECK(back.leave_one_run_out[0].weights == weights.leave_one_run_out[0].weights);
  CHECK(back.leave_one_run_out[0].training_choice_descriptor == "d1");
  CHECK(back.leave_one_run_out[0].training_choice_average_precision == 0.6);

  const std::string path = test::fresh_directory("fusion-weights") + "/w.json";
  test::write_text(path, fusion_weights_json(weights));
  CHECK(read_fusion_weights(path).components.size() == 2);
}

TEST_CASE("a malformed weights file is refused with its name and the reason") {
  const auto refuses = [](FusionWeights weights, const std::string& reason) {
    INFO(reason);
    CHECK_THROWS_WITH(parse_fusion_weights(fusion_weights_json(weights), "w.json"), Contains("w.json") && Contains(reason));
  };
  FusionWeights weights = two_components();
  weights.components[0].weight = 0.5;
  refuses(weights, "sum to 1.25");
  weights = two_components();
  weights.components[1].scale = 0.0;
  refuses(weights, "scale must be positive");
  weights = two_components();
  weights.components[0].weight = -0.25, weights.components[1].weight = 1.25;
  refuses(weights, "non-negative");
  weights = two_components();
  weights.components[1].descriptor = "d2";
  refuses(weights, "listed twice");
  weights = two_components();
  weights.components[1].descriptor = "fused";
  refuses(weights, "component of itself");
  weights.components.clear();
  refuses(weights, "no components");

  CHECK_THROWS_WITH(parse_fusion_weights("{\"format\": \"other\"}", "w.json"), Contains("not a fusion weights file"));
  CHECK_THROWS_WITH(parse_fusion_weights("[1, 2", "w.json"), Contains("not valid JSON"));
  CHECK_THROWS_WITH(parse_fusion_weights(R"({"format": "seqsim-fusion-weights", "version": 2, "components": []})", "w.json"),
                    Contains("version 2"));
  CHECK_THROWS_WITH(read_fusion_weights("/nonexistent/w.json"), Contains("/nonexistent/w.json") && Contains("cannot open"));
}

TEST_CASE("the built-in weights make a fused descriptor of registered components and keep their training record") {
  const FusionWeights& weights = default_fusion_weights();
  const FusedDescriptor fused;  // throws if a component is unknown or rejects its parameters
  REQUIRE(fused.components().size() == weights.components.size());
  for (std::size_t k = 0; k < weights.components.size(); ++k) {
    CHECK(fused.components()[k]->name() == weights.components[k].descriptor);
    CHECK(fused.components()[k]->metric() == weights.components[k].metric);
  }
  // Learned on the four shared captures, validated leaving each out (docs/evaluation.md).
  CHECK(weights.training_runs.size() == 4);
  CHECK(weights.leave_one_run_out.size() == 4);
  CHECK(fused.parameters().front().value == "built-in");
}

TEST_CASE("fused distances of many pairs at once are each pair's distance bit for bit") {
  const FusedDescriptor fused;  // the built-in components, a rotation-searched histogram among them
  const TriangleSoup first = box(Eigen::Vector3d(1.0, 2.0, 0.5));
  const auto run = RunContext::from_first_frame(first, Axis::Y);
  std::vector<Eigen::VectorXd> vectors;
  for (int k = 0; k < 4; ++k) {
    const TriangleSoup mesh =
        transformed(box(Eigen::Vector3d(1.0 + 0.1 * k, 2.0, 0.5)), Eigen::AngleAxisd(0.3 * k, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                    Eigen::Vector3d::Zero());
    vectors.push_back(fused.compute(FrameContext(mesh, k, 1, run)));
  }
  const std::vector<ConstVectorRef> a = {vectors[0], vectors[1]}, b = {vectors[2], vectors[3], vectors[0]};
  std::vector<double> out(a.size() * b.size());
  fused.distances(a, b, out.data());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      INFO(i << ", " << j);
      CHECK(out[i * b.size() + j] == fused.distance(a[i], b[j]));
    }
  CHECK(out[2] < 1e-3 * out[0]);  // vector 0 against itself: 0 but for rounding
  CHECK(out[0] > 0.0);
  // A vector whose components have other lengths is refused as distance() refuses it.
  Eigen::VectorXd other = vectors[1];
  other[1] -= 1.0;
  CHECK_THROWS_AS(fused.distances({ConstVectorRef(vectors[0])}, {ConstVectorRef(other)}, out.data()), NumericalError);
}
