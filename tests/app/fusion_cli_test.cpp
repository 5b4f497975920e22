// End to end: two runs -> `seqsim learn-fusion` -> a run with `-d fused` and those weights.

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "seqsim/io/npy.hpp"
#include "seqsim/similarity/fusion.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string components = "-d d2,d1,shell --param d2.samples=20000,d1.samples=20000,surface-shell.samples=20000";

}  // namespace

TEST_CASE("seqsim learn-fusion learns from runs and -d fused computes the learned distance alone") {
  const std::string frames = test::fresh_directory("fusion-frames");
  test::write_breathing_sequence(frames, 14);
  const std::string run_a = test::fresh_directory("fusion-run-a"), run_b = test::fresh_directory("fusion-run-b");
  REQUIRE(test::run_cli(frames + " -o " + run_a + " -q --no-transitions " + components) == 0);
  REQUIRE(test::run_cli(frames + " -o " + run_b + " -q --no-transitions --seed 7 " + components) == 0);

  const std::string weights_path = test::fresh_directory("fusion-weights-cli") + "/weights.json";
  std::string output;
  REQUIRE(test::run_cli("learn-fusion " + run_a + " " + run_b + " -o " + weights_path + " --leave-one-out", &output) == 0);
  INFO(output);
  CHECK_THAT(output, Contains("leave one run out"));
  const FusionWeights weights = read_fusion_weights(weights_path);
  REQUIRE_FALSE(weights.components.empty());
  CHECK(weights.training_runs.size() == 2);
  CHECK(weights.leave_one_run_out.size() == 2);
  for (const FusionComponent& c : weights.components) {
    CHECK((c.descriptor == "d2" || c.descriptor == "d1" || c.descriptor == "surface-shell"));
    // The run's parameters travel with the component.
    bool samples = false;
    for (const auto& [name, value] : c.parameters) samples = samples || (name == "samples" && value == "20000");
    CHECK(samples);
  }

  // The fused run: same seed as run a, so its components' distances are run a's matrices.
  const std::string fused = test::fresh_directory("fusion-run-fused");
  REQUIRE(test::run_cli(frames + " -o " + fused + " -q --no-transitions -d fused -p fused.weights=" + weights_path) == 0);
  CHECK(fs::exists(fused + "/fused.npy"));
  CHECK_FALSE(fs::exists(fused + "/d2.npy"));
  const MatrixXfRowMajor D = read_npy(fused + "/fused.npy");
  MatrixXfRowMajor expected = MatrixXfRowMajor::Zero(D.rows(), D.cols());
  for (const FusionComponent& c : weights.components)
    expected += (read_npy(run_a + "/" + c.descriptor + ".npy") * static_cast<float>(c.weight / c.scale));
  CHECK(D.isApprox(expected, 1e-5f));
  const nlohmann::json run = nlohmann::json::parse(test::read_text(fused + "/run.json"));
  CHECK(run["descriptors"][0]["name"] == "fused");
  CHECK(run["descriptors"][0]["metric"].is_null());
  CHECK(run["descriptors"][0]["parameters"]["weights"] == weights_path);
}

TEST_CASE("bad fusion options are refused with the reason") {
  const std::string frames = test::fresh_directory("fusion-bad-frames");
  test::write_breathing_sequence(frames, 3);
  const std::string out = test::fresh_directory("fusion-bad-out");
  std::string output;
  CHECK(test::run_cli(frames + " -o " + out + " -q -d fused -p fused.weights=/nonexistent/w.json", &output) == 2);
  CHECK_THAT(output, Contains("/nonexistent/w.json") && Contains("cannot open"));
  CHECK(test::run_cli(frames + " -o " + out + " -q -d fused,d2 --metric fused=l1", &output) == 2);
  CHECK_THAT(output, Contains("takes no metric"));
  CHECK(test::run_cli("learn-fusion " + out + " -o " + out + "/w.json", &output) == 1);
  CHECK(test::run_cli("learn-fusion " + frames, &output) == 2);
  CHECK_THAT(output, Contains("-o WEIGHTS.json is required"));
}

TEST_CASE("seqsim learn-fusion --reference learns from a run of perturbed frames with the source's ground truth") {
  const std::string source = test::fresh_directory("fusion-reference-source");
  test::write_breathing_sequence(source, 12);
  const std::string copy = test::fresh_directory("fusion-reference-copy");
  REQUIRE(test::run_cli("perturb " + source + " " + copy + " -q --remesh --noise 0.001") == 0);
  const std::string plain = test::fresh_directory("fusion-reference-plain"), perturbed = test::fresh_directory("fusion-reference-run");
  REQUIRE(test::run_cli(source + " -o " + plain + " -q --no-transitions " + components) == 0);
  REQUIRE(test::run_cli(copy + " -o " + perturbed + " -q --no-transitions " + components) == 0);
  const std::string weights_path = test::fresh_directory("fusion-reference-weights") + "/weights.json";
  std::string output;
  // Without the reference the perturbed run has no ground truth: its frames share no mesh.
  CHECK(test::run_cli("learn-fusion " + plain + " " + perturbed + " -o " + weights_path, &output) == 1);
  CHECK_THAT(output, Contains("ground truth"));
  REQUIRE(test::run_cli("learn-fusion " + plain + " " + perturbed + " -o " + weights_path + " --reference " + perturbed +
                            "=" + source,
                        &output) == 0);
  INFO(output);
  const FusionWeights weights = read_fusion_weights(weights_path);
  CHECK(weights.training_runs.size() == 2);
  REQUIRE_FALSE(weights.components.empty());
  for (const std::string& bad : {std::string(" --reference nowhere=x"), std::string(" --reference justone"),
                                " --reference " + plain + "=x --reference " + plain + "=y"}) {
    INFO(bad);
    CHECK(test::run_cli("learn-fusion " + plain + " -o " + weights_path + bad, &output) == 2);
  }
}
