#pragma once
/// \file
/// Mesh animations in the formats animation software reads (docs/transitions.md, "Export"):
///
/// - a directory: one OBJ file per frame, frame_0000.obj, ...;
/// - `.pc2`: a point cache (Blender's Mesh Cache modifier, 3ds Max, Houdini, Cinema 4D), with
///   the first frame as the base mesh beside it (`x.pc2` -> `x.obj`); little-endian header
///   "POINTCACHE2\0", version 1, points, start frame 0, sampling 1, samples; then float32 x y z;
/// - `.mdd`: the big-endian point cache (frames, points, one time in seconds per frame, then
///   float32 x y z per frame), with the base mesh likewise;
/// - `.glb`: binary glTF 2.0; frames that share faces are one mesh with a morph target per
///   frame after the first and a weights animation that shows one frame at a time (linear
///   between frames), else one node per frame whose scale is step-keyed to 1 during its
///   frame and to 0 otherwise. glTF is +Y up: frames of another up axis are turned to it.
///
/// Point caches need every frame to have the first frame's vertex count. Every file is
/// written atomically; the OBJ directory gets each frame atomically.

#include <memory>
#include <string>

#include "seqsim/core/axis.hpp"
#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

enum class AnimationFormat { obj_directory, pc2, mdd, glb };

/// From the extension of \p path (case-insensitive): .pc2, .mdd, .glb; anything else is a
/// directory for OBJ files.
AnimationFormat animation_format_of(const std::string& path);

/// "obj", "pc2", "mdd" or "glb".
std::string animation_format_name(AnimationFormat format);

struct AnimationSettings {
  double fps = 25.0;  ///< frames per second (MDD times, glTF keyframe times)
  Axis up = Axis::Y;  ///< up axis of the frames (glTF output is turned to +Y up)
};

/// Takes the frames of an animation one by one. \throw OutputError when a file cannot be
/// written, Error when a frame does not fit the format (a point cache frame with another
/// vertex count).
class AnimationWriter {
 public:
  virtual ~AnimationWriter() = default;
  /// The next frame.
  virtual void add(const TriangleSoup& frame) = 0;
  /// Completes the file(s); nothing appears under the final names before this.
  virtual void finish() = 0;
  /// The file or directory written, and the base mesh beside a point cache ("" otherwise).
  virtual std::string base_mesh_path() const { return ""; }
};

/// A writer for \p frame_count frames at \p path in the format of its extension.
std::unique_ptr<AnimationWriter> open_animation(const std::string& path, std::size_t frame_count,
                                                const AnimationSettings& settings);

}  // namespace seqsim
