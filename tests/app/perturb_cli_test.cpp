// End to end: `seqsim perturb` a sequence with correspondence, run on the copy, and
// `seqsim eval --reference` against the source.

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "seqsim/io/frame_list.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/npy.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("seqsim perturb keeps the frame count and gives every frame its own topology") {
  const std::string source = test::fresh_directory("perturb-source");
  test::write_breathing_sequence(source, 8);
  const std::string copy = test::fresh_directory("perturb-copy");
  std::string output;
  REQUIRE(test::run_cli("perturb " + source + " " + copy + " -q --remesh --holes 0.02 --noise 0.002 --shuffle --seed 3",
                        &output) == 0);
  INFO(output);
  const std::vector<std::string> in = collect_frame_paths({source}, false), out = collect_frame_paths({copy}, false);
  REQUIRE(out.size() == in.size());
  for (std::size_t k = 0; k < in.size(); ++k) {
    CHECK(fs::path(out[k]).filename() == fs::path(in[k]).filename());
    const TriangleSoup a = read_mesh(in[k]).mesh, b = read_mesh(out[k]).mesh;
    CHECK(b.V.rows() != a.V.rows());
    CHECK(count_boundary_edges(b.F) > 0);  // holes
  }
  // Remeshing alone (no shuffle to tell frames apart): no two frames share their faces.
  const std::string remeshed = test::fresh_directory("perturb-remeshed");
  REQUIRE(test::run_cli("perturb " + source + " " + remeshed + " -q --remesh") == 0);
  std::vector<Faces> faces;
  for (const std::string& path : collect_frame_paths({remeshed}, false)) faces.push_back(read_mesh(path).mesh.F);
  for (std::size_t a = 0; a < faces.size(); ++a)
    for (std::size_t b = a + 1; b < faces.size(); ++b)
      CHECK_FALSE((faces[a].rows() == faces[b].rows() && faces[a] == faces[b]));
  // The same command writes the same files.
  const std::string again = test::fresh_directory("perturb-again");
  REQUIRE(test::run_cli("perturb " + source + " " + again + " -q --remesh --holes 0.02 --noise 0.002 --shuffle --seed 3") == 0);
  for (const std::string& path : out) CHECK(test::read_text(path) == test::read_text(again + "/" + fs::path(path).filename().string()));

  CHECK(test::run_cli("perturb " + source + " " + source + " -q --noise 0.01", &output) == 2);
  CHECK_THAT(output, Contains("overwrite"));
  CHECK(test::run_cli("perturb " + source + " " + copy + " -q --holes 0.7", &output) == 2);
  CHECK_THAT(output, Contains("--holes"));
}

TEST_CASE("seqsim eval --reference takes the ground truth from the source frames and refuses another length") {
  const std::string source = test::fresh_directory("reference-source");
  test::write_breathing_sequence(source, 10);
  const std::string copy = test::fresh_directory("reference-copy");
  REQUIRE(test::run_cli("perturb " + source + " " + copy + " -q --remesh --shuffle") == 0);
  const std::string plain = test::fresh_directory("reference-plain-run"), perturbed = test::fresh_directory("reference-run");
  const std::string descriptors = " -q --no-transitions -d d2 --param d2.samples=20000";
  REQUIRE(test::run_cli(source + " -o " + plain + descriptors) == 0);
  REQUIRE(test::run_cli(copy + " -o " + perturbed + descriptors) == 0);
  std::string output;
  // Without a reference the copy has no ground truth: its frames share no mesh.
  CHECK(test::run_cli("eval -q " + perturbed, &output) == 1);
  REQUIRE(test::run_cli("eval -q " + plain) == 0);
  REQUIRE(test::run_cli("eval -q " + perturbed + " --reference " + source, &output) == 0);
  INFO(output);
  CHECK(read_npy(perturbed + "/groundtruth.npy") == read_npy(plain + "/groundtruth.npy"));
  const auto eval = nlohmann::json::parse(test::read_text(perturbed + "/eval.json"));
  CHECK(eval["groundtruth"]["reference"] == source);

  // Another order (--keep-order, reversed): each frame still gets its own source, by name.
  std::string reversed;
  const std::vector<std::string> copies = collect_frame_paths({copy}, false);
  for (auto it = copies.rbegin(); it != copies.rend(); ++it) reversed += " " + *it;
  const std::string backwards = test::fresh_directory("reference-reversed-run");
  REQUIRE(test::run_cli(reversed + " --keep-order -o " + backwards + descriptors) == 0);
  REQUIRE(test::run_cli("eval -q " + backwards + " --reference " + source) == 0);
  const MatrixXfRowMajor forward = read_npy(plain + "/groundtruth.npy"), back = read_npy(backwards + "/groundtruth.npy");
  const Eigen::Index n = forward.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) CHECK(back(i, j) == forward(n - 1 - i, n - 1 - j));
  // Frames that are not the reference's by name are refused.
  const std::string renamed = test::fresh_directory("reference-renamed");
  for (const std::string& path : collect_frame_paths({source}, false))
    fs::copy_file(path, renamed + "/other_" + fs::path(path).filename().string());
  CHECK(test::run_cli("eval -q " + perturbed + " --reference " + renamed, &output) == 1);
  CHECK_THAT(output, Contains("no reference frame is named like"));
  CHECK(test::run_cli("eval -q " + perturbed + " --reference /nonexistent/frames", &output) == 1);
  CHECK_THAT(output, Contains("not a directory"));

  const std::string shorter = test::fresh_directory("reference-shorter");
  test::write_breathing_sequence(shorter, 9);
  CHECK(test::run_cli("eval -q " + perturbed + " --reference " + shorter, &output) == 1);
  CHECK_THAT(output, Contains("the reference has 9 frames, the run 10"));
}
