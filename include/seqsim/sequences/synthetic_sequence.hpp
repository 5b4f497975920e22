#pragma once
/// \file
/// Synthetic mesh sequences with known vertex correspondence: a procedural humanoid meshed once
/// in its rest pose, skinned, and posed by a procedural motion for every frame. Every frame has
/// the same vertices (in the same order) and the same triangles; only positions change.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "seqsim/geometry/triangle_soup.hpp"
#include "seqsim/sequences/humanoid.hpp"
#include "seqsim/sequences/motions.hpp"
#include "seqsim/sequences/skeleton.hpp"
#include "seqsim/sequences/skinning.hpp"

namespace seqsim {

/// What to generate. Same parameters, same output, bit for bit, whatever the thread count.
struct SyntheticSequenceParameters {
  std::string motion = "run-circle";  ///< one of motion_names(), or a .motion file
  std::string body = "default";       ///< one of body_names(), or a .body file
  int frames = 150;                   ///< Huang et al. 2007 used 150-frame clips
  int target_vertices = 20000;        ///< their character had about 20k vertices
  std::uint64_t seed = 1;             ///< motion variation; 0 gives the nominal motion
  double height = 1.70;               ///< metres, soles to the top of the head in the rest pose
};

/// Most frames one sequence may have.
inline constexpr int max_frames = 100000;

/// A generated sequence: builds the rest mesh and skin weights once (the costly part, well under
/// a second for 20k vertices), then poses any frame in a few milliseconds. Frame k shows the
/// motion at time k / frames, with the body's lowest point at the motion's lift above y = 0.
class SyntheticSequence {
 public:
  /// \throw OptionError naming the bad field (an unknown motion or body, with the valid names;
  ///        frames outside [1, max_frames]; target vertices or height out of range), checked
  ///        before any costly work; InputError for a .motion or .body file that cannot be read
  ///        or is not valid (naming file and line); NumericalError if meshing fails.
  explicit SyntheticSequence(const SyntheticSequenceParameters& parameters);

  const SyntheticSequenceParameters& parameters() const { return parameters_; }
  int frame_count() const { return parameters_.frames; }
  /// Frame \p index in [0, frame_count()): the rest mesh's faces, posed vertices.
  /// \throw std::out_of_range for another index.
  TriangleSoup frame(int index) const;
  /// The pose of frame \p index, its root lifted so the body stands on the ground.
  /// \throw std::out_of_range for an index outside [0, frame_count()).
  Pose frame_pose(int index) const;

  /// The rest-pose mesh (arms spread 40 degrees, standing at the origin facing +z).
  const TriangleSoup& rest_mesh() const { return rest_.mesh; }
  /// Voxel size the rest mesh was extracted at.
  double voxel_size() const { return rest_.voxel_size; }
  const HumanoidModel& model() const { return model_; }
  const SkinWeights& weights() const { return weights_; }
  const Motion& motion() const { return motion_; }

 private:
  SyntheticSequenceParameters parameters_;
  HumanoidModel model_;
  Motion motion_;
  RestMesh rest_;
  SkinWeights weights_;
};

/// "frame_0000.obj" for index 0: four digits at least, so names sort in frame order.
std::string frame_file_name(int index);

/// Writes every frame of \p sequence as \p directory/frame_NNNN.obj (atomically, in parallel),
/// creating the directory; frame_NNNN.obj files left there by a longer earlier sequence are
/// removed so the directory holds exactly this sequence. Returns the paths in frame order.
/// \throw OutputError when the directory cannot be created or a file cannot be written.
std::vector<std::string> write_sequence(const SyntheticSequence& sequence, const std::string& directory);

}  // namespace seqsim
