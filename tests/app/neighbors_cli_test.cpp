// `seqsim --neighbors K`: neighbour lists instead of dense matrices, end to end.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "seqsim/io/npy.hpp"
#include "seqsim/io/run_directory.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string descriptors =
    " -q -d d2,surface-spherical-rotation -p d2.samples=20000,surface-spherical-rotation.samples=20000";

}  // namespace

TEST_CASE("seqsim --neighbors K writes N x K lists that agree with the dense run, and later commands say what they need") {
  const std::string frames = test::fresh_directory("cli-neighbours-frames");
  test::write_breathing_sequence(frames, 9);
  const std::string dense = test::fresh_directory("cli-neighbours-dense");
  const std::string sparse = test::fresh_directory("cli-neighbours-sparse");
  // Breathing frames 4 apart look alike: with 4 frames a second and a 1 s gap there are transitions.
  const std::string transitions = " --transition-descriptor surface-spherical-rotation --fps 4 --min-gap 1";
  REQUIRE(test::run_cli(frames + " -o " + dense + descriptors + transitions) == 0);
  std::string log;
  REQUIRE(test::run_cli(frames + " -o " + sparse + descriptors + transitions + " --neighbors 3", &log) == 0);
  // The transition search among each frame's 3 nearest frames outside its playback band finds
  // the dense run's transitions here.
  const std::string dense_transitions = test::read_text(dense + "/transitions.csv");
  CHECK(std::count(dense_transitions.begin(), dense_transitions.end(), '\n') > 1);
  CHECK(test::read_text(sparse + "/transitions.csv") == dense_transitions);
  for (const char* name : {"d2", "surface-spherical-rotation"}) {
    INFO(name);
    CHECK_FALSE(fs::exists(sparse + "/" + name + ".npy"));
    const MatrixXiRowMajor rows = read_npy_int32(sparse + "/" + name + ".neighbors.npy");
    const MatrixXfRowMajor distances = read_npy(sparse + "/" + name + ".neighbor_distances.npy");
    const MatrixXfRowMajor matrix = read_npy(dense + "/" + name + ".npy");
    REQUIRE(rows.rows() == 9);
    REQUIRE(rows.cols() == 3);
    for (Eigen::Index i = 0; i < 9; ++i)
      for (Eigen::Index c = 0; c < 3; ++c) {
        CHECK(distances(i, c) == matrix(i, rows(i, c)));
        // Nothing left out is nearer than the third listed.
        for (Eigen::Index j = 0; j < 9; ++j)
          if (j != i && (rows.row(i).array() != j).all()) CHECK(matrix(i, j) >= distances(i, 2));
      }
    CHECK(read_npy(sparse + "/" + name + ".features.npy") == read_npy(dense + "/" + name + ".features.npy"));
  }
  // The same run holding no vector in memory (each read back from the feature tables when a pair
  // is measured) writes the same lists, tables and transitions.
  const std::string read_back = test::fresh_directory("cli-neighbours-read-back");
  REQUIRE(test::run_cli(frames + " -o " + read_back + descriptors + transitions + " --neighbors 3 --max-memory 1e-12") ==
          0);
  CHECK(test::read_text(read_back + "/transitions.csv") == dense_transitions);
  for (const char* name : {"d2", "surface-spherical-rotation"})
    for (const char* file : {".neighbors.npy", ".neighbor_distances.npy", ".features.npy", ".transition_candidates.npy"}) {
      INFO(name << file);
      if (fs::exists(sparse + "/" + name + file))
        CHECK(test::read_text(read_back + "/" + name + file) == test::read_text(sparse + "/" + name + file));
    }
  const auto read_back_run = nlohmann::json::parse(test::read_text(read_back + "/run.json"));
  CHECK(read_back_run["descriptors"][1]["neighbor_search"]["rows_read_back"] == 9);
  CHECK(read_back_run["descriptors"][1]["neighbor_search"]["exact_pairs"] ==
        nlohmann::json::parse(test::read_text(sparse + "/run.json"))["descriptors"][1]["neighbor_search"]["exact_pairs"]);

  const auto run = nlohmann::json::parse(test::read_text(sparse + "/run.json"));
  CHECK(run["descriptors"][1]["neighbor_search"]["rows_read_back"] == 0);
  CHECK(run["neighbors"] == 3);
  CHECK(run["descriptors"][1]["matrix"].is_null());
  CHECK(run["descriptors"][1]["neighbors"] == "surface-spherical-rotation.neighbors.npy");
  CHECK(run["descriptors"][1]["neighbor_search"]["pairs"] == 36);
  CHECK(run["descriptors"][1]["neighbor_search"]["bound"] == true);
  CHECK(run["descriptors"][0]["neighbor_search"]["exact_pairs"] == 36);
  // The reader checks and returns the lists; commands that need dense matrices say so.
  const RunIndex index = read_run_index(sparse);
  const RunNeighbors lists = read_run_neighbors(index, 1);
  CHECK(lists.rows == read_npy_int32(sparse + "/surface-spherical-rotation.neighbors.npy"));
  CHECK_THROWS_WITH(read_run_matrix(index, 0), Contains("--neighbors"));
  // seqsim transitions searches the candidates the run kept again: the run's own transitions;
  // path plays them; another playback band is refused, naming the run's.
  const std::string run_transitions = test::read_text(sparse + "/transitions.csv");
  REQUIRE(test::run_cli("transitions -q " + sparse + transitions, &log) == 0);
  CHECK(test::read_text(sparse + "/transitions.csv") == run_transitions);
  REQUIRE(test::run_cli("path -q " + sparse + " --walk 40", &log) == 0);
  CHECK(fs::exists(sparse + "/playlist.csv"));
  // The cheapest path between two frames of the graph (it once read the dense matrix that such a
  // run does not have) is the dense run's.
  const auto walk = nlohmann::json::parse(test::read_text(sparse + "/playlist.json"))["frames"];
  const std::string ends = " --from " + std::to_string(walk.front()["frame"].get<int>()) + " --to " +
                           std::to_string(walk.back()["frame"].get<int>());
  REQUIRE(test::run_cli("path -q " + sparse + ends + " --name cheapest", &log) == 0);
  REQUIRE(test::run_cli("path -q " + dense + ends + " --name cheapest", &log) == 0);
  CHECK(nlohmann::json::parse(test::read_text(sparse + "/cheapest.json"))["frames"] ==
        nlohmann::json::parse(test::read_text(dense + "/cheapest.json"))["frames"]);
  CHECK(test::run_cli("transitions " + sparse + " --transition-descriptor surface-spherical-rotation --fps 4 --min-gap 2",
                      &log) == 2);
  CHECK_THAT(log, Contains("playback band of 4 frames"));
  CHECK(test::run_cli("transitions " + sparse + " --transition-descriptor d2 --fps 4 --min-gap 1", &log) == 2);
  CHECK_THAT(log, Contains("kept no transition candidates for d2"));
  // The run's own search takes one transition descriptor.
  log.clear();
  CHECK(test::run_cli(frames + " -o " + sparse + descriptors +
                          " --neighbors 3 --transition-descriptor d2:1,surface-spherical-rotation:1",
                      &log) == 2);
  CHECK_THAT(log, Contains("one descriptor"));
  // A dense run over the neighbour run removes its lists.
  REQUIRE(test::run_cli(frames + " -o " + sparse + descriptors + " --no-transitions") == 0);
  CHECK_FALSE(fs::exists(sparse + "/d2.neighbors.npy"));
  CHECK(fs::exists(sparse + "/d2.npy"));
}

TEST_CASE("a dense run that would not fit in memory is refused before it starts, naming --neighbors") {
  const std::string frames = test::fresh_directory("cli-neighbours-memory");
  test::write_breathing_sequence(frames, 6);
  const std::string out = test::fresh_directory("cli-neighbours-memory-out");
  test::write_text(out + "/keep.txt", "an earlier file\n");
  std::string log;
  CHECK(test::run_cli(frames + " -o " + out + descriptors + " --max-memory 1e-9", &log) == 2);
  CHECK_THAT(log, Contains("--neighbors"));
  CHECK_THAT(log, Contains("6 frames x 2 descriptors"));
  CHECK(fs::exists(out + "/keep.txt"));
  CHECK_FALSE(fs::exists(out + "/run.json"));
  // The same run with neighbour lists needs no such memory.
  CHECK(test::run_cli(frames + " -o " + out + descriptors + " --max-memory 1e-9 --neighbors 2 --no-transitions") == 0);
  for (const char* bad : {"--neighbors -1", "--neighbors 10001", "--max-memory -1"}) {
    INFO(bad);
    log.clear();
    CHECK(test::run_cli(frames + " -o " + out + descriptors + " " + bad, &log) == 2);
  }
}

TEST_CASE("a dense run from standard input stops where one more frame would not fit, keeping the frames before") {
  const std::string frames = test::fresh_directory("cli-neighbours-stdin");
  const auto paths = test::write_breathing_sequence(frames, 6);
  std::string list;
  for (const std::string& path : paths) list += path + "\n";
  test::write_text(frames + "/list.txt", list);
  const std::string out = test::fresh_directory("cli-neighbours-stdin-out");
  // Two descriptors need 36 N^2 bytes: 3 frames fit in 400 bytes, 4 do not.
  char limit[32];
  std::snprintf(limit, sizeof limit, "%.9g", 400.0 / (1 << 30));
  std::string log;
  CHECK(test::run_cli("- -o " + out + descriptors + " --no-transitions --max-memory " + limit +
                          " < " + frames + "/list.txt",
                      &log) == 1);
  CHECK_THAT(log, Contains("stopped after 3 frames"));
  CHECK_THAT(log, Contains("--neighbors"));
  CHECK(read_npy(out + "/d2.npy").rows() == 3);
  const auto run = nlohmann::json::parse(test::read_text(out + "/run.json"));
  CHECK(run["stopped_on_memory"] == true);
  // With neighbour lists the same input goes through.
  CHECK(test::run_cli("- -o " + out + descriptors + " --no-transitions --neighbors 2 --max-memory " +
                          std::string(limit) + " < " + frames + "/list.txt") == 0);
  CHECK(read_npy_int32(out + "/d2.neighbors.npy").rows() == 6);
}

TEST_CASE("approximate lists with every frame a candidate are the exact lists, and the option is checked") {
  const std::string frames = test::fresh_directory("cli-approximate-frames");
  test::write_breathing_sequence(frames, 9);
  const std::string exact = test::fresh_directory("cli-approximate-exact");
  const std::string approximate = test::fresh_directory("cli-approximate");
  REQUIRE(test::run_cli(frames + " -o " + exact + descriptors + " --neighbors 3 --no-transitions") == 0);
  // 9 frames, 8 candidates: every earlier frame is compared, so the lists are exact.
  REQUIRE(test::run_cli(frames + " -o " + approximate + descriptors + " --neighbors 3 --neighbors-approximate 8 --no-transitions") == 0);
  for (const char* name : {"d2", "surface-spherical-rotation"}) {
    INFO(name);
    CHECK(read_npy_int32(approximate + "/" + name + ".neighbors.npy") == read_npy_int32(exact + "/" + name + ".neighbors.npy"));
    CHECK(read_npy(approximate + "/" + name + ".neighbor_distances.npy") ==
          read_npy(exact + "/" + name + ".neighbor_distances.npy"));
  }
  const auto run = nlohmann::json::parse(test::read_text(approximate + "/run.json"));
  CHECK(run["neighbors_approximate"] == 8);
  std::string log;
  CHECK(test::run_cli(frames + " -o " + exact + descriptors + " --neighbors 3 --neighbors-approximate 8 --no-transitions --append", &log) != 0);
  CHECK_THAT(log, Contains("--neighbors-approximate"));
  CHECK(test::run_cli(frames + " -o " + approximate + descriptors + " --neighbors 3 --neighbors-approximate 2", &log) == 2);
  CHECK_THAT(log, Contains("--neighbors-approximate must be 0 or in [K"));
  CHECK(test::run_cli(frames + " -o " + approximate + descriptors + " --neighbors-approximate 5", &log) == 2);
  CHECK_THAT(log, Contains("needs --neighbors K"));
}
