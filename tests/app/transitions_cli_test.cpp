// End-to-end: transitions written by a run, `seqsim transitions`, `seqsim path`.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/io/obj_writer.hpp"
#include "seqsim/transitions/floor_alignment.hpp"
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

  // Refined: each pair within 3 frames of a windowed minimum found without refinement, never of
  // larger single-frame distance, and the setting kept for `path`.
  REQUIRE(test::run_cli("transitions " + out + " -q --refine-frames 3", &log) == 0);
  const auto refined = nlohmann::json::parse(test::read_text(out + "/transitions.json"));
  CHECK(refined["parameters"]["refine_frames"] == 3);
  REQUIRE(refined["transitions"].size() >= 2);
  const MatrixXfRowMajor d2 = read_npy(out + "/d2.npy");
  for (const auto& tr : refined["transitions"]) {
    INFO(tr.dump());
    const int from = tr["from_row"], to = tr["to_row"], search_from = tr["search_from_row"], search_to = tr["search_to_row"];
    CHECK(std::abs(from - search_from) <= 3);
    CHECK(std::abs(to - search_to) <= 3);
    CHECK(tr["frame_cost"].get<double>() == Approx(d2(from, to)));
    CHECK(d2(from, to) <= d2(search_from, search_to));
    CHECK(std::any_of(t["transitions"].begin(), t["transitions"].end(), [&](const auto& plain) {
      return plain["from_row"] == search_from && plain["to_row"] == search_to;
    }));
  }
  REQUIRE(test::run_cli("path " + out + " --walk 30 --seed 5 -q", &log) == 0);
  CHECK(test::run_cli("transitions " + out + " -q --refine-frames -1", &log) == 2);
  CHECK_THAT(log, Contains("--refine-frames"));
  REQUIRE(test::run_cli("transitions " + out + " -q", &log) == 0);
  CHECK(nlohmann::json::parse(test::read_text(out + "/transitions.json"))["transitions"] == t["transitions"]);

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

namespace {

constexpr int walk_frames = 60;

/// A generated straight walk (5 exact gait cycles, walk_frames frames) and a run on it whose
/// transitions join frames of the same phase (template-frame-shepard tells left from right foot
/// forward).
std::string walk_run(const std::string& name) {
  const std::string root = test::fresh_directory(name);
  std::string log;
  REQUIRE(test::run_cli("generate --motion walk --frames " + std::to_string(walk_frames) + " --vertices 1500 -q -o " + root +
                            "/walk",
                        &log) == 0);
  REQUIRE(test::run_cli(root + "/walk -o " + root + "/run -d template-frame-shepard -q", &log) == 0);
  return root;
}

}  // namespace

TEST_CASE("exported walks travel along the floor: no snapping back, no tilt, heading kept at transitions") {
  const std::string root = walk_run("floor-walk");
  std::string log;
  REQUIRE(test::run_cli("path " + root + "/run --walk 300 --no-blend -q --export " + root + "/out", &log) == 0);
  const auto playlist = nlohmann::json::parse(test::read_text(root + "/run/playlist.json"));
  CHECK(playlist["alignment"] == "floor");
  CHECK(playlist["up"] == "y");
  const auto& frames = playlist["frames"];
  REQUIRE(frames.size() == 300);
  int hops = 0;
  std::vector<double> z;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    char name[48];
    std::snprintf(name, sizeof name, "/out/frame_%04zu.obj", k);
    const TriangleSoup out = read_mesh(root + name).mesh;
    const TriangleSoup source = read_mesh(frames[k]["path"].get<std::string>()).mesh;
    // The vertical is left alone: every vertex keeps its height.
    CHECK((out.V.col(1) - source.V.col(1)).cwiseAbs().maxCoeff() < 1e-6);
    z.push_back(frames[k]["centroid"][2].get<double>());
    CHECK(std::abs(frames[k]["centroid"][0].get<double>()) < 0.01);  // no sideways drift
    // A transition out of the clip's last frame has no playback to compare its heading with.
    if (frames[k]["via_transition"].get<bool>() && frames[k - 1]["frame"].get<int>() + 1 < walk_frames) {
      ++hops;
      // Heading carries on: this frame lies where uninterrupted playback would have put the
      // frame after the outgoing one (the same phase of the gait), turned by about nothing.
      const auto& before = frames[k - 1];
      FloorTransform placed;
      placed.yaw = before["placement"]["yaw_degrees"].get<double>() * M_PI / 180.0;
      for (int c = 0; c < 3; ++c) placed.shift[c] = before["placement"]["shift"][static_cast<std::size_t>(c)].get<double>();
      char next[48];
      std::snprintf(next, sizeof next, "/walk/frame_%04d.obj", before["frame"].get<int>() + 1);
      const Vertices playback = placed.apply(read_mesh(root + next).mesh.V);
      const FloorTransform gap = floor_alignment(playback, out.V, Axis::Y);
      CHECK(std::abs(gap.yaw) < 0.1 * M_PI / 180.0);
      CHECK(gap.shift.norm() < 0.02);
    }
  }
  REQUIRE(hops >= 4);
  // Position grows linearly with the output frame: the walk never snaps back to the capture's start.
  const double per_frame = (z.back() - z.front()) / static_cast<double>(z.size() - 1);
  CHECK(per_frame > 0.1);
  for (std::size_t k = 0; k < z.size(); ++k) CHECK(std::abs(z[k] - (z.front() + per_frame * static_cast<double>(k))) < 0.05);

  // --align rigid: frames stay where they were captured (those outside blends are the source files).
  REQUIRE(test::run_cli("path " + root + "/run --walk 300 --no-blend --align rigid -q --export " + root + "/rigid", &log) == 0);
  const auto rigid = nlohmann::json::parse(test::read_text(root + "/run/playlist.json"))["frames"];
  CHECK_FALSE(rigid[0].contains("placement"));
  const TriangleSoup last = read_mesh(root + "/rigid/frame_0299.obj").mesh;
  CHECK((last.V - read_mesh(rigid[299]["path"].get<std::string>()).mesh.V).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(test::run_cli("path " + root + "/run --walk 10 --align sideways", &log) == 2);
  CHECK_THAT(log, Contains("--align must be floor, rigid or none"));
}

TEST_CASE("seqsim export writes a run's own frames as one animation file") {
  const std::string root = walk_run("export-run");
  std::string log;
  REQUIRE(test::run_cli("export " + root + "/run -o " + root + "/walk.pc2 --frames 10-19", &log) == 0);
  CHECK_THAT(log, Contains("10 frames") && Contains("pc2"));
  const std::string pc2 = test::read_text(root + "/walk.pc2");
  const TriangleSoup frame = read_mesh(root + "/walk/frame_0010.obj").mesh;
  REQUIRE(pc2.size() == 32 + 10 * static_cast<std::size_t>(frame.V.rows()) * 12);
  float x0;
  std::memcpy(&x0, pc2.data() + 32, 4);
  CHECK(std::abs(x0 - frame.V(0, 0)) < 1e-6);
  CHECK((read_mesh(root + "/walk.obj").mesh.V - frame.V).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(test::run_cli("export " + root + "/run -o " + root + "/x.glb --frames nosuch:1-2", &log) == 2);
  CHECK_THAT(log, Contains("no clip named 'nosuch'"));
  CHECK(test::run_cli("export " + root + "/run -o " + root + "/x.glb --frames 70-80", &log) == 2);
  CHECK_THAT(log, Contains("no frame of the run lies in that range"));
  CHECK(test::run_cli("export " + root + "/run", &log) == 2);
  CHECK_FALSE(std::filesystem::exists(root + "/x.glb"));
}
