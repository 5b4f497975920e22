#pragma once
/// \file
/// The procedural humanoid: body shapes as round-cone parts on the skeleton, the rest-pose skin
/// as their smooth union, meshed to a target vertex count as one closed 2-manifold.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "seqsim/geometry/triangle_soup.hpp"
#include "seqsim/sequences/implicit_primitives.hpp"
#include "seqsim/sequences/skeleton.hpp"

namespace seqsim {

/// Rest-pose abduction of both arms from the vertical in the frontal plane (an "A pose"): far
/// enough from the trunk that the skin of arm and trunk never merge, close enough that a
/// motion brings the arms down with modest skinning distortion.
inline constexpr double rest_arm_abduction_degrees = 40.0;

/// One rigid piece of the body: a round cone moved by one joint.
struct BodyPart {
  RoundCone shape;
  Joint joint;
};

/// The humanoid in its rest pose: up +y, facing +z, left towards +x, soles at y = 0, the top of
/// the head at y = height, symmetric about x = 0.
struct HumanoidModel {
  std::string body;
  double height = 0.0;
  JointPositions joints;
  std::vector<BodyPart> parts;
  /// Radius of the smooth minimum that joins the parts into one skin (fillets at the joints).
  double blend_radius = 0.0;

  /// Signed distance to the skin (negative inside): the smooth union of all parts.
  double signed_distance(const Eigen::Vector3d& p) const;
  /// Signed distance to the parts moved by \p joint alone (plain union), +infinity if none.
  double joint_distance(Joint joint, const Eigen::Vector3d& p) const;
  /// Bounds of the skin (of the parts, padded by the blend radius).
  Eigen::AlignedBox3d bounds() const;
};

/// Lowest y of the body parts, each moved rigidly by its joint's transform (exact for the
/// round cones, whose lowest points lie on their end spheres): where a posed body touches the
/// ground, used to keep the feet on y = 0.
double lowest_point(const HumanoidModel& model, const std::array<JointTransform, joint_count>& transforms);

/// The built-in body shapes, sequences/bodies/*.body: "default" (average adult proportions
/// after Drillis and Contini's segment lengths as fractions of height), "stocky" (short legs,
/// wide thick trunk and limbs) and "slender" (long legs, narrow trunk, thin limbs).
std::vector<std::string> body_names();
/// One line describing the body shape: the description line of its file.
/// \throw OptionError for an unknown name; InputError for a bad file.
std::string body_description(const std::string& body);

/// The humanoid with body shape \p body (a built-in name or a .body file, see body_file.hpp)
/// scaled to \p height metres; model.body is the name or the file's stem.
/// \throw OptionError for an unknown body (the message lists the valid names) or a height
///        outside [0.1, 100]; InputError for a .body file that cannot be read or is not valid.
HumanoidModel make_humanoid(const std::string& body, double height);

/// Result of meshing the rest pose.
struct RestMesh {
  TriangleSoup mesh;         ///< one closed, outward-oriented, genus-0 2-manifold
  double voxel_size = 0.0;   ///< voxel edge (metres) of the pass that gave this mesh
  int meshing_passes = 0;    ///< voxel sizes tried to approach the target
};

/// Smallest and largest target vertex counts mesh_rest_pose accepts: below the minimum the
/// voxels would be wider than the wrists (5 cm at 1000 vertices for 1.70 m); the maximum takes
/// about 45 s and 0.8 GB on two cores, and each OBJ frame is about 150 MB.
inline constexpr int min_target_vertices = 1000;
inline constexpr int max_target_vertices = 2000000;

/// Meshes the rest-pose skin with OpenVDB's volumeToMesh. The voxel size is chosen from the
/// target and corrected from the counts of earlier passes (vertex count ~ area / voxel^2), so
/// the result lands within a few per cent of \p target_vertices. Only the largest connected
/// component is kept. Deterministic: independent of the thread count.
/// \throw OptionError for a target outside [min_target_vertices, max_target_vertices];
/// \throw NumericalError if no pass gives a closed genus-0 manifold (not seen in practice).
RestMesh mesh_rest_pose(const HumanoidModel& model, int target_vertices);

}  // namespace seqsim
