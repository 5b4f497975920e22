// End-to-end: transitions written by a run, `seqsim transitions`, `seqsim path`.

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/obj_writer.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

/// A cyclic "breathing" ellipsoid: 24 frames per cycle, three cycles.
std::string write_cycle(const std::string& name, int frames = 72) {
  const std::string dir = test::fresh_directory(name);
  const TriangleSoup sphere = icosphere(3, 0.5);
  for (int k = 0; k < frames; ++k) {
    TriangleSoup frame = sphere;
    frame.V.col(0) *= 1.0 + 0.5 * std::sin(2 * M_PI * k / 24.0);
    write_obj(dir + "/f" + std::to_string(k) + ".obj", frame);
  }
  return dir;
}

const std::string fast = " -q -d d2,surface-shell --param d2.samples=100000,surface-shell.samples=100000";

}  // namespace

TEST_CASE("a run of a repeating sequence writes transitions one cycle apart and a motion graph") {
  const std::string frames = write_cycle("cycle");
  const std::string out = test::fresh_directory("cycle-out");
  std::string log;
  REQUIRE(test::run_cli(frames + " -o " + out + " -d d2,d1 --param d2.samples=100000,d1.samples=100000", &log) == 0);
  const auto t = nlohmann::json::parse(test::read_text(out + "/transitions.json"));
  CHECK(t["descriptors"][0]["name"] == "d2");
  REQUIRE(t["transitions"].size() >= 2);
  for (const auto& tr : t["transitions"]) {
    const int gap = std::abs(tr["from_frame"].get<int>() - tr["to_frame"].get<int>());
    INFO(tr.dump());
    // Sampling noise may move a minimum by a frame; half a cycle away would be the wrong answer.
    CHECK(std::min(gap % 24, 24 - gap % 24) <= 1);
  }
  CHECK(t["motion_graph"]["nodes"].get<int>() > 24);
  CHECK_THAT(test::read_text(out + "/motion_graph.dot"), Contains("digraph motion_graph"));
  CHECK_THAT(test::read_text(out + "/transitions.csv"), Contains("from_clip,from_frame,to_clip,to_frame,cost"));
  CHECK_THAT(log, Contains("transitions by d2"));

  // A stricter search finds fewer (or as many) transitions.
  REQUIRE(test::run_cli("transitions " + out + " -q --transition-factor 0.5", &log) == 0);
  CHECK(nlohmann::json::parse(test::read_text(out + "/transitions.json"))["transitions"].size() <= t["transitions"].size());
  REQUIRE(test::run_cli("transitions " + out + " -q", &log) == 0);

  // A random walk and the cheapest path, with blended OBJ frames of the right count and topology.
  REQUIRE(test::run_cli("path " + out + " --walk 120 --seed 5 -q", &log) == 0);
  const auto walk = nlohmann::json::parse(test::read_text(out + "/playlist.json"))["frames"];
  CHECK(walk.size() == 120);
  REQUIRE(test::run_cli("path " + out + " --walk 120 --seed 5 -q --name again", &log) == 0);
  CHECK(test::read_text(out + "/again.json") == test::read_text(out + "/playlist.json"));
  const std::string obj = test::fresh_directory("cycle-play");
  REQUIRE(test::run_cli("path " + out + " --walk 40 --seed 2 -q --write-obj " + obj, &log) == 0);
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(obj)) {
    ++count;
    CHECK(read_mesh(entry.path().string()).mesh.V.rows() == 642);
  }
  CHECK(count == 40);
  CHECK(test::run_cli("path " + out + " --from 3", &log) == 2);
  CHECK(test::run_cli("path " + out + " --from 3 --to 900", &log) == 2);
  CHECK_THAT(log, Contains("no such frame"));
}

TEST_CASE("blending refuses frames of different topology and copies them with --no-blend") {
  // Clip a: spheres; clip b: the same motion on a finer sphere, so transitions join topologies.
  const std::string root = test::fresh_directory("topology");
  for (const char* clip : {"a", "b"}) {
    std::filesystem::create_directories(root + "/" + clip);
    const TriangleSoup sphere = icosphere(clip[0] == 'a' ? 3 : 4, 0.5);
    for (int k = 0; k < 48; ++k) {
      TriangleSoup frame = sphere;
      frame.V.col(0) *= 1.0 + 0.5 * std::sin(2 * M_PI * (k + (clip[0] == 'b' ? 7 : 0)) / 48.0);
      write_obj(root + "/" + clip + "/" + std::to_string(k) + ".obj", frame);
    }
  }
  const std::string out = test::fresh_directory("topology-out");
  std::string log;
  REQUIRE(test::run_cli(root + "/a " + root + "/b -o " + out + " -d d2 --param d2.samples=100000 -q", &log) == 0);
  const auto t = nlohmann::json::parse(test::read_text(out + "/transitions.json"));
  bool crosses = false;
  for (const auto& tr : t["transitions"]) crosses = crosses || (tr["from_clip"] != tr["to_clip"] && tr["in_graph"] == true);
  REQUIRE(crosses);
  const std::string obj = test::fresh_directory("topology-play");
  const int status = test::run_cli("path " + out + " --walk 200 -q --write-obj " + obj, &log);
  const auto walk = nlohmann::json::parse(test::read_text(out + "/playlist.json"))["frames"];
  bool blends_across = false;
  for (const auto& f : walk) blends_across = blends_across || (f.contains("blend_from_clip") && f["blend_from_clip"] != f["clip"]);
  REQUIRE(blends_across);  // the walk leaves every clip: a cross-clip blend must come up
  CHECK(status == 1);
  CHECK_THAT(log, Contains("do not share vertices and faces") && Contains("--no-blend"));
  REQUIRE(test::run_cli("path " + out + " --walk 200 -q --no-blend --write-obj " + obj, &log) == 0);
}
