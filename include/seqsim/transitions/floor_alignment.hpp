#pragma once
/// \file
/// Placing the frames of a playlist on the floor so that a walk through the motion graph
/// travels: at each transition the incoming clip is turned about the up axis and moved along
/// the floor so that its matching frame lies where the outgoing frame stands, and these moves
/// accumulate along the walk (Kovar, Gleicher, Pighin, "Motion graphs", SIGGRAPH 2002,
/// section 3.2, for skeletons; here on the frames' vertices). The vertical is never changed, so
/// no body is tilted or lifted.

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "seqsim/core/axis.hpp"
#include "seqsim/geometry/triangle_soup.hpp"
#include "seqsim/transitions/clip_layout.hpp"
#include "seqsim/transitions/motion_graph.hpp"

namespace seqsim {

/// x -> R_up(yaw) x + shift: a turn by \p yaw radians about the up axis (counter-clockwise
/// seen from above) followed by a shift along the floor (its up component is 0).
struct FloorTransform {
  Axis up = Axis::Y;
  double yaw = 0.0;
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();

  Eigen::Matrix3d rotation() const;
  Eigen::Vector3d apply(const Eigen::Vector3d& point) const { return rotation() * point + shift; }
  /// Every vertex of \p V moved.
  Vertices apply(const Vertices& V) const;
  /// The 4 x 4 homogeneous matrix (acting on column vectors).
  Eigen::Matrix4d matrix() const;
  /// (*this)(other(x)): first \p other, then this.
  FloorTransform after(const FloorTransform& other) const;
};

/// Whether two frames have the same vertices and faces, so that vertex i is one surface point in
/// both (the frames of one animated mesh).
bool shares_vertices_and_faces(const TriangleSoup& a, const TriangleSoup& b);

/// The floor transform T minimising sum_i |T(moving_i) - onto_i|^2 over turns about \p up and
/// floor shifts, for two frames with the same vertices (row i of each is the same surface
/// point): the two-dimensional Procrustes problem of the vertices projected on the floor,
/// solved in closed form (Kovar et al. 2002, equation 3, with unit weights).
/// \pre equal row counts, at least one row.
FloorTransform floor_alignment(const Vertices& onto, const Vertices& moving, Axis up);

/// For frames that do not share vertices: the floor shift that puts the surface centroid of
/// \p moving above that of \p onto, with no turn (no correspondence fixes a heading).
FloorTransform floor_centroid_alignment(const TriangleSoup& onto, const TriangleSoup& moving, Axis up);

/// Where each output frame of \p playlist goes. `placement` moves the frame of the entry's row;
/// `blend_placement` moves its blend_from_row (the clip being faded out keeps the placement it
/// had before the transition).
struct PlaylistPlacement {
  FloorTransform placement;
  FloorTransform blend_placement;
};

/// The accumulated placements along \p playlist: the identity until the first transition;
/// after a transition t (from row a to the row after b: frames a and b match), placement =
/// previous placement after align(t), where align(t) takes the incoming clip onto the outgoing
/// one (transition_floor_alignment).
std::vector<PlaylistPlacement> accumulate_floor_placements(const std::vector<PlaylistEntry>& playlist,
                                                           const MotionGraph& graph, Axis up,
                                                           const std::function<FloorTransform(const Transition&)>& align);

/// The floor transform of a transition: like Kovar et al., fitted over the window of frame
/// pairs the transition blends, (a + m, b + m) for m = 0 .. blend_frames while both exist in
/// their clips, so that one frame's sway does not turn the whole walk. \p frame reads a row's
/// frame. Pairs that share vertices and faces are fitted vertex to vertex (floor_alignment of
/// all pairs together); otherwise the centroids of a and b are matched (floor_centroid_alignment).
FloorTransform transition_floor_alignment(const Transition& transition, const ClipLayout& layout, Axis up,
                                          const std::function<TriangleSoup(int row)>& frame);

}  // namespace seqsim
