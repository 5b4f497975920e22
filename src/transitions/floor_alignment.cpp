#include "seqsim/transitions/floor_alignment.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

/// The floor axes (e1, e2) with e1 x e2 = up, so a turn by +yaw takes e1 towards e2.
std::pair<int, int> floor_axes(Axis up) {
  const int u = axis_index(up);
  return {(u + 1) % 3, (u + 2) % 3};
}

Eigen::Vector3d floor_part(Eigen::Vector3d v, Axis up) {
  v[axis_index(up)] = 0.0;
  return v;
}

}  // namespace

bool shares_vertices_and_faces(const TriangleSoup& a, const TriangleSoup& b) {
  return a.V.rows() == b.V.rows() && a.F.rows() == b.F.rows() && a.F == b.F;
}

Eigen::Matrix3d FloorTransform::rotation() const {
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  axis[axis_index(up)] = 1.0;
  return Eigen::AngleAxisd(yaw, axis).toRotationMatrix();
}

Vertices FloorTransform::apply(const Vertices& V) const {
  const Eigen::Matrix3d R = rotation();
  Vertices moved(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) moved.row(i) = (R * V.row(i).transpose() + shift).transpose();
  return moved;
}

Eigen::Matrix4d FloorTransform::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation();
  m.topRightCorner<3, 1>() = shift;
  return m;
}

FloorTransform FloorTransform::after(const FloorTransform& other) const {
  if (other.up != up) throw Error("floor transforms about different up axes cannot be composed");
  FloorTransform composed;
  composed.up = up;
  composed.yaw = std::remainder(yaw + other.yaw, 2.0 * M_PI);
  composed.shift = rotation() * other.shift + shift;
  return composed;
}

FloorTransform floor_alignment(const Vertices& onto, const Vertices& moving, Axis up) {
  if (onto.rows() != moving.rows() || onto.rows() == 0)
    throw Error("floor alignment needs two frames with the same, non-zero number of vertices");
  const auto [a, b] = floor_axes(up);
  const Eigen::Vector3d onto_mean = onto.colwise().mean().transpose();
  const Eigen::Vector3d moving_mean = moving.colwise().mean().transpose();
  // Rotation by t in the (e1, e2) plane: p -> (p1 cos t - p2 sin t, p1 sin t + p2 cos t).
  // sum |R p - q|^2 is least at t = atan2(sum p x q, sum p . q) for centred p, q.
  double dot = 0.0, cross = 0.0;
  for (Eigen::Index i = 0; i < onto.rows(); ++i) {
    const double p1 = moving(i, a) - moving_mean[a], p2 = moving(i, b) - moving_mean[b];
    const double q1 = onto(i, a) - onto_mean[a], q2 = onto(i, b) - onto_mean[b];
    dot += p1 * q1 + p2 * q2;
    cross += p1 * q2 - p2 * q1;
  }
  FloorTransform t;
  t.up = up;
  t.yaw = (dot == 0.0 && cross == 0.0) ? 0.0 : std::atan2(cross, dot);
  t.shift = floor_part(onto_mean - t.rotation() * moving_mean, up);
  return t;
}

FloorTransform floor_centroid_alignment(const TriangleSoup& onto, const TriangleSoup& moving, Axis up) {
  FloorTransform t;
  t.up = up;
  t.shift = floor_part(surface_centroid(onto, face_areas(onto)) - surface_centroid(moving, face_areas(moving)), up);
  return t;
}

std::vector<PlaylistPlacement> accumulate_floor_placements(
    const std::vector<PlaylistEntry>& playlist, const MotionGraph& graph, Axis up,
    const std::function<FloorTransform(const Transition&)>& align) {
  std::vector<PlaylistPlacement> placements(playlist.size());
  FloorTransform current, before_transition;
  current.up = before_transition.up = up;
  for (std::size_t k = 0; k < playlist.size(); ++k) {
    const PlaylistEntry& entry = playlist[k];
    if (k > 0 && entry.via_transition) {
      const int from = playlist[k - 1].row;
      const Transition* taken = nullptr;
      for (int e : graph.out_edges(from)) {
        const MotionGraphEdge& edge = graph.edges[static_cast<std::size_t>(e)];
        if (edge.to == entry.row && edge.transition >= 0) taken = &graph.transitions[static_cast<std::size_t>(edge.transition)];
      }
      if (taken == nullptr)
        throw Error("playlist frame " + std::to_string(k) + " is marked as reached by a transition, but the motion graph has " +
                    "no transition from row " + std::to_string(from) + " to row " + std::to_string(entry.row));
      before_transition = current;
      current = current.after(align(*taken));
    }
    placements[k].placement = current;
    placements[k].blend_placement = entry.blend_from_row >= 0 ? before_transition : current;
  }
  return placements;
}

FloorTransform transition_floor_alignment(const Transition& transition, const ClipLayout& layout, Axis up,
                                          const std::function<TriangleSoup(int row)>& frame) {
  const TriangleSoup onto = frame(transition.from), moving = frame(transition.to);
  if (!shares_vertices_and_faces(onto, moving)) return floor_centroid_alignment(onto, moving, up);
  std::vector<Vertices> onto_window{onto.V}, moving_window{moving.V};
  for (int m = 1; m <= transition.blend_frames; ++m) {
    const int a = layout.row_at_offset(transition.from, m), b = layout.row_at_offset(transition.to, m);
    if (a < 0 || b < 0) break;
    TriangleSoup fa = frame(a), fb = frame(b);
    if (!shares_vertices_and_faces(fa, onto) || !shares_vertices_and_faces(fb, onto)) break;
    onto_window.push_back(std::move(fa.V));
    moving_window.push_back(std::move(fb.V));
  }
  const Eigen::Index n = onto.V.rows();
  Vertices all_onto(n * static_cast<Eigen::Index>(onto_window.size()), 3), all_moving(all_onto.rows(), 3);
  for (std::size_t k = 0; k < onto_window.size(); ++k) {
    all_onto.middleRows(static_cast<Eigen::Index>(k) * n, n) = onto_window[k];
    all_moving.middleRows(static_cast<Eigen::Index>(k) * n, n) = moving_window[k];
  }
  return floor_alignment(all_onto, all_moving, up);
}

}  // namespace seqsim
