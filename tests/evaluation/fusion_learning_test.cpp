#include "seqsim/evaluation/fusion_learning.hpp"

#include <catch2/catch.hpp>
#include <random>

#include "seqsim/core/error.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

/// A run whose pairs are truly similar exactly when 0.7 a + 0.3 b < 0.2, with candidates "a"
/// (distances a), "b" (distances 10 b: another unit) and "noise" (unrelated to the truth).
FusionTrainingRun synthetic_run(const std::string& name, std::uint64_t seed, std::size_t pairs = 4000) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  FusionTrainingRun run;
  run.name = name;
  for (const char* candidate : {"a", "b", "noise"}) run.candidates.push_back({candidate, Metric::L2, {}, 1.0, 0.0});
  run.pair_distances.resize(3);
  for (std::size_t p = 0; p < pairs; ++p) {
    const double a = uniform(random), b = uniform(random), noise = uniform(random);
    run.pair_distances[0].push_back(a);
    run.pair_distances[1].push_back(10.0 * b);
    run.pair_distances[2].push_back(noise);
    run.truly_similar.push_back(0.7 * a + 0.3 * b < 0.2 ? 1 : 0);
  }
  return run;
}

double weight_of(const FusionWeights& weights, const std::string& name) {
  for (const FusionComponent& c : weights.components)
    if (c.descriptor == name) return c.weight;
  return 0.0;
}

}  // namespace

TEST_CASE("average precision of pairs leaves NaN distances out") {
  CHECK(pair_average_precision({0.1, 0.2, 0.3}, {1, 0, 0}) == 1.0);
  CHECK(pair_average_precision({0.3, std::nan(""), 0.1, 0.2}, {1, 1, 0, 0}) == Approx(1.0 / 3.0));
  CHECK_THROWS_AS(pair_average_precision({0.1, 0.2}, {1, 1}), NumericalError);
}

TEST_CASE("fusion learns known weights on synthetic distances, across units, and ignores noise") {
  const std::vector<FusionTrainingRun> runs = {synthetic_run("r1", 1), synthetic_run("r2", 2), synthetic_run("r3", 3)};
  const FusionWeights weights = learn_fusion(runs, FusionLearningOptions{});
  INFO(fusion_weights_json(weights));
  REQUIRE(weights.components.size() == 2);
  CHECK(weight_of(weights, "noise") == 0.0);
  // Scales: the median of a is about 0.5, of 10 b about 5; with them the truth's 0.7 : 0.3 holds
  // on the scaled distances, to the search's grid (factors of 2^(1/4)).
  for (const FusionComponent& c : weights.components)
    CHECK(c.scale == Approx(c.descriptor == "a" ? 0.5 : 5.0).epsilon(0.05));
  CHECK(weight_of(weights, "a") == Approx(0.7).margin(0.05));
  CHECK(weight_of(weights, "b") == Approx(0.3).margin(0.05));
  CHECK(weights.training_mean_average_precision > 0.97);
  REQUIRE(weights.training_scores.size() == 3);
  for (const FusionRunScore& score : weights.training_scores) {
    CHECK(score.fused_average_precision > score.best_single_average_precision);
    CHECK(score.best_single_descriptor == "a");
  }
  CHECK(weights.training_runs == std::vector<std::string>{"r1", "r2", "r3"});
}

TEST_CASE("leave-one-run-out scores each run with weights learned without it") {
  const std::vector<FusionTrainingRun> runs = {synthetic_run("r1", 4), synthetic_run("r2", 5), synthetic_run("r3", 6)};
  const std::vector<FusionRunScore> scores = leave_one_run_out(runs, FusionLearningOptions{});
  REQUIRE(scores.size() == 3);
  for (std::size_t r = 0; r < 3; ++r) {
    CHECK(scores[r].run == runs[r].name);
    CHECK(scores[r].fused_average_precision > scores[r].best_single_average_precision);
    CHECK(scores[r].weights.size() == 2);
    CHECK(scores[r].training_choice_descriptor == "a");  // the best alone on the other runs
    CHECK(scores[r].training_choice_average_precision == Approx(pair_average_precision(runs[r].pair_distances[0], runs[r].truly_similar)));
  }
  CHECK_THROWS_AS(leave_one_run_out({runs[0]}, FusionLearningOptions{}), OptionError);
}

TEST_CASE("fusion keeps to the candidates and the component limit it is given") {
  const std::vector<FusionTrainingRun> runs = {synthetic_run("r1", 7), synthetic_run("r2", 8)};
  FusionLearningOptions options;
  options.max_components = 1;
  FusionWeights weights = learn_fusion(runs, options);
  REQUIRE(weights.components.size() == 1);
  CHECK(weights.components[0].descriptor == "a");
  CHECK(weights.components[0].weight == 1.0);
  options = {};
  options.top_candidates = 1;  // only the best alone, "a"
  weights = learn_fusion(runs, options);
  REQUIRE(weights.components.size() == 1);
  CHECK(weights.components[0].descriptor == "a");
  options = {};
  options.candidates = {"b", "noise"};
  weights = learn_fusion(runs, options);
  REQUIRE_FALSE(weights.components.empty());
  CHECK(weights.components[0].descriptor == "b");
  CHECK(weight_of(weights, "a") == 0.0);
  options.candidates = {"c"};
  CHECK_THROWS_WITH(learn_fusion(runs, options), Contains("candidate c"));
}

TEST_CASE("fusion refuses runs that disagree on a candidate's settings or cannot be scored") {
  std::vector<FusionTrainingRun> runs = {synthetic_run("r1", 9, 500), synthetic_run("r2", 10, 500)};
  runs[1].candidates[1].parameters = {{"bins", "32"}};
  CHECK_THROWS_WITH(learn_fusion(runs, FusionLearningOptions{}), Contains("descriptor b") && Contains("r2"));
  runs[1] = synthetic_run("r2", 10, 500);
  runs[1].candidates[0].metric = Metric::L1;
  CHECK_THROWS_WITH(learn_fusion(runs, FusionLearningOptions{}), Contains("descriptor a"));
  runs[1] = synthetic_run("r2", 10, 500);
  std::fill(runs[1].truly_similar.begin(), runs[1].truly_similar.end(), 0);
  CHECK_THROWS_WITH(learn_fusion(runs, FusionLearningOptions{}), Contains("r2") && Contains("no truly similar"));
}

TEST_CASE("fusion counts pairs a candidate could not measure as distant, and leave-one-out keeps to shared candidates") {
  std::vector<FusionTrainingRun> runs = {synthetic_run("r1", 11, 1500), synthetic_run("r2", 12, 1500),
                                         synthetic_run("r3", 13, 1500)};
  // "noise" cannot measure the similar pairs of r1: scored as distant, not left out, so it does
  // not look perfect there.
  for (std::size_t p = 0; p < runs[0].truly_similar.size(); ++p)
    if (runs[0].truly_similar[p]) runs[0].pair_distances[2][p] = std::nan("");
  FusionWeights weights = learn_fusion(runs, FusionLearningOptions{});
  CHECK(weight_of(weights, "noise") == 0.0);
  // r3 lacks "b": every fold learns from a and noise only, and scores its held-out run.
  runs[2].candidates.erase(runs[2].candidates.begin() + 1);
  runs[2].pair_distances.erase(runs[2].pair_distances.begin() + 1);
  const std::vector<FusionRunScore> scores = leave_one_run_out(runs, FusionLearningOptions{});
  REQUIRE(scores.size() == 3);
  for (const FusionRunScore& score : scores)
    for (const auto& [name, weight] : score.weights) CHECK(name != "b");
}
