#include "animation_export.hpp"

#include <cstdlib>
#include <unistd.h>

#include "seqsim/core/error.hpp"
#include "seqsim/evaluation/rigid_registration.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/pipeline/progress.hpp"

namespace seqsim::app {

PlaylistAlignment parse_alignment(const std::string& name) {
  if (name == "floor") return PlaylistAlignment::floor;
  if (name == "rigid") return PlaylistAlignment::rigid;
  if (name == "none") return PlaylistAlignment::none;
  throw OptionError("--align must be floor, rigid or none, not '" + name + "'");
}

FloorTransform align_transition_on_floor(const RunDirectory& run, const Transition& transition, Axis up) {
  return transition_floor_alignment(transition, run.layout, up, [&](int row) {
    return read_mesh(run.row_paths[static_cast<std::size_t>(row)]).mesh;
  });
}

std::vector<Eigen::Vector3d> write_playlist_frames(AnimationWriter& writer, const std::vector<PlaylistEntry>& playlist,
                                                   const std::vector<PlaylistPlacement>& placements, const RunDirectory& run,
                                                   PlaylistAlignment alignment, bool blend, bool show_progress) {
  if (alignment == PlaylistAlignment::floor && placements.size() != playlist.size())
    throw Error("floor alignment needs one placement per output frame");
  std::vector<Eigen::Vector3d> centroids;
  centroids.reserve(playlist.size());
  ProgressLine progress(show_progress, playlist.size());
  for (std::size_t k = 0; k < playlist.size(); ++k) {
    const PlaylistEntry& e = playlist[k];
    const std::string& path = run.row_paths[static_cast<std::size_t>(e.row)];
    TriangleSoup frame = read_mesh(path).mesh;
    if (alignment == PlaylistAlignment::floor) frame.V = placements[k].placement.apply(frame.V);
    if (blend && e.blend_from_row >= 0) {
      const std::string& old_path = run.row_paths[static_cast<std::size_t>(e.blend_from_row)];
      const TriangleSoup old = read_mesh(old_path).mesh;
      if (!shares_vertices_and_faces(old, frame))
        throw Error("cannot blend " + old_path + " into " + path +
                    ": the frames do not share vertices and faces (use --no-blend to copy frames instead)");
      Vertices from = old.V;
      if (alignment == PlaylistAlignment::floor) {
        from = placements[k].blend_placement.apply(old.V);
      } else if (alignment == PlaylistAlignment::rigid) {
        const RigidTransform fit = kabsch(old.V, frame.V);
        for (Eigen::Index i = 0; i < from.rows(); ++i) from.row(i) = fit.apply(old.V.row(i).transpose()).transpose();
      }
      frame.V = (1.0 - e.blend_weight) * from + e.blend_weight * frame.V;
    }
    writer.add(frame);
    centroids.push_back(surface_centroid(frame, face_areas(frame)));
    progress.update(k + 1, 0);
  }
  writer.finish();
  progress.finish();
  return centroids;
}

}  // namespace seqsim::app
