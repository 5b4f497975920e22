// Placing playlist frames on the floor: the closed-form fit, composition, and a looped walk
// that travels instead of snapping back.

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/transitions/floor_alignment.hpp"

using namespace seqsim;


namespace {

Vertices random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vertices V(n, 3);
  for (int i = 0; i < n; ++i) V.row(i) << u(rng), u(rng), u(rng);
  return V;
}

/// A body that sways with \p phase, \p forward metres along +z, the whole turned by
/// \p heading_degrees about +y: an icosphere whose lower half swings with the phase.
TriangleSoup walker(double phase, double forward, double heading_degrees = 0.0) {
  TriangleSoup body = icosphere(2, 0.5);
  for (Eigen::Index i = 0; i < body.V.rows(); ++i) {
    const double x = body.V(i, 0), y = body.V(i, 1), z = body.V(i, 2);
    const double swing = 0.3 * std::sin(phase) * (y + 0.5);  // the lower body leans with the phase
    body.V.row(i) << x + 0.1 * std::cos(phase) * y, y + 1.0, z + swing + forward;
  }
  FloorTransform turn;
  turn.yaw = heading_degrees * M_PI / 180.0;
  body.V = turn.apply(body.V);
  return body;
}

}  // namespace

TEST_CASE("the floor fit recovers a turn about the up axis and a floor shift, and leaves heights alone") {
  for (const Axis up : {Axis::X, Axis::Y, Axis::Z}) {
    const Vertices moving = random_points(200, 3);
    FloorTransform truth;
    truth.up = up;
    truth.yaw = 0.7;
    truth.shift = Eigen::Vector3d(0.4, -1.3, 2.1);
    truth.shift[axis_index(up)] = 0.0;
    Vertices onto = truth.apply(moving);
    onto.col(axis_index(up)).array() += 5.0;  // a height difference: never fitted
    const FloorTransform fit = floor_alignment(onto, moving, up);
    CHECK(fit.yaw == Approx(0.7).margin(1e-12));
    CHECK((fit.shift - truth.shift).norm() < 1e-12);
    CHECK(fit.shift[axis_index(up)] == 0.0);
    const Vertices moved = fit.apply(moving);
    CHECK((moved.col(axis_index(up)) - moving.col(axis_index(up))).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("floor transforms compose like the maps they are") {
  FloorTransform a, b;
  a.yaw = 0.3;
  a.shift = {1.0, 0.0, -2.0};
  b.yaw = -1.1;
  b.shift = {0.5, 0.0, 0.25};
  const Eigen::Vector3d p(0.2, 0.9, -0.4);
  CHECK((a.after(b).apply(p) - a.apply(b.apply(p))).norm() < 1e-14);
  const Eigen::Vector4d h = a.matrix() * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  CHECK((h.head<3>() - a.apply(p)).norm() < 1e-14);
  CHECK(h[3] == 1.0);
}

TEST_CASE("a looped straight walk keeps advancing: after N loops it is N loops' displacement away") {
  // One clip of 5 exact cycles of 12 frames, moving 0.1 along +z per frame; one transition from
  // frame 58 back to frame 10 (four cycles earlier, the same pose), so the graph is the loop
  // 11..58 and a walk plays it again and again.
  const int frames = 60, period = 12;
  const double step = 0.1;
  std::vector<TriangleSoup> clip;
  for (int k = 0; k < frames; ++k) clip.push_back(walker(2.0 * M_PI * k / period, step * k));
  const ClipLayout layout = ClipLayout::single_clip(frames);
  const Transition loop{58, 10, 0.0, 4};
  const MotionGraph graph = build_motion_graph(layout, {loop});
  REQUIRE(graph.node_count() == 48);
  const int length = 500;
  std::vector<PlaylistEntry> playlist = random_walk_playlist(graph, 11, length, 1);
  const auto frame = [&](int row) { return clip[static_cast<std::size_t>(row)]; };
  const std::vector<PlaylistPlacement> placed = accumulate_floor_placements(
      playlist, graph, Axis::Y, [&](const Transition& t) { return transition_floor_alignment(t, layout, Axis::Y, frame); });
  int loops = 0;
  for (std::size_t k = 0; k < playlist.size(); ++k) {
    loops += playlist[k].via_transition;
    const FloorTransform& p = placed[k].placement;
    CHECK(std::abs(p.yaw) < 1e-12);
    // The loop spans 48 frames: each pass moves the clip on by 48 steps.
    CHECK((p.shift - Eigen::Vector3d(0.0, 0.0, 48 * step * loops)).norm() < 1e-9);
    // Every output frame is the uninterrupted walk's frame 11 + k: one step further each time.
    const TriangleSoup ideal = walker(2.0 * M_PI * static_cast<double>(11 + k) / period, step * static_cast<double>(11 + k));
    CHECK((p.apply(clip[static_cast<std::size_t>(playlist[k].row)].V) - ideal.V).cwiseAbs().maxCoeff() < 1e-9);
  }
  CHECK(loops == (length - 1) / 48);
}

TEST_CASE("a transition into a clip captured facing elsewhere turns it so the heading carries on") {
  // Clip a walks along +z; clip b is the same walk captured turned by 40 degrees and 3 m away.
  // The walk a -> b must continue along +z, with the matching frames on top of each other.
  const int frames = 36, period = 12;
  std::vector<TriangleSoup> rows;
  std::vector<std::string> clips;
  std::vector<int> numbers;
  for (int c = 0; c < 2; ++c)
    for (int k = 0; k < frames; ++k) {
      TriangleSoup f = walker(2.0 * M_PI * k / period, 0.1 * k, c == 0 ? 0.0 : 40.0);
      if (c == 1) f.V.col(0).array() += 3.0;
      rows.push_back(f);
      clips.push_back(c == 0 ? "a" : "b");
      numbers.push_back(k);
    }
  const ClipLayout layout = ClipLayout::from_rows(clips, numbers);
  // a:30 matches b:6 (same phase), and b:30 matches a:6.
  const std::vector<Transition> transitions{{30, frames + 6, 0.0, 3}, {frames + 30, 6, 0.0, 3}};
  const MotionGraph graph = build_motion_graph(layout, transitions);
  const std::vector<PlaylistEntry> playlist = random_walk_playlist(graph, 7, 200, 3);
  const auto frame = [&](int row) { return rows[static_cast<std::size_t>(row)]; };
  const auto placed = accumulate_floor_placements(
      playlist, graph, Axis::Y, [&](const Transition& t) { return transition_floor_alignment(t, layout, Axis::Y, frame); });
  int hops = 0;
  for (std::size_t k = 1; k < playlist.size(); ++k) {
    if (!playlist[k].via_transition) continue;
    ++hops;
    // The incoming frame, placed, is one step on from the outgoing one: the pose it continues.
    const int row = playlist[k].row;
    const int previous = playlist[k - 1].row;
    const Vertices incoming = placed[k].placement.apply(rows[static_cast<std::size_t>(row)].V);
    const Vertices outgoing_next = placed[k - 1].placement.apply(rows[static_cast<std::size_t>(layout.next_row(previous))].V);
    CHECK((incoming - outgoing_next).cwiseAbs().maxCoeff() < 1e-9);
    // Heading: the fit between the two is no turn at all.
    CHECK(std::abs(floor_alignment(outgoing_next, incoming, Axis::Y).yaw) < 1e-9);
  }
  CHECK(hops >= 4);
}
