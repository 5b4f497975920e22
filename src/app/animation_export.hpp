#pragma once
// Writing a playlist (or a run's own frames) through an AnimationWriter: reading each frame,
// placing it on the floor, cross-fading after transitions. Shared by `seqsim path` and
// `seqsim export`.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "seqsim/output/animation_export.hpp"
#include "seqsim/transitions/floor_alignment.hpp"
#include "seqsim/transitions/run_transitions.hpp"

namespace seqsim::app {

/// How exported frames are placed (docs/transitions.md, "Where the character goes").
enum class PlaylistAlignment {
  floor,  ///< turns about the up axis and floor shifts, accumulated along the playlist
  rigid,  ///< frames where they were captured; the outgoing frame of a blend fitted rigidly (Kabsch)
  none,   ///< frames where they were captured, blends without any fit
};

/// "floor", "rigid" or "none". \throw OptionError otherwise.
PlaylistAlignment parse_alignment(const std::string& name);

/// transition_floor_alignment with the run's frame files.
FloorTransform align_transition_on_floor(const RunDirectory& run, const Transition& transition, Axis up);

/// Writes \p playlist's frames to \p writer. \p placements (floor alignment only) has one entry
/// per output frame. Returns the surface centroid of each written frame.
/// \throw Error when a blend joins frames that do not share vertices and faces.
std::vector<Eigen::Vector3d> write_playlist_frames(AnimationWriter& writer, const std::vector<PlaylistEntry>& playlist,
                                                   const std::vector<PlaylistPlacement>& placements, const RunDirectory& run,
                                                   PlaylistAlignment alignment, bool blend, bool show_progress);

}  // namespace seqsim::app
