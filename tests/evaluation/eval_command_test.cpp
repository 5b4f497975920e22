// End to end: frames built in code -> `seqsim` run -> `seqsim eval`.

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "seqsim/evaluation/groundtruth.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/io/obj_writer.hpp"
#include "test_support.hpp"

using namespace seqsim;
namespace fs = std::filesystem;

namespace {

/// Frame k (0..5) of an icosphere in three poses (stretched along y by 1, 1.3, 1.6, with a
/// pose-dependent bend), pose k % 3 with a small k-dependent wobble and rigid motion: exactly
/// the pairs (0, 3), (1, 4), (2, 5) are truly similar.
void write_posed_frame(const std::string& path, int k) {
  TriangleSoup frame = icosphere(3, 1.0);
  const int pose = k % 3;
  for (Eigen::Index i = 0; i < frame.V.rows(); ++i) {
    frame.V(i, 1) *= 1.0 + 0.3 * pose;
    frame.V(i, 0) += 0.1 * pose * frame.V(i, 1) * frame.V(i, 1) + 0.002 * k * std::sin(7.0 * frame.V(i, 2));
  }
  write_obj(path, transformed(frame, test::some_rotation(0.5 * k), Eigen::Vector3d(0.2 * k, 0.0, -0.1 * k)));
}

std::string write_posed_frames() {
  const std::string dir = test::fresh_directory("eval-frames");
  for (int k = 0; k < 6; ++k) write_posed_frame(dir + "/frame_" + std::to_string(k) + ".obj", k);
  return dir;
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(test::read_text(path)); }

/// Runs seqsim on \p frames (paths or directories) into a fresh directory.
std::string run_and_eval_dir(const std::string& frames, const std::string& name) {
  const std::string out = test::fresh_directory(name);
  std::string output;
  REQUIRE(test::run_cli(frames + " -o " + out + " -q -d d2,d1,shell --param d2.samples=20000", &output) == 0);
  return out;
}

}  // namespace

TEST_CASE("seqsim eval writes ground truth, ROC curves and eval.json") {
  const std::string frames = write_posed_frames();
  const std::string out = run_and_eval_dir(frames, "eval-run");

  // An oracle descriptor whose distances are the ground truth itself must score perfectly:
  // checks the plumbing from matrices to numbers exactly.
  std::string output;
  REQUIRE(test::run_cli("eval " + out, &output) == 0);
  INFO(output);
  CHECK(output.find("AUC") != std::string::npos);
  CHECK(output.find("d2") != std::string::npos);

  const MatrixXfRowMajor truth = read_npy(out + "/groundtruth.npy");
  REQUIRE(truth.rows() == 6);
  REQUIRE(truth.cols() == 6);
  std::vector<Vertices> meshes;
  for (int k = 0; k < 6; ++k) meshes.push_back(read_mesh(frames + "/frame_" + std::to_string(k) + ".obj").mesh.V);
  CHECK(truth == registered_hausdorff_matrix(meshes).cast<float>());
  CHECK(truth.diagonal().isZero());
  CHECK(truth == truth.transpose());

  const nlohmann::json eval = read_json(out + "/eval.json");
  CHECK(eval["frames"] == 6);
  const auto& gt = eval["groundtruth"];
  CHECK(gt["available"] == true);
  CHECK(gt["pairs"] == 15);
  CHECK(gt["truly_similar_pairs"] == 3);
  CHECK(gt["up"] == "y");
  CHECK(gt["height"].get<double>() == Approx(height_along(meshes[0], Axis::Y)));
  CHECK(gt["threshold"].get<double>() == Approx(gt["height"].get<double>() * 10.0 / 170.0));
  CHECK(eval["timings"]["groundtruth_seconds"].get<double>() >= 0.0);
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j) CHECK((truth(i, j) < gt["threshold"].get<double>()) == (j - i == 3));

  REQUIRE(eval["descriptors"].size() == read_json(out + "/run.json")["descriptors"].size());
  for (const auto& descriptor : eval["descriptors"]) {
    const std::string name = descriptor["name"];
    INFO(name);
    CHECK(descriptor["roc_curve"] == "roc/" + name + ".csv");
    const std::string csv = test::read_text(out + "/roc/" + name + ".csv");
    CHECK(csv.rfind("threshold,tpr,fpr\n-inf,0,0\n", 0) == 0);
    CHECK(csv.size() > 30);
    CHECK(csv.substr(csv.size() - 5) == ",1,1\n");
    const auto& all = descriptor["roc"][0];
    CHECK(all["clip"].is_null());
    CHECK(all["pairs"] == 15);
    CHECK(all["auc"].get<double>() >= 0.0);
    CHECK(all["auc"].get<double>() <= 1.0);
    CHECK(descriptor["retrieval"].is_null());
  }
}

TEST_CASE("seqsim eval scores a perfect descriptor 1 and adds retrieval with --classes") {
  const std::string frames = write_posed_frames();
  const std::string out = run_and_eval_dir(frames, "eval-oracle");
  REQUIRE(test::run_cli("eval -q " + out) == 0);
  // Add the ground truth itself as a descriptor matrix.
  fs::copy_file(out + "/groundtruth.npy", out + "/oracle.npy");
  nlohmann::json run = read_json(out + "/run.json");
  run["descriptors"].push_back({{"name", "oracle"}, {"matrix", "oracle.npy"}});
  test::write_text(out + "/run.json", run.dump());
  // Classes by pose: frames k and k + 3 belong together.
  const std::string classes = out + "/poses.cla";
  test::write_text(classes, "PSB 1\n3 6\npose0 0 2\n0\n3\npose1 0 2\n1\n4\npose2 0 2\n2\n5\n");

  std::string output;
  REQUIRE(test::run_cli("eval " + out + " --classes " + classes, &output) == 0);
  INFO(output);
  CHECK(output.find("mAP") != std::string::npos);
  const nlohmann::json eval = read_json(out + "/eval.json");
  const auto& oracle = eval["descriptors"].back();
  REQUIRE(oracle["name"] == "oracle");
  CHECK(oracle["roc"][0]["auc"] == 1.0);
  CHECK(oracle["roc"][0]["average_precision"] == 1.0);
  CHECK(oracle["roc"][0]["equal_error_rate"] == 0.0);
  CHECK(oracle["roc"][0]["tpr_at_fpr_5"] == 1.0);
  CHECK(oracle["retrieval"]["queries"] == 6);
  CHECK(oracle["retrieval"]["nearest_neighbor"] == 1.0);
  CHECK(oracle["retrieval"]["mean_average_precision"] == 1.0);
  CHECK(eval["classification"]["classes"] == 3);
  for (const auto& descriptor : eval["descriptors"]) CHECK(descriptor["retrieval"]["first_tier"].is_number());
}

TEST_CASE("seqsim eval options change the threshold") {
  const std::string out = run_and_eval_dir(write_posed_frames(), "eval-options");
  REQUIRE(test::run_cli("eval -q " + out + " --threshold 1e-12") == 0);
  nlohmann::json eval = read_json(out + "/eval.json");
  CHECK(eval["groundtruth"]["threshold"] == 1e-12);
  CHECK(eval["groundtruth"]["threshold_source"] == "absolute");
  CHECK(eval["groundtruth"]["truly_similar_pairs"] == 0);
  CHECK(eval["descriptors"][0]["roc"][0]["auc"].is_null());  // no similar pair: no ROC
  CHECK(eval["descriptors"][0]["roc_curve"].is_null());

  REQUIRE(test::run_cli("eval -q " + out + " --up x --threshold-ratio 0.5") == 0);
  eval = read_json(out + "/eval.json");
  CHECK(eval["groundtruth"]["up"] == "x");
  CHECK(eval["groundtruth"]["threshold"].get<double>() == Approx(0.5 * eval["groundtruth"]["height"].get<double>()));

  std::string output;
  CHECK(test::run_cli("eval " + out + " --threshold 0.1 --threshold-ratio 0.1", &output) == 2);
  CHECK(test::run_cli("eval " + out + " --up w", &output) == 2);
  CHECK(test::run_cli("eval", &output) == 2);
  CHECK(test::run_cli("eval --help", &output) == 0);
  CHECK(output.find("--threshold-ratio") != std::string::npos);
}

TEST_CASE("seqsim eval explains why ground truth is impossible") {
  const std::string frames = test::fresh_directory("eval-mixed");
  write_obj(frames + "/a_0.obj", icosphere(2, 1.0));
  write_obj(frames + "/a_1.obj", icosphere(2, 1.1));
  write_obj(frames + "/a_2.obj", icosphere(3, 1.0));
  const std::string out = run_and_eval_dir(frames, "eval-mixed-run");
  std::string output;
  CHECK(test::run_cli("eval " + out, &output) == 1);
  CHECK(output.find("frame 2 (" + frames + "/a_2.obj) has 642 vertices but frame 0") != std::string::npos);
  CHECK_FALSE(fs::exists(out + "/eval.json"));

  // With a class file the retrieval statistics are still computed.
  test::write_text(out + "/c.cla", "PSB 1\n1 2\nsmall 0 2\n0\n1\n");
  REQUIRE(test::run_cli("eval " + out + " --classes " + out + "/c.cla", &output) == 0);
  const nlohmann::json eval = read_json(out + "/eval.json");
  CHECK(eval["groundtruth"]["available"] == false);
  CHECK(eval["groundtruth"]["reason"].get<std::string>().find("642 vertices") != std::string::npos);
  CHECK(eval["descriptors"][0]["retrieval"]["queries"] == 2);
  CHECK_FALSE(fs::exists(out + "/groundtruth.npy"));

  // Class file errors name the file and line.
  test::write_text(out + "/bad.cla", "PSB 1\n1 2\nsmall 0 2\n0\nx\n");
  CHECK(test::run_cli("eval " + out + " --classes " + out + "/bad.cla", &output) == 1);
  CHECK(output.find("bad.cla:5:") != std::string::npos);

  const std::string single = test::fresh_directory("eval-single");
  write_obj(single + "/only.obj", icosphere(2, 1.0));
  const std::string single_out = run_and_eval_dir(single, "eval-single-run");
  CHECK(test::run_cli("eval " + single_out, &output) == 1);
  CHECK(output.find("only one frame") != std::string::npos);

  CHECK(test::run_cli("eval " + frames, &output) == 1);  // not a run directory
  CHECK(output.find("run.json: cannot open: not a finished seqsim run directory") != std::string::npos);
}

TEST_CASE("seqsim eval gives per-clip rows and ground truth across clips") {
  // Clip a: frames 0, 1, 3 (poses 0, 1, 0); clip b: frames 2, 4, 5 (poses 2, 1, 2).
  const std::string root = test::fresh_directory("eval-clips");
  fs::create_directories(root + "/a");
  fs::create_directories(root + "/b");
  for (int k : {0, 1, 3}) write_posed_frame(root + "/a/f" + std::to_string(k) + ".obj", k);
  for (int k : {2, 4, 5}) write_posed_frame(root + "/b/f" + std::to_string(k) + ".obj", k);
  const std::string out = run_and_eval_dir(root + "/a " + root + "/b", "eval-clips-run");
  std::string output;
  REQUIRE(test::run_cli("eval " + out, &output) == 0);
  INFO(output);
  const nlohmann::json eval = read_json(out + "/eval.json");
  // Truly similar: (0, 3) in a, (2, 5) in b, and (1, 4) across the clips.
  CHECK(eval["groundtruth"]["truly_similar_pairs"] == 3);
  const auto& roc = eval["descriptors"][0]["roc"];
  REQUIRE(roc.size() == 3);
  CHECK(roc[0]["clip"].is_null());
  CHECK(roc[0]["pairs"] == 15);
  CHECK(roc[1]["clip"] == root + "/a");
  CHECK(roc[2]["clip"] == root + "/b");
  for (int c : {1, 2}) {
    CHECK(roc[c]["pairs"] == 3);
    CHECK(roc[c]["truly_similar_pairs"] == 1);
    CHECK(roc[c]["auc"].is_number());
  }
  CHECK(output.find(root + "/b") != std::string::npos);
}

TEST_CASE("seqsim eval --rerank emr scores every descriptor re-ranked beside itself") {
  const std::string frames = write_posed_frames();
  const std::string out = run_and_eval_dir(frames, "eval-emr");
  std::string output;
  REQUIRE(test::run_cli("eval " + out + " --rerank emr --emr-anchors 4 --emr-nearest 2 --emr-alpha 0.9", &output) == 0);
  INFO(output);
  CHECK(output.find("d2+emr") != std::string::npos);
  const auto eval = read_json(out + "/eval.json");
  CHECK(eval["options"]["rerank"]["method"] == "emr");
  CHECK(eval["options"]["rerank"]["anchors"] == 4);
  std::vector<std::string> names;
  for (const auto& d : eval["descriptors"]) names.push_back(d["name"]);
  CHECK(names == std::vector<std::string>{"d2", "d1", "surface-shell", "d2+emr", "d1+emr", "surface-shell+emr"});
  for (const char* name : {"d2", "d1", "surface-shell"}) {
    INFO(name);
    // The re-ranked matrix: symmetric, zero diagonal, dissimilarities in [0, 1].
    const MatrixXfRowMajor m = read_npy(out + "/" + name + ".emr.npy");
    REQUIRE(m.rows() == 6);
    REQUIRE(m.cols() == 6);
    CHECK((m - m.transpose()).cwiseAbs().maxCoeff() < 1e-6f);
    CHECK(m.diagonal().cwiseAbs().maxCoeff() < 1e-6f);
    CHECK(m.minCoeff() >= -1e-6f);
    CHECK(m.maxCoeff() <= 1.0f + 1e-6f);
  }
  // A run into the directory later removes the re-ranked matrices with the rest of the evaluation.
  REQUIRE(test::run_cli(frames + " -o " + out + " -q -d d2 --param d2.samples=20000", &output) == 0);
  CHECK_FALSE(fs::exists(out + "/d1.emr.npy"));
  CHECK_FALSE(fs::exists(out + "/d2.emr.npy"));

  CHECK(test::run_cli("eval " + out + " --rerank pagerank", &output) == 2);
  CHECK(output.find("--rerank must be emr") != std::string::npos);
  CHECK(test::run_cli("eval " + out + " --rerank emr --emr-alpha 1.5", &output) == 2);
  CHECK(test::run_cli("eval " + out + " --emr-anchors 10", &output) == 2);
  CHECK(output.find("need --rerank emr") != std::string::npos);
}

TEST_CASE("seqsim eval on a neighbour run: every pair when the sample covers them, else a sample with intervals") {
  const std::string frames = write_posed_frames();
  const std::string dense = run_and_eval_dir(frames, "eval-neighbours-dense");
  const std::string sparse = test::fresh_directory("eval-neighbours-sparse");
  REQUIRE(test::run_cli(frames + " -o " + sparse + " -q -d d2,d1,shell --param d2.samples=20000 --neighbors 2", nullptr) ==
          0);
  REQUIRE(test::run_cli("eval -q " + dense) == 0);
  std::string output;
  REQUIRE(test::run_cli("eval " + sparse, &output) == 0);
  INFO(output);
  CHECK(output.find("precision@2") != std::string::npos);
  CHECK_FALSE(fs::exists(sparse + "/groundtruth.npy"));
  const nlohmann::json a = read_json(dense + "/eval.json"), b = read_json(sparse + "/eval.json");
  // 15 pairs, fewer than the default sample: every pair, the dense run's numbers exactly.
  CHECK(b["groundtruth"]["sample"]["exhaustive"] == true);
  CHECK(b["groundtruth"]["sample"]["sampled_pairs"] == 15);
  CHECK(b["groundtruth"]["truly_similar_pairs"] == a["groundtruth"]["truly_similar_pairs"]);
  CHECK(b["groundtruth"]["matrix"].is_null());
  const MatrixXfRowMajor truth = read_npy(dense + "/groundtruth.npy");
  const double threshold = a["groundtruth"]["threshold"].get<double>();
  for (std::size_t d = 0; d < 3; ++d) {
    const std::string name = a["descriptors"][d]["name"];
    INFO(name);
    CHECK(b["descriptors"][d]["roc"][0] == a["descriptors"][d]["roc"][0]);
    CHECK(test::read_text(sparse + "/roc/" + name + ".csv") == test::read_text(dense + "/roc/" + name + ".csv"));
    CHECK(b["descriptors"][d]["confidence"].is_null());
    // The lists' score, counted here from the dense ground truth.
    const MatrixXiRowMajor lists = read_npy_int32(sparse + "/" + name + ".neighbors.npy");
    int similar = 0;
    for (Eigen::Index i = 0; i < 6; ++i)
      for (Eigen::Index c = 0; c < 2; ++c) similar += truth(i, lists(i, c)) < threshold;
    const auto& score = b["descriptors"][d]["neighbor_lists"];
    CHECK(score["listed"] == 12);
    CHECK(score["truly_similar"] == similar);
    CHECK(score["precision"].get<double>() == Approx(similar / 12.0));
  }
  // A sample of 9 of the 15 pairs: estimates with intervals, ground truth of the sample and the lists.
  REQUIRE(test::run_cli("eval -q " + sparse + " --sample-pairs 9 --bootstrap 50", &output) == 0);
  const nlohmann::json c = read_json(sparse + "/eval.json");
  const auto& sample = c["groundtruth"]["sample"];
  CHECK(sample["exhaustive"] == false);
  CHECK(sample["sampled_pairs"] == 9);
  CHECK(sample["pairs_in_run"] == 15);
  CHECK(sample["evaluated_pairs"].get<int>() >= 9);
  CHECK(sample["evaluated_pairs"].get<int>() <= 15);
  CHECK(c["groundtruth"]["pairs"] == 9);
  for (const auto& descriptor : c["descriptors"]) {
    INFO(descriptor["name"]);
    CHECK(descriptor["roc"][0]["pairs"] == 9);
    if (!descriptor["roc"][0]["auc"].is_null()) {
      const auto& interval = descriptor["confidence"]["auc"];
      CHECK(interval[0].get<double>() <= descriptor["roc"][0]["auc"].get<double>() + 1e-12);
      CHECK(interval[1].get<double>() >= descriptor["roc"][0]["auc"].get<double>() - 1e-12);
    }
  }
  CHECK(test::run_cli("eval -q " + sparse + " --rerank emr", &output) == 2);
  CHECK(output.find("--neighbors run") != std::string::npos);
}
