#include <catch2/catch.hpp>
#include <algorithm>
#include <filesystem>
#include <string>

#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/sequences/mesh_topology.hpp"
#include "test_support.hpp"

using namespace seqsim;

TEST_CASE("seqsim generate writes a readable sequence with constant topology") {
  const std::string dir = test::fresh_directory("generate") + "/out";
  std::string output;
  REQUIRE(test::run_cli("generate --motion dance -o " + dir + " --frames 3 --vertices 3000 --seed 4", &output) == 0);
  CHECK(output.find("dance, default body, 3 frames") != std::string::npos);
  const LoadedMesh first = read_mesh(dir + "/frame_0000.obj");
  CHECK(first.stats.degenerate_faces_dropped == 0);
  CHECK(first.stats.duplicate_faces_dropped == 0);
  CHECK(static_cast<double>(first.mesh.V.rows()) == Approx(3000).epsilon(0.25));
  CHECK(check_closed_manifold(first.mesh).is_closed_manifold());
  for (const std::string name : {"frame_0001.obj", "frame_0002.obj"}) {
    const LoadedMesh frame = read_mesh(dir + "/" + name);
    CHECK(frame.mesh.V.rows() == first.mesh.V.rows());
    CHECK(frame.mesh.F == first.mesh.F);
    CHECK((frame.mesh.V - first.mesh.V).norm() > 0.1);
  }
  CHECK_FALSE(std::filesystem::exists(dir + "/frame_0003.obj"));
}

TEST_CASE("seqsim generate is byte-for-byte repeatable and honours --body, --height and --quiet") {
  const std::string base = test::fresh_directory("generate-repeat");
  const std::string options = " --motion walk --frames 2 --vertices 2000 --body stocky --height 1.5 --quiet";
  std::string output;
  REQUIRE(test::run_cli("generate -o " + base + "/a" + options, &output) == 0);
  CHECK(output.empty());
  REQUIRE(test::run_cli("generate -o " + base + "/b" + options) == 0);
  for (const std::string name : {"/frame_0000.obj", "/frame_0001.obj"})
    CHECK(test::read_text(base + "/a" + name) == test::read_text(base + "/b" + name));
  const TriangleSoup walker = read_mesh(base + "/a/frame_0000.obj").mesh;
  CHECK(walker.V.col(1).maxCoeff() - walker.V.col(1).minCoeff() == Approx(1.5).epsilon(0.06));
}

TEST_CASE("seqsim generate rejects bad options with exit status 2") {
  const std::string dir = test::fresh_directory("generate-bad");
  std::string output;
  CHECK(test::run_cli("generate --motion moonwalk -o " + dir, &output) == 2);
  CHECK(output.find("run-circle, dance, sprint, walk, jump") != std::string::npos);
  CHECK(test::run_cli("generate --motion walk", &output) == 2);
  CHECK(output.find("-o DIR") != std::string::npos);
  CHECK(test::run_cli("generate -o " + dir + " --frames 0") == 2);
  CHECK(test::run_cli("generate -o " + dir + " --vertices lots") == 2);
  CHECK(test::run_cli("generate -o " + dir + " --body giant") == 2);
  CHECK(test::run_cli("generate -o " + dir + " --no-such-option") == 2);
  CHECK(std::filesystem::is_empty(dir));
}

TEST_CASE("seqsim generate --list and --help describe motions, bodies and options") {
  std::string output;
  REQUIRE(test::run_cli("generate --list", &output) == 0);
  for (const std::string name : {"run-circle", "dance", "sprint", "walk", "jump", "default", "stocky", "slender"})
    CHECK(output.find(name + ":") != std::string::npos);
  REQUIRE(test::run_cli("generate --help", &output) == 0);
  for (const std::string option : {"--motion", "--output", "--frames", "--vertices", "--seed", "--height", "--body"})
    CHECK(output.find(option) != std::string::npos);
}

TEST_CASE("seqsim generate --clips writes a motion library: motions cycle and seeds count up") {
  const std::string base = test::fresh_directory("generate-library");
  std::string output;
  REQUIRE(test::run_cli("generate --clips 3 -m walk,jump -n 2 --vertices 1000 --seed 5 -o " + base + "/lib", &output) ==
          0);
  CHECK(output.find("3 clips (2 motions), 6 frames") != std::string::npos);
  std::vector<std::string> clips;
  for (const auto& entry : std::filesystem::directory_iterator(base + "/lib")) clips.push_back(entry.path().filename());
  std::sort(clips.begin(), clips.end());
  CHECK(clips == std::vector<std::string>{"0000-walk", "0001-jump", "0002-walk"});
  // Clip k is the sequence of its motion with seed 5 + k, byte for byte.
  REQUIRE(test::run_cli("generate -q -m walk -n 2 --vertices 1000 --seed 7 -o " + base + "/one") == 0);
  CHECK(test::read_text(base + "/lib/0002-walk/frame_0001.obj") == test::read_text(base + "/one/frame_0001.obj"));
  CHECK(test::read_text(base + "/lib/0000-walk/frame_0001.obj") != test::read_text(base + "/one/frame_0001.obj"));
  CHECK(read_mesh(base + "/lib/0001-jump/frame_0000.obj").mesh.F == read_mesh(base + "/one/frame_0000.obj").mesh.F);
  CHECK(test::run_cli("generate --clips -1 -o " + base + "/bad", &output) == 2);
  // A smaller library into the same directory leaves exactly its own clips (others' files kept).
  test::write_text(base + "/lib/notes.txt", "mine\n");
  REQUIRE(test::run_cli("generate --clips 1 -m jump -n 2 --vertices 1000 -o " + base + "/lib", &output) == 0);
  CHECK(output.find("removed 3 clips of an earlier library") != std::string::npos);
  CHECK(std::filesystem::exists(base + "/lib/0000-jump/frame_0001.obj"));
  CHECK_FALSE(std::filesystem::exists(base + "/lib/0000-walk"));
  CHECK_FALSE(std::filesystem::exists(base + "/lib/0002-walk"));
  CHECK(std::filesystem::exists(base + "/lib/notes.txt"));
}
